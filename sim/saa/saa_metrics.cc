#include "sim/saa/saa_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace saa::sim {
namespace {

// Nearest-rank percentile of v (q in [0, 1]); 0 for an empty set.
double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

const char* KindName(avoid::AvoidKind k) {
  return k == avoid::AvoidKind::kAvoid ? "avoid" : k == avoid::AvoidKind::kBrake ? "brake" : "continue";
}

// The predictive mode's decisions.csv columns, after the paper's.
constexpr const char* kPredictiveColumns = ",tracks,moving_tracks,t_cpa_s,miss_m,bubble_eff_m,clearance_m";

}  // namespace

SaaMetrics::SaaMetrics(double near_miss_m, double bubble_radius_m, CsvLog* clearance, CsvLog* decisions,
                       bool predictive)
    : near_miss_m_(near_miss_m),
      bubble_m_(bubble_radius_m),
      clearance_csv_(clearance),
      decisions_csv_(decisions),
      predictive_(predictive) {
  clearance_csv_->Append("t,clearance_m,nearest_geom,com_to_obstacle_m,ground_m\n");
  decisions_csv_->Append(std::string(
                             "t,dropped,points,objects,cc_removed,probable,improbable,threats,decision,case,radius_m,"
                             "setpoint_x,setpoint_y,setpoint_z,sigma_m,noise_cells,noise_rejected,census_ms,match_ms,"
                             "og_ms,cc_ms,temporal_ms,avoid_ms,render_ms") +
                         (predictive_ ? kPredictiveColumns : "") + "\n");
}

void SaaMetrics::AddClearance(double t, double dt, const Clearance& c, double com_distance_m,
                              const std::string& nearest, bool log_row) {
  min_clearance_ = std::min(min_clearance_, c.obstacle_m);
  min_ground_ = std::min(min_ground_, c.ground_m);
  const bool near = c.obstacle_m < near_miss_m_;
  if (near && !in_near_miss_) ++near_miss_count_;
  in_near_miss_ = near;
  if (near) near_miss_time_ += dt;
  if (com_distance_m < bubble_m_) bubble_time_ += dt;
  if (log_row) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%.3f,%.4f,%s,%.4f,%.4f\n", t, c.obstacle_m, nearest.c_str(), com_distance_m, c.ground_m);
    clearance_csv_->Append(buf);
  }
}

void SaaMetrics::AddCommand(double t, avoid::AvoidKind kind) {
  if (kind == avoid::AvoidKind::kAvoid) {
    ++avoid_commands_;
    if (first_avoid_ < 0) first_avoid_ = t;
  } else if (kind == avoid::AvoidKind::kBrake) {
    ++brake_commands_;
    if (first_avoid_ < 0) first_avoid_ = t;
  }
}

void SaaMetrics::AddFrame(const PerceptionFrame& f) {
  ++frames_;
  char buf[512];
  if (f.dropped) {
    ++dropped_;
    std::snprintf(buf, sizeof buf, "%.3f,1,,,,,,,,,,,,,,,,,,,,,,%s\n", f.t, predictive_ ? ",,,,,," : "");
    decisions_csv_->Append(buf);
    return;
  }
  const Decision& d = f.decision;
  probable_cells_ += f.probable_cells;
  probable_matched_ += f.probable_matched;
  truth_cells_ += f.truth_cells;
  truth_matched_ += f.truth_matched;
  noise_cells_ += f.noise_cells;
  noise_rejected_ += f.noise_rejected;
  scored_frames_ += !f.stereo_scores.empty();
  for (const auto& s : f.stereo_scores) {
    bad1_sum_ += s.bad1_pct;
    density_sum_ += s.density_pct;
    ++scored_;
  }
  census_.push_back(d.times.census_ms);
  match_.push_back(d.times.match_ms);
  og_.push_back(d.times.og_ms);
  cc_.push_back(d.times.cc_ms);
  temporal_.push_back(d.times.temporal_ms);
  avoid_.push_back(d.times.avoid_ms);
  render_.push_back(f.render_ms);
  int probable = 0;
  for (const bool p : d.temporal.probable) probable += p;
  const int objects = static_cast<int>(d.grid.objects_G.size());
  std::snprintf(buf, sizeof buf,
                "%.3f,0,%d,%d,%zu,%d,%d,%zu,%s,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n",
                f.t, d.num_points, objects, d.grid.removed_G.size(), probable, objects - probable,
                d.predictive ? d.predictive->threats.size() : d.avoid.threats.size(), KindName(d.avoid.kind), d.avoid.search_case, d.avoid.radius_m,
                d.setpoint_W.x(), d.setpoint_W.y(), d.setpoint_W.z(), d.temporal.sigma_m, f.noise_cells,
                f.noise_rejected, d.times.census_ms, d.times.match_ms, d.times.og_ms, d.times.cc_ms,
                d.times.temporal_ms, d.times.avoid_ms, f.render_ms);
  std::string row = buf;
  if (d.predictive) row.insert(row.size() - 1, AddPredictive(*d.predictive));  // before the newline
  decisions_csv_->Append(row);
}

