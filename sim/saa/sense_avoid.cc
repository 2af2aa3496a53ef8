#include "sim/saa/sense_avoid.h"

namespace saa::sim {

SenseAvoid::SenseAvoid(const mjModel* m, const Vehicle& vehicle, const Scenario& sc, ImageMode images,
                       const std::string& images_dir, SaaMetrics* metrics)
    : sc_(sc), images_(images), metrics_(*metrics), perception_(m, vehicle.body_id, sc), scorer_(perception_.pipeline(), sc) {
  if (images != ImageMode::kNone && !images_dir.empty()) {
    diagnostics_ = std::make_unique<Diagnostics>(m, vehicle.body_id, images_dir, sc.saa.params.avoid.bubble_radius_m);
  }
}

guidance::Guidance& SenseAvoid::Guide(guidance::Guidance& base) {
  const SaaParams& p = sc_.saa.params;
  if (p.mode != SaaMode::kPredictive) return base;
  // The explorer replans on the loop's clock, which the governor's scaled clock would
  // desynchronise: explorations are evaded but not governed.
  predictive_ = std::make_unique<guidance::PredictiveGuidance>(base, p.predict.evasion.reference, p.predict.governor,
                                                               !sc_.explore.enabled);
  return *predictive_;
}

void SenseAvoid::Act(double t, double dt, const control::BodyState& s, guidance::Guidance& guide) {
  while (!pending_.empty() && pending_.front().first <= t + 0.5 * dt) {
    const Decision& dec = pending_.front().second;
    if (dec.predictive) {
      // A new setpoint restarts the flyable reference (tolerance 0: the predictive SAA
      // keeps its setpoint exactly while it holds); a brake is a setpoint too (its stop).
      if (dec.avoid.kind == avoid::AvoidKind::kContinue) {
        guide.Resume(t, s);
      } else if (guide.Avoid(t, s, dec.setpoint_W, 0)) {
        metrics_.AddCommand(t, dec.avoid.kind);
      }
      if (predictive_) predictive_->Govern(dec.predictive->d_free);
      pending_.pop_front();
      continue;
    }
    switch (dec.avoid.kind) {
      case avoid::AvoidKind::kAvoid:
        // A setpoint within one lattice step of the one being flown is the same command.
        if (guide.Avoid(t, s, dec.setpoint_W, sc_.saa.params.avoid.lattice_spacing_m)) {
          metrics_.AddCommand(t, dec.avoid.kind);
        }
        break;
      case avoid::AvoidKind::kBrake:
        guide.Brake(t, s);
        metrics_.AddCommand(t, dec.avoid.kind);
        break;
      case avoid::AvoidKind::kContinue:
        guide.Resume(t, s);
        break;
    }
    pending_.pop_front();
  }
}

void SenseAvoid::Frame(mjData* d, const control::BodyState& s, const Eigen::Vector3d& target_W) {
  const bool images = diagnostics_ != nullptr;
  std::optional<predict::RefState> flown;
  if (predictive_) flown = predictive_->flown();
  PerceptionFrame f = perception_.Process(d, s, target_W, flown, scorer_.ScoreNext(), images);
  scorer_.Score(&f, images);
  if (taxonomy_) taxonomy_->Frame(d, perception_.rigs(), f);
  metrics_.AddFrame(f);
  if (f.dropped) return;
  if (images && (images_ == ImageMode::kEvery || f.decision.avoid.kind != avoid::AvoidKind::kContinue)) {
    diagnostics_->Write(d, perception_.renderer(), perception_.rigs(), f, target_W);
  }
  pending_.emplace_back(f.t + sc_.saa.latency_s, std::move(f.decision));
}

}  // namespace saa::sim
