#include "sim/sense_avoid.h"

namespace saa::sim {

SenseAvoid::SenseAvoid(const mjModel* m, const Vehicle& vehicle, const Scenario& sc, const RunOptions& opt,
                       SaaMetrics* metrics)
    : sc_(sc), opt_(opt), metrics_(*metrics), perception_(m, vehicle.body_id, sc), scorer_(perception_.pipeline(), sc) {
  if (opt.images != ImageMode::kNone && !opt.images_dir.empty()) {
    diagnostics_ = std::make_unique<Diagnostics>(m, vehicle.body_id, opt.images_dir, sc.saa.params.avoid.bubble_radius_m);
  }
}

void SenseAvoid::Act(double t, double dt, const control::BodyState& s, guidance::Guidance& guide) {
  while (!pending_.empty() && pending_.front().first <= t + 0.5 * dt) {
    const Decision& dec = pending_.front().second;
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
  PerceptionFrame f = perception_.Process(d, s.R_WB, s.p_WB, target_W, scorer_.ScoreNext(), images);
  scorer_.Score(&f, images);
  if (taxonomy_) taxonomy_->Frame(d, perception_.rigs(), f);
  metrics_.AddFrame(f);
  if (f.dropped) return;
  if (images && (opt_.images == ImageMode::kEvery || f.decision.avoid.kind != avoid::AvoidKind::kContinue)) {
    diagnostics_->Write(d, perception_.renderer(), perception_.rigs(), f, target_W);
  }
  pending_.emplace_back(f.t + sc_.saa.latency_s, std::move(f.decision));
}

}  // namespace saa::sim