std::string SaaMetrics::AddPredictive(const predict::PredictiveDecision& p) {
  // The row's predictive columns: tracks, threats' t* / miss / s_eff, clearance.
  int moving = 0;
  for (const predict::Track& t : p.tracks) moving += t.state != predict::TrackState::kTentative && !t.is_static;
  max_tracks_ = std::max(max_tracks_, static_cast<int>(p.tracks.size()));
  max_moving_ = std::max(max_moving_, moving);
  double t_cpa = INFINITY, miss = INFINITY, bubble = 0;
  for (const predict::ThreatEntry& e : p.threats) {
    t_cpa = std::min(t_cpa, e.verdict.cpa.t_star_s);
    miss = std::min(miss, e.verdict.cpa.miss_m);
    bubble = std::max(bubble, e.verdict.bubble_eff_m);
  }
  const bool evaded = !p.threats.empty();  // an evasion was chosen this frame
  if (evaded) {
    ++threat_frames_;
    min_t_cpa_ = std::min(min_t_cpa_, t_cpa);
    min_miss_ = std::min(min_miss_, miss);
    max_bubble_eff_ = std::max(max_bubble_eff_, bubble);
    if (!p.evasion.feasible) ++infeasible_frames_;
  }
  char buf[160];
  if (evaded) {
    std::snprintf(buf, sizeof buf, ",%zu,%d,%.3f,%.3f,%.3f,%.3f", p.tracks.size(), moving, t_cpa, miss, bubble,
                  p.evasion.clearance_m);
  } else {
    std::snprintf(buf, sizeof buf, ",%zu,%d,,,,", p.tracks.size(), moving);
  }
  return buf;
}

void SaaMetrics::Write(nlohmann::json& j, bool saa_enabled) const {
  auto finite_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["min_clearance_m"] = finite_or_null(min_clearance_);
  j["min_ground_clearance_m"] = finite_or_null(min_ground_);
  j["near_miss_m"] = near_miss_m_;
  j["bubble_radius_m"] = bubble_m_;  // s, the radius bubble_violation_time_s is measured against
  j["near_miss_count"] = near_miss_count_;
  j["near_miss_time_s"] = near_miss_time_;
  j["bubble_violation_time_s"] = bubble_time_;
  if (!saa_enabled) return;
  j["perception_frames"] = frames_;
  j["dropped_frames"] = dropped_;
  j["scored_frames"] = scored_frames_;
  j["avoid_commands"] = avoid_commands_;
  j["brake_commands"] = brake_commands_;
  j["first_avoid_time_s"] = first_avoid_ >= 0 ? nlohmann::json(first_avoid_) : nlohmann::json(nullptr);
  auto ratio = [](long num, long den) { return den ? nlohmann::json(static_cast<double>(num) / den) : nlohmann::json(nullptr); };
  j["og_precision"] = ratio(probable_matched_, probable_cells_);
  j["og_recall"] = ratio(truth_matched_, truth_cells_);
  j["stereo_bad1_pct"] = scored_ ? nlohmann::json(bad1_sum_ / scored_) : nlohmann::json(nullptr);
  j["stereo_density_pct"] = scored_ ? nlohmann::json(density_sum_ / scored_) : nlohmann::json(nullptr);
  j["noise_cells_injected"] = noise_cells_;
  j["noise_rejected_pct"] = noise_cells_ ? nlohmann::json(100.0 * noise_rejected_ / noise_cells_) : nlohmann::json(nullptr);
  nlohmann::json& t = j["timing_ms"];
  const std::pair<const char*, const std::vector<double>*> stages[] = {
      {"census", &census_}, {"match", &match_}, {"og", &og_}, {"cc", &cc_},
      {"temporal", &temporal_}, {"avoid", &avoid_}, {"render", &render_}};
  for (const auto& [name, v] : stages) t[name] = {{"p50", Percentile(*v, 0.5)}, {"p95", Percentile(*v, 0.95)}};
  if (!predictive_) return;
  j["predictive"] = {{"max_tracks", max_tracks_},
                     {"max_moving_tracks", max_moving_},
                     {"threat_frames", threat_frames_},
                     {"infeasible_frames", infeasible_frames_},
                     {"min_t_cpa_s", finite_or_null(min_t_cpa_)},
                     {"min_predicted_miss_m", finite_or_null(min_miss_)},
                     {"max_bubble_eff_m", threat_frames_ ? nlohmann::json(max_bubble_eff_) : nlohmann::json(nullptr)}};
}

}  // namespace saa::sim
