// The paper's algorithm, as written: Algorithm 1 of Godaliyadda, Kwon, Moore, Cheng,
// "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones". After the front
// end (core/saa/front_end.h: reprojection, OG, connected components, temporal filter), a
// threat is a probable object inside the safety bubble of radius s (step 10), and the
// avoid search (steps 11-19, equations 7-8: case 1, case 2 with s~, then halving, then
// brake) picks the setpoint V^_{n+1}, flown on the mission's critically damped evasive
// reference. One addition: candidates below min_altitude_m above the ground are not in
// the search space (the ground is dropped from the grid and would invite setpoints under it).
// Registered as `saa.algorithm: paper`.
#pragma once

#include <memory>
#include <vector>

#include "core/avoid/avoid.h"
#include "core/saa/algorithm.h"
#include "core/saa/front_end.h"
#include "core/saa/stereo_stage.h"
#include "core/stereo/block_matcher.h"

namespace saa {

struct PaperParams {
  FrontEndParams front;    // the OG, CC and temporal filter
  avoid::AvoidParams avoid;  // s = 1.5 m, lattice D_grid / 2
  // Avoid setpoints stay at least this high above the ground [m]: the vehicle's
  // half-height plus the ground-drop margin, with room for tracking error.
  double min_altitude_m = 1.0;
  // Used only for frames without the loop's disparities (images alone, as on a real
  // drone): the census matcher and how many threads it runs on.
  stereo::MatcherParams stereo;
  int threads = 1;
};

// The decisions.csv columns the paper's front end fills (both built-in algorithms):
// points, objects, cc_removed, probable, improbable, threats, case, radius_m, sigma_m,
// og_ms, cc_ms, temporal_ms, avoid_ms.
std::vector<Column> FrontEndColumns();
// values = those columns for front-end frame f, with the given threat count, search
// case, radius and avoid time; the caller appends its own after them.
void FrontEndValues(const FrontEndFrame& f, size_t threats, int search_case, double radius_m, double avoid_ms,
                    std::vector<double>& values);

class PaperAlgorithm : public Algorithm {
 public:
  // Throws std::invalid_argument for bad parameters.
  PaperAlgorithm(std::vector<geometry::StereoRig> rigs, const PaperParams& params);

  const Decision& Step(const Frame& frame) override;
  void SkipFrame() override { front_.SkipFrame(); }
  std::vector<Column> columns() const override { return FrontEndColumns(); }
  bool uses_disparities() const override { return true; }

  const FrontEnd& front_end() const { return front_; }
  // The last frame through the front end and its avoid search (diagnostics and tests).
  const FrontEndFrame& last_front_frame() const { return *last_; }
  const avoid::AvoidDecision& last_avoid() const { return avoid_; }

 private:
  PaperParams params_;
  FrontEnd front_;
  OwnStereo own_stereo_;  // for frames without the loop's disparities
  const FrontEndFrame* last_ = nullptr;
  avoid::AvoidDecision avoid_;
  avoid::AvoidWorkspace avoid_work_;
  Decision decision_;
};

}  // namespace saa
