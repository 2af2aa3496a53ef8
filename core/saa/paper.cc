#include "core/saa/paper.h"

#include <cmath>

#include "core/util/stopwatch.h"

namespace saa {

std::vector<Column> FrontEndColumns() {
  using K = Column::Kind;
  return {{"points", K::kCount},     {"objects", K::kCount},     {"cc_removed", K::kCount},
          {"probable", K::kCount},   {"improbable", K::kCount},  {"threats", K::kCount, true},
          {"case", K::kCount, true}, {"radius_m", K::kReal},     {"sigma_m", K::kReal},
          {"og_ms", K::kMs},         {"cc_ms", K::kMs},          {"temporal_ms", K::kMs},
          {"avoid_ms", K::kMs}};
}

void FrontEndValues(const FrontEndFrame& f, size_t threats, int search_case, double radius_m, double avoid_ms,
                    std::vector<double>& values) {
  int probable = 0;
  for (const bool p : f.temporal.probable) probable += p;
  const int objects = static_cast<int>(f.grid.objects_G.size());
  values.clear();
  for (const double v : {double(f.num_points), double(objects), double(f.grid.removed_G.size()), double(probable),
                         double(objects - probable), double(threats), double(search_case), radius_m,
                         f.temporal.sigma_m, f.times.og_ms, f.times.cc_ms, f.times.temporal_ms, avoid_ms}) {
    values.push_back(v);
  }
}

PaperAlgorithm::PaperAlgorithm(std::vector<geometry::StereoRig> rigs, const PaperParams& params)
    : params_(params), front_(std::move(rigs), params.front), own_stereo_(params.stereo, params.threads) {
  (void)avoid::SearchLatticeSize(params_.avoid.bubble_radius_m, params_.avoid.lattice_spacing_m);  // validates
}

const Decision& PaperAlgorithm::Step(const Frame& in) {
  const std::span<const cv::Mat1f> disparities = own_stereo_.Disparities(in);
  const FrontEndFrame& f = front_.Process(disparities, in.R_WB, in.p_WB, in.altitude_m);
  last_ = &f;
  Stopwatch clock;
  const Eigen::Vector3d waypoint_G = f.X_WG.inverse() * in.waypoint_W;
  avoid::AvoidParams avoid_params = params_.avoid;
  avoid_params.floor_z_G = params_.min_altitude_m - in.altitude_m;
  avoid::DecideAvoid(f.temporal.probable_objects_G, waypoint_G, avoid_params, avoid_, avoid_work_);
  Decision& out = decision_;
  out.action = avoid_.kind == avoid::AvoidKind::kAvoid   ? Action::kAvoid
               : avoid_.kind == avoid::AvoidKind::kBrake ? Action::kBrake
                                                         : Action::kContinue;
  out.setpoint_W = f.X_WG * avoid_.setpoint_G;
  const double avoid_ms = clock.Lap();
  out.manoeuvre.reference = Manoeuvre::Reference::kDamped;
  out.manoeuvre.same_setpoint_m = params_.avoid.lattice_spacing_m;  // within one lattice step: the same command
  out.speed_cap.enabled = false;
  DetectionsOf(f, out.detections);
  FrontEndValues(f, avoid_.threats.size(), avoid_.search_case, avoid_.radius_m, avoid_ms, out.values);
  return out;
}

}  // namespace saa
