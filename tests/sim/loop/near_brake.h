// A third SAA for the tests, as small as one can be: brake while any point the stereo
// sees is within distance_m of the drone, else continue. It reads the loop's
// disparities, takes its settings from saa.near_brake (handed over as YAML), and is
// registered like the built-in ones (RegisterAlgorithm).
#pragma once

#include <cmath>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/saa/algorithm.h"
#include "core/saa/front_end.h"
#include "sim/algorithms/registry.h"

namespace saa::testing {

class NearBrake : public Algorithm {
 public:
  NearBrake(std::vector<geometry::StereoRig> rigs, double distance_m) : rigs_(std::move(rigs)), distance_m_(distance_m) {}

  const Decision& Step(const Frame& f) override {
    PointsInGrid(rigs_, f.disparities, f.R_WB, 20.0, points_);
    double nearest = INFINITY;
    for (const Eigen::Vector3d& p : points_) nearest = std::min(nearest, p.norm());
    decision_.action = nearest < distance_m_ ? Action::kBrake : Action::kContinue;
    decision_.values = {std::isfinite(nearest) ? nearest : NAN};
    braking_frames_ += decision_.action == Action::kBrake;
    return decision_;
  }
  std::vector<Column> columns() const override { return {{"nearest_m", Column::Kind::kReal, true}}; }
  bool uses_disparities() const override { return true; }
  Record record() const override { return {"near_brake", {{"braking_frames", double(braking_frames_), true}}}; }

 private:
  std::vector<geometry::StereoRig> rigs_;
  double distance_m_;
  std::vector<Eigen::Vector3d> points_;
  Decision decision_;
  int braking_frames_ = 0;
};

// saa.algorithm: near_brake, with saa.near_brake: {distance_m: D} [2 m].
inline const bool kNearBrakeRegistered = sim::RegisterAlgorithm({
    "near_brake",
    {},
    "near_brake",
    "the test SAA's record: frames it braked in",
    nullptr,  // saa.near_brake is handed over as YAML
    nullptr,  // the paper's 1.5 m bubble
    [](const sim::AlgorithmSetup& s) -> std::unique_ptr<Algorithm> {
      const YAML::Node block = std::any_cast<const YAML::Node&>(s.params);
      const double distance = block && block["distance_m"] ? block["distance_m"].as<double>() : 2.0;
      return std::make_unique<NearBrake>(s.rigs, distance);
    },
});

}  // namespace saa::testing
