#include "sim/scenario/scenario.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "core/avoid/avoid.h"
#include "core/planning/grid2d.h"
#include "sim/base/errors.h"
#include "sim/scenario/rates.h"
#include "sim/base/yaml_reader.h"

namespace saa::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Bounds on the scenario's numbers, each with the reason quoted when a value is outside.
// Physical: what a multirotor, its sensors and a flat world can be. Resource: what a
// run can hold in memory or finish in time; the derived sizes (grid cells, lattice
// points, map cells) are checked against the memory budget by their core functions.
constexpr Bound kCoordinate{-1e5, 1e5, "[m] within 100 km of the origin: the flat world of the simulation"};
constexpr Bound kAngleDeg{-360, 360, "[deg] at most one turn either way"};
constexpr Bound kVelocity{-1000, 1000, "[m/s] per axis, far beyond any multirotor or thrown object"};
constexpr Bound kSpinDps{-36000, 36000, "[deg/s] per axis, at most 100 turns a second"};
constexpr Bound kDuration{1e-3, 1e9, "[s] from one physics step to about 30 years, so steps are countable in 64 bits"};
constexpr Bound kWorldRadius{0.1, 1e5, "[m] the flat world of the simulation is at most 100 km across"};
constexpr Bound kSpeed{0.01, 100, "[m/s] from 1 cm/s (slower references outlast any run) to 100 m/s"};
constexpr Bound kAccel{0.01, 100, "[m/s^2] up to about 10 g"};
constexpr Bound kYawRateDps{0.1, 3600, "[deg/s] up to 10 turns a second"};
constexpr Bound kTolerance{1e-3, 1e3, "[m] from 1 mm to 1 km"};
constexpr Bound kPhysicsHz{100, 1e5, "[Hz] steps of at most 10 ms resolve contacts and the rotor lag; above 100 kHz "
                                     "a simulated second costs 1e5 steps"};
constexpr Bound kRateHz{1e-2, 1e5, "[Hz] at least one tick per 100 s, at most the physics rate"};
constexpr Bound kLatency{0, 10, "[s] a decision older than 10 s is no decision; each pending one is kept"};
constexpr Bound kBandwidth{0.01, 1000, "[rad/s] of the evasive reference"};
constexpr Bound kDescentAccel{0.1, 9, "[m/s^2] downward acceleration; past 9 m/s^2 under 0.08 g of thrust is left to steer with"};
constexpr Bound kAltitude{0, 1e4, "[m] up to 10 km"};
constexpr Bound kGrey{0, 255, "[grey levels] of an 8-bit image"};
constexpr Bound kRatio{0, 10, "a ratio of matching costs"};
constexpr Bound kUnitRatio{0, 1, "least over mean matching cost; 1 passes every cost curve"};
constexpr Bound kCellM{1e-2, 100, "[m] cell side from 1 cm to 100 m"};
constexpr Bound kExtentM{1e-2, 1e3, "[m] up to 1 km"};
constexpr Bound kRangeM{1e-2, 1e4, "[m] stereo depth beyond 10 km is meaningless"};
constexpr Bound kMarginM{0, 100, "[m]"};
constexpr Bound kCount{0, 1e6, "points per cell"};
constexpr Bound kBubbleM{1e-2, 100, "[m] a safety bubble from 1 cm to 100 m"};
constexpr Bound kSpacingM{1e-3, 10, "[m] lattice spacing from 1 mm to 10 m"};
constexpr Bound kMapResolutionM{0.05, 100, "[m] finer than 5 cm, each depth ray updates hundreds of voxels and "
                                           "OctoMap's 16-bit keys span under 3 km"};
constexpr Bound kLeafM{1e-3, 100, "[m] voxel leaf from 1 mm to 100 m"};
constexpr Bound kDepthRangeM{0.1, 200, "[m] a depth camera's range; OctoMap's cost grows with the ray length"};
constexpr Bound kFlightHeightM{0.1, 1e3, "[m] up to 1 km"};
constexpr Bound kStuckTimeS{0.01, 1e6, "[s]"};
constexpr Bound kBlobs{0, kMaxBlobsPerFrame, "mean spurious blobs per pair: 1000 disks cover a whole image many "
                                             "times, and each is drawn every frame"};
constexpr Bound kBlobRadiusPx{1, kMaxBlobRadiusPx, "[px] from 1 px to beyond any rendered image"};
constexpr Bound kDisparityPx{1e-3, 256, "[px] within the matcher's largest disparity range D = 256"};
constexpr Bound kAttitudeSigma{0, 90, "[deg] a roll/pitch error beyond 90 deg is no attitude estimate"};
constexpr Bound kEventTimeS{0, 1e9, "[s] within the longest run"};
constexpr Bound kLiftS{0, 1e6, "[s]"};
constexpr Bound kGain{1e-6, 1e6, "controller gain"};
constexpr Bound kTiltDeg{0.1, 90, "[deg] past 90 deg the thrust pulls down"};
constexpr Bound kPassTiltDeg{0.1, 180, "[deg]"};
constexpr Bound kRmseM{1e-6, 1e5, "[m]"};
constexpr Bound kMotorTau{1e-4, 10, "[s] first-order rotor lag from 0.1 ms to 10 s"};
constexpr Bound kThrustN{1e-3, 1e5, "[N] per rotor"};
constexpr Bound kYawCoeff{-10, 10, "[N m/N] reaction torque per newton of thrust"};

// A whole number in [lo, hi] at key (fallback when absent).
int WholeNumber(YamlMap& m, const char* key, int fallback, int lo, int hi) {
  const double v = m.GetDouble(key, fallback);
  if (v != std::floor(v) || v < lo || v > hi) {
    m.Fail(key, "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

// saa.mode and saa.predict: the predictive SAA (core/predict/predictive_saa.h). Its bubble,
// horizon, tracker, evasion, reference and governor settings are keys; the rest comes from
// keys that already say it: T_frame from perception_hz, T_lat from latency_s plus the
// vehicle's response, theta_max from control.max_tilt_deg, D_grid and the stereo windows
// from the grid and stereo blocks.
void LoadPredict(YamlMap& saa, double max_tilt_deg, SaaConfig* c) {
  const std::string mode = saa.GetString("mode", "paper");
  if (mode != "paper" && mode != "predictive") saa.Fail("mode", "expected paper or predictive");
  c->params.mode = mode == "predictive" ? SaaMode::kPredictive : SaaMode::kPaper;
  // Why each range: beyond it the stage's model stops meaning anything for a multirotor.
  constexpr Bound kHorizonS{0.1, 10, "[s] a prediction horizon: constant-velocity paths are no forecast beyond 10 s"};
  constexpr Bound kResponseS{0, 1, "[s] attitude loop and rotor lag; a vehicle slower than 1 s cannot dodge"};
  constexpr Bound kFraction{0.05, 1, "a share of g tan(max_tilt): above 1 asks for more than the tilt gives"};
  constexpr Bound kSigmaA{0.01, 100, "[m/s^2] white-acceleration noise up to 10 g"};
  constexpr Bound kChi2{0.1, 100, "chi-square gate, 3 dof (11.34 is 99 %; 100 accepts anything)"};
  constexpr Bound kCoastS{0, 10, "[s] a coasting track's life; a 10 s old prediction is no memory of anything"};
  constexpr Bound kSpeedMps{0, 50, "[m/s] up to 50 m/s, far beyond any object a multirotor can dodge"};
  constexpr Bound kSigmaPx{0, 10, "[px] sub-pixel disparity error; 10 px is no stereo"};
  constexpr Bound kPenaltyM{0, 100, "[m] a cost added to a candidate's distance to the waypoint"};
  constexpr Bound kReachM{0.1, 20, "[m] evasive setpoints beyond 20 m leave the 6 m ROI far behind"};
  constexpr Bound kJerk{0.1, 1000, "[m/s^3] jerk limit; tilt rate is about j / g"};
  predict::PredictiveParams& p = c->params.predict;
  YamlMap m = saa.Sub("predict");
  const double s = m.GetInRange("bubble_radius_m", p.threat.bubble_radius_m, kBubbleM);
  const double horizon = m.GetInRange("horizon_s", p.threat.horizon_s, kHorizonS);
  const double response = m.GetInRange("response_s", 0.04, kResponseS);
  p.tracker.sigma_a_mps2 = m.GetInRange("sigma_a_mps2", p.tracker.sigma_a_mps2, kSigmaA);
  p.tracker.gate_chi2 = m.GetInRange("gate_chi2", p.tracker.gate_chi2, kChi2);
  p.tracker.confirm_hits = WholeNumber(m, "confirm_hits", p.tracker.confirm_hits, 1, 10);
  p.tracker.confirm_window = WholeNumber(m, "confirm_window", p.tracker.confirm_window, 1, 10);
  if (p.tracker.confirm_hits > p.tracker.confirm_window) m.Fail("confirm_hits", "must not exceed confirm_window");
  p.tracker.coast_s = m.GetInRange("coast_s", p.tracker.coast_s, kCoastS);
  p.tracker.static_extent_m = m.GetInRange("static_extent_m", p.tracker.static_extent_m, kExtentM);
  p.tracker.static_speed_mps = m.GetInRange("static_speed_mps", p.tracker.static_speed_mps, kSpeedMps);
  p.tracker.sigma_d_px = m.GetInRange("sigma_d_px", p.tracker.sigma_d_px, kSigmaPx);
  p.evasion.side_penalty_m = m.GetInRange("side_penalty_m", p.evasion.side_penalty_m, kPenaltyM);
  p.evasion.blind_penalty_m = m.GetInRange("blind_penalty_m", p.evasion.blind_penalty_m, kPenaltyM);
  p.evasion.hysteresis_m = m.GetInRange("hysteresis_m", p.evasion.hysteresis_m, kPenaltyM);
  p.evasion.max_reach_m = m.GetInRange("max_reach_m", p.evasion.max_reach_m, kReachM);
  predict::EvasiveParams& r = p.evasion.reference;
  r.accel_fraction = m.GetInRange("accel_fraction", r.accel_fraction, kFraction);
  r.max_jerk_mps3 = m.GetInRange("max_jerk_mps3", r.max_jerk_mps3, kJerk);
  r.max_speed_mps = m.GetInRange("max_speed_mps", r.max_speed_mps, kSpeed);
  r.brake_fraction = m.GetInRange("brake_fraction", r.brake_fraction, kFraction);
  r.max_descent_accel_mps2 = m.GetInRange("max_descent_accel_mps2", r.max_descent_accel_mps2, kDescentAccel);
  p.governor.uncovered_margin_m = m.GetInRange("uncovered_margin_m", p.governor.uncovered_margin_m, kMarginM);
  p.go_around = m.GetBool("go_around", p.go_around);
  p.early_resume = m.GetBool("early_resume", p.early_resume);
  m.Finish();
  // One bubble, horizon, latency, frame period and tilt for every stage.
  const double frame_s = 1.0 / c->perception_hz;
  const double latency = c->latency_s + response;
  p.threat.bubble_radius_m = p.evasion.bubble_radius_m = p.governor.bubble_radius_m = s;
  p.threat.horizon_s = p.evasion.horizon_s = horizon;
  p.threat.latency_s = p.governor.latency_s = latency;
  p.threat.frame_period_s = p.governor.frame_period_s = frame_s;
  p.threat.max_tilt_deg = r.max_tilt_deg = max_tilt_deg;
  // The bubble and the governor plan with the deceleration the evasive reference brakes
  // at, a_dec = brake_fraction a_max: with more (the stages' 0.6 g tan(theta_max)) a
  // threat is raised where the reference can no longer stop, and no evasion is feasible.
  p.threat.brake_fraction = r.brake_fraction * r.accel_fraction;
  p.governor.brake_accel_mps2 = predict::BrakeAcceleration(p.threat);
  p.tracker.cell_m = c->params.grid.roi_cell_m;
  p.evasion.lattice_spacing_m = c->params.grid.roi_cell_m;
  p.coverage.census_window = c->params.stereo.census_window;
  p.coverage.aggregation_window = c->params.stereo.aggregation_window;
  p.coverage.num_disparities = c->params.stereo.num_disparities;
  p.coverage.z_max_m = c->params.grid.outer_range_m;
}

void LoadSaa(YamlMap m, double max_tilt_deg, SaaConfig* c) {
  c->enabled = m.GetBool("enabled", c->enabled);
  c->perception_hz = m.GetInRange("perception_hz", c->perception_hz, kRateHz);
  c->latency_s = m.GetInRange("latency_s", c->latency_s, kLatency);
  c->evasive_bandwidth_radps = m.GetInRange("evasive_bandwidth_radps", c->evasive_bandwidth_radps, kBandwidth);
  c->params.min_altitude_m = m.GetInRange("min_altitude_m", c->params.min_altitude_m, kAltitude);
  // More than one thread per pair has nothing to do; 16 is far above the three pairs.
  c->params.threads = WholeNumber(m, "threads", c->params.threads, 1, 16);
  SaaParams& p = c->params;
  YamlMap st = m.Sub("stereo");
  p.stereo.num_disparities = WholeNumber(st, "num_disparities", p.stereo.num_disparities, 64, 256);
  if (p.stereo.num_disparities % 64) st.Fail("num_disparities", "expected 64, 128, 192 or 256 (SIMD lanes)");
  p.stereo.census_window = WholeNumber(st, "census_window", p.stereo.census_window, 3, 9);
  if (p.stereo.census_window % 2 == 0) st.Fail("census_window", "expected an odd window");
  p.stereo.aggregation_window = WholeNumber(st, "aggregation_window", p.stereo.aggregation_window, 1, 19);
  if (p.stereo.aggregation_window % 2 == 0) st.Fail("aggregation_window", "expected an odd window");
  p.stereo.lr_check = st.GetBool("lr_check", p.stereo.lr_check);
  p.stereo.lr_max_diff_px = WholeNumber(st, "lr_max_diff_px", p.stereo.lr_max_diff_px, 0, 64);
  p.stereo.texture_check = st.GetBool("texture_check", p.stereo.texture_check);
  p.stereo.texture_min_grad = st.GetInRange("texture_min_grad", p.stereo.texture_min_grad, kGrey);
  p.stereo.uniqueness_check = st.GetBool("uniqueness_check", p.stereo.uniqueness_check);
  p.stereo.uniqueness_ratio = st.GetInRange("uniqueness_ratio", p.stereo.uniqueness_ratio, kRatio);
  p.stereo.uniqueness_basin = st.GetBool("uniqueness_basin", p.stereo.uniqueness_basin);
  p.stereo.mean_cost_check = st.GetBool("mean_cost_check", p.stereo.mean_cost_check);
  p.stereo.mean_cost_ratio = st.GetInRange("mean_cost_ratio", p.stereo.mean_cost_ratio, kUnitRatio);
  p.stereo.border_reduced_range = st.GetBool("border_reduced_range", p.stereo.border_reduced_range);
  p.stereo.fill_max_gap_px = WholeNumber(st, "fill_max_gap_px", p.stereo.fill_max_gap_px, 0, 64);
  p.stereo.fill_max_step_px = st.GetNonNegative("fill_max_step_px", p.stereo.fill_max_step_px);
  {  // kernels: a name, and one this CPU runs
    const std::string simd(stereo::SimdPathName(p.stereo.simd));
    const std::optional<stereo::SimdPath> path = stereo::ParseSimdPath(st.GetString("simd", simd));
    if (!path) st.Fail("simd", "expected auto, avx512, avx2 or scalar");
    if (!stereo::SimdPathSupported(*path)) st.Fail("simd", "this CPU lacks " + stereo::SimdPathRequirement(*path));
    p.stereo.simd = *path;
    try {  // auto reads SAA_SIMD: a bad value is bad input too
      stereo::ResolveSimdPath(p.stereo.simd);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("environment: ") + e.what());
    }
  }
  c->matcher = st.GetString("matcher", c->matcher);
  if (c->matcher != "census" && c->matcher != "opencv_bm" && c->matcher != "opencv_sgbm") {
    st.Fail("matcher", "expected census, opencv_bm or opencv_sgbm");
  }
  st.Finish();
  YamlMap g = m.Sub("grid");
  p.grid.roi_cell_m = g.GetInRange("roi_cell_m", p.grid.roi_cell_m, kCellM);
  p.grid.roi_half_extent_m = g.GetVec3InRange("roi_half_extent_m", p.grid.roi_half_extent_m, kExtentM);
  p.grid.shell_cell_m = g.GetInRange("shell_cell_m", p.grid.shell_cell_m, kCellM);
  p.grid.outer_range_m = g.GetInRange("outer_range_m", p.grid.outer_range_m, kRangeM);
  p.grid.drop_ground = g.GetBool("drop_ground", p.grid.drop_ground);
  p.grid.ground_margin_m = g.GetInRange("ground_margin_m", p.grid.ground_margin_m, kMarginM);
  p.grid.count_threshold = WholeNumber(g, "count_threshold", p.grid.count_threshold, 0, 1000000);
  p.grid.distance_scaled_threshold = g.GetBool("distance_scaled_threshold", p.grid.distance_scaled_threshold);
  p.grid.threshold_ref_range_m = g.GetInRange("threshold_ref_range_m", p.grid.threshold_ref_range_m, kRangeM);
  p.grid.threshold_floor = g.GetInRange("threshold_floor", p.grid.threshold_floor, kCount);
  try {
    (void)grid::MakeGridLayout(p.grid);
  } catch (const std::invalid_argument& e) {
    g.Fail("", e.what());
  }
  g.Finish();
  YamlMap cc = m.Sub("cc");
  p.cc.enabled = cc.GetBool("enabled", p.cc.enabled);
  p.cc.connectivity = WholeNumber(cc, "connectivity", p.cc.connectivity, 6, 26);
  if (p.cc.connectivity != 6 && p.cc.connectivity != 18 && p.cc.connectivity != 26) {
    cc.Fail("connectivity", "expected 6, 18 or 26");
  }
  p.cc.min_cells = WholeNumber(cc, "min_cells", p.cc.min_cells, 1, 100000);
  cc.Finish();
  YamlMap t = m.Sub("temporal");
  p.temporal.grid_cell_m = p.grid.roi_cell_m;  // D_grid is one number
  p.temporal.probability_threshold = t.GetPositive("probability_threshold", p.temporal.probability_threshold);
  if (p.temporal.probability_threshold > 1) t.Fail("probability_threshold", "expected T in (0, 1]");
  p.temporal.history_frames = WholeNumber(t, "history_frames", p.temporal.history_frames, 1, 1000);
  p.temporal.use_quantile = t.GetBool("use_quantile", p.temporal.use_quantile);
  p.temporal.quantile = t.GetPositive("quantile", p.temporal.quantile);
  if (p.temporal.quantile > 1) t.Fail("quantile", "expected a quantile in (0, 1]");
  p.temporal.ego_motion_compensation = t.GetBool("ego_motion_compensation", p.temporal.ego_motion_compensation);
  t.Finish();
  YamlMap a = m.Sub("avoid");
  p.avoid.bubble_radius_m = a.GetInRange("bubble_radius_m", p.avoid.bubble_radius_m, kBubbleM);
  p.avoid.lattice_spacing_m = a.GetInRange("lattice_spacing_m", p.grid.roi_cell_m / 2, kSpacingM);
  p.avoid.min_radius_m = a.GetInRange("min_radius_m", p.grid.roi_cell_m / 2, kSpacingM);
  try {
    // The largest search lattice a frame builds: the bubble's, at this spacing.
    (void)avoid::SearchLatticeSize(p.avoid.bubble_radius_m, p.avoid.lattice_spacing_m);
  } catch (const std::invalid_argument& e) {
    a.Fail(a.Has("lattice_spacing_m") ? "lattice_spacing_m" : "bubble_radius_m", e.what());
  }
  a.Finish();
  LoadPredict(m, max_tilt_deg, c);
  m.Finish();
}

void LoadExplore(YamlMap m, ExploreConfig* c) {
  c->enabled = m.GetBool("enabled", c->enabled);
  c->depth_camera = m.GetString("depth_camera", c->depth_camera);
  c->depth_hz = m.GetInRange("depth_hz", c->depth_hz, kRateHz);
  explore::ExploreParams& p = c->params;
  p.flight_height_m = m.GetInRange("flight_height_m", p.flight_height_m, kFlightHeightM);
  p.map_min_W = m.GetVec2InRange("map_min", p.map_min_W, kCoordinate);
  p.map_max_W = m.GetVec2InRange("map_max", p.map_max_W, kCoordinate);
  if ((p.map_max_W.array() <= p.map_min_W.array()).any()) m.Fail("map_max", "must exceed map_min on both axes");
  p.map2d.resolution_m = m.GetInRange("grid_resolution_m", p.map2d.resolution_m, kMapResolutionM);
  p.map3d.resolution_m = m.GetInRange("map_resolution_m", p.map3d.resolution_m, kMapResolutionM);
  try {
    (void)planning::MakeGridShape(p.map_max_W - p.map_min_W, p.map2d.resolution_m);
  } catch (const std::invalid_argument& e) {
    m.Fail(m.Has("map_max") ? "map_max" : m.Has("map_min") ? "map_min" : "grid_resolution_m", e.what());
  }
  p.band_half_m = m.GetInRange("band_half_m", p.band_half_m, kExtentM);
  p.depth.stride_px = WholeNumber(m, "pixel_stride", p.depth.stride_px, 1, 64);
  p.map3d_stride_px = WholeNumber(m, "map3d_pixel_stride", p.map3d_stride_px, 1, 64);
  p.map3d_every = WholeNumber(m, "map3d_every_frames", p.map3d_every, 1, 64);
  p.depth.max_range_m = m.GetInRange("max_range_m", p.depth.max_range_m, kDepthRangeM);
  p.voxel_leaf_m = m.GetInRange("voxel_leaf_m", p.voxel_leaf_m, kLeafM);
  for (mapping::OctoMapParams* o : {&p.map2d, &p.map3d}) {
    o->prob_hit = m.GetPositive("prob_hit", o->prob_hit);
    o->prob_miss = m.GetPositive("prob_miss", o->prob_miss);
    o->clamping_min = m.GetPositive("clamping_min", o->clamping_min);
    o->clamping_max = m.GetPositive("clamping_max", o->clamping_max);
    o->max_range_m = p.depth.max_range_m;
  }
  if (!(p.map2d.prob_hit > 0.5 && p.map2d.prob_hit < 1)) m.Fail("prob_hit", "expected a probability in (0.5, 1)");
  if (!(p.map2d.prob_miss > 0 && p.map2d.prob_miss < 0.5)) m.Fail("prob_miss", "expected a probability in (0, 0.5)");
  if (!(p.map2d.clamping_min < 0.5 && p.map2d.clamping_max > 0.5 && p.map2d.clamping_max < 1)) {
    m.Fail("clamping_max", "expected clamping_min < 0.5 < clamping_max < 1");
  }
  p.inflation_m = m.GetInRange("inflation_m", p.inflation_m, kTolerance);
  p.limits.max_speed_mps = m.GetInRange("max_speed_mps", p.limits.max_speed_mps, kSpeed);
  p.limits.max_accel_mps2 = m.GetInRange("max_accel_mps2", p.limits.max_accel_mps2, kAccel);
  p.goal_tolerance_m = m.GetInRange("goal_tolerance_m", p.goal_tolerance_m, kTolerance);
  p.stuck_speed_mps = m.GetInRange("stuck_speed_mps", p.stuck_speed_mps, kSpeed);
  p.stuck_time_s = m.GetInRange("stuck_time_s", p.stuck_time_s, kStuckTimeS);
  p.max_yaw_rate = m.GetInRange("max_yaw_rate_dps", p.max_yaw_rate / kDeg, kYawRateDps) * kDeg;
  m.Finish();
}

void LoadNoise(YamlMap m, NoiseParams* n) {
  n->image_sigma = m.GetInRange("image_sigma", n->image_sigma, kGrey);
  const double off = m.GetNonNegative("right_offset_steps", n->right_offset_steps);
  if (off != std::floor(off) || off > 1000) m.Fail("right_offset_steps", "expected a whole number of physics steps <= 1000");
  n->right_offset_steps = static_cast<int>(off);
  n->blobs_per_frame = m.GetInRange("blobs_per_frame", n->blobs_per_frame, kBlobs);
  n->blob_radius_px = static_cast<int>(m.GetInRange("blob_radius_px", n->blob_radius_px, kBlobRadiusPx));
  n->blob_min_disp_px = m.GetInRange("blob_min_disp_px", n->blob_min_disp_px, kDisparityPx);
  n->blob_max_disp_px = m.GetInRange("blob_max_disp_px", n->blob_max_disp_px, kDisparityPx);
  if (n->blob_max_disp_px < n->blob_min_disp_px) m.Fail("blob_max_disp_px", "must be >= blob_min_disp_px");
  n->drop_prob = m.GetNonNegative("drop_prob", n->drop_prob);
  if (n->drop_prob > 1) m.Fail("drop_prob", "expected a probability in [0, 1]");
  n->attitude_sigma_deg = m.GetInRange("attitude_sigma_deg", n->attitude_sigma_deg, kAttitudeSigma);
  m.Finish();
}

std::vector<Event> LoadEvents(const YAML::Node& node, const std::string& file,
                              const std::set<std::string>* overridden) {
  std::vector<Event> out;
  if (!node || node.IsNull()) return out;
  if (!node.IsSequence()) YamlMap(YAML::Node(), file, "events", overridden).Fail("", "expected a list of events");
  for (size_t i = 0; i < node.size(); ++i) {
    YamlMap m(node[i], file, "events." + std::to_string(i), overridden);
    Event e;
    e.t = m.GetInRange("t_s", 0, kEventTimeS);
    const bool launch = m.Has("launch"), teleport = m.Has("teleport");
    if (launch == teleport) m.Fail("", "give exactly one of 'launch: BODY' or 'teleport: BODY'");
    e.kind = launch ? Event::Kind::kLaunch : Event::Kind::kTeleport;
    e.body = m.RequireString(launch ? "launch" : "teleport");
    if (m.Has("position")) e.p_W = m.GetVec3InRange("position", Eigen::Vector3d::Zero(), kCoordinate);
    if (m.Has("yaw_deg")) e.yaw = m.GetInRange("yaw_deg", 0, kAngleDeg) * kDeg;
    if (!launch && !e.p_W) m.Fail("position", "a teleport needs a position");
    e.v_W = m.GetVec3InRange("velocity", e.v_W, kVelocity);
    e.w_W = m.GetVec3InRange("spin_dps", Eigen::Vector3d::Zero(), kSpinDps) * kDeg;
    e.lift_s = m.GetInRange("lift_s", 0, kLiftS);
    if (!launch && (m.Has("velocity") || m.Has("spin_dps") || m.Has("lift_s"))) {
      m.Fail("velocity", "only a launch sets velocity, spin and lift");
    }
    m.Finish();
    out.push_back(e);
  }
  return out;
}

}  // namespace

namespace {

// "FILE:LINE:COL: key 'k'" for key in m, as YamlMap::Fail words it.
std::string KeyWhere(const YamlMap& m, const std::string& key) {
  try {
    m.Fail(key, "");
  } catch (const InputError& e) {
    std::string w = e.what();
    if (w.size() >= 2 && w.compare(w.size() - 2, 2, ": ") == 0) w.resize(w.size() - 2);
    return w;
  }
  return m.file();
}

// The default rig: the M100's three pairs, each 0.13 m out along its own axis.
StereoPairConfig DefaultPair(const std::string& name, double yaw_deg) {
  StereoPairConfig p;
  p.name = name;
  p.yaw_deg = yaw_deg;
  p.p_BC = 0.13 * Eigen::Vector3d(std::cos(yaw_deg * kDeg), std::sin(yaw_deg * kDeg), 0);
  return p;
}

CameraRigConfig LoadCameras(YamlMap m) {
  CameraRigConfig c;
  c.where = KeyWhere(m, "");
  c.baseline_m = m.GetPositive("baseline_m", c.baseline_m);
  c.fovy_deg = m.GetPositive("fovy_deg", c.fovy_deg);
  if (c.fovy_deg >= 180) m.Fail("fovy_deg", "expected a field of view in (0, 180) deg");
  if (m.Has("image_size")) {
    const Eigen::Vector2d wh = m.GetVec2("image_size", Eigen::Vector2d::Zero());
    if (wh.x() != std::floor(wh.x()) || wh.y() != std::floor(wh.y()) || wh.x() < 16 || wh.y() < 16 ||
        wh.x() > 4096 || wh.y() > 4096) {
      m.Fail("image_size", "expected [width, height], whole numbers of pixels in [16, 4096]");
    }
    c.image_size = std::array<int, 2>{static_cast<int>(wh.x()), static_cast<int>(wh.y())};
  }
  c.depth = m.GetBool("depth", c.depth);
  c.depth_p_BC = m.GetVec3("depth_offset", c.depth_p_BC);
  c.depth_fovy_deg = m.GetPositive("depth_fovy_deg", c.depth_fovy_deg);
  if (c.depth_fovy_deg >= 180) m.Fail("depth_fovy_deg", "expected a field of view in (0, 180) deg");
  const YAML::Node pairs = m.Raw("pairs");
  if (!pairs || pairs.IsNull()) {
    c.pairs = {DefaultPair("front", 0), DefaultPair("left", 90), DefaultPair("right", -90)};
  } else {
    if (!pairs.IsMap() || pairs.size() == 0) {
      m.Fail("pairs", "expected a mapping of pair names to {yaw_deg, offset}, e.g. {front: {yaw_deg: 0}}");
    }
    const std::set<std::string> none;
    for (const auto& kv : pairs) {
      const std::string name = kv.first.Scalar();
      YamlMap pm(kv.second, m.file(), "cameras.pairs." + name, &none);
      const double default_yaw = name == "front" ? 0 : name == "left" ? 90 : name == "right" ? -90 : NAN;
      if (std::isnan(default_yaw) && !pm.Has("yaw_deg")) pm.Fail("yaw_deg", "missing (only front, left and right have a default)");
      StereoPairConfig p = DefaultPair(name, pm.GetDouble("yaw_deg", default_yaw));
      p.p_BC = pm.GetVec3("offset", p.p_BC);
      pm.Finish();
      c.pairs.push_back(p);
    }
  }
  m.Finish();
  return c;
}

}  // namespace

VehicleConfig LoadVehicleConfig(const std::string& path) {
  const std::set<std::string> none;
  YamlMap m(LoadYamlFile(path), path, "", &none);
  VehicleConfig v;
  v.config_path = path;
  v.model_path = m.GetExistingPath("model");
  v.body = m.RequireString("body");
  v.rotors = m.GetStrings("rotors");
  v.rotors_where = KeyWhere(m, "rotors");
  if (v.rotors.size() < 4) m.Fail("rotors", "expected the names of at least 4 thrust actuators");
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (v.rotors[i] == v.rotors[j]) {
        m.Fail("rotors", "actuator '" + v.rotors[i] + "' is listed twice (entries " + std::to_string(j + 1) +
                             " and " + std::to_string(i + 1) + "); each rotor once");
      }
    }
  }
  v.motor_tau_s = m.GetInRange("motor_tau_s", v.motor_tau_s, kMotorTau);
  if (m.Has("thrust_max_n")) v.thrust_max_n = m.GetInRange("thrust_max_n", 1, kThrustN);
  v.thrust_where = KeyWhere(m, "thrust_max_n");
  v.yaw_where = KeyWhere(m, "yaw_coeff_m");
  if (m.Has("yaw_coeff_m")) {
    const YAML::Node y = m.Raw("yaw_coeff_m");
    if (y.IsSequence()) {
      if (y.size() != v.rotors.size()) {
        m.Fail("yaw_coeff_m", "expected one signed value per rotor (" + std::to_string(v.rotors.size()) + "), got " +
                                  std::to_string(y.size()));
      }
      for (const auto& e : y) {
        double k = 0;
        if (!e.IsScalar() || !YAML::convert<double>::decode(e, k) || !std::isfinite(k) ||
            k < kYawCoeff.lo || k > kYawCoeff.hi) {
          m.Fail("yaw_coeff_m", std::string("expected numbers in [-10, 10] ") + kYawCoeff.why);
        }
        v.yaw_coeff_list_m.push_back(k);
      }
    } else {
      double k = 0;
      if (!y.IsScalar() || !YAML::convert<double>::decode(y, k) || !std::isfinite(k) || k == 0 ||
          k < kYawCoeff.lo || k > kYawCoeff.hi) {
        m.Fail("yaw_coeff_m", "expected a non-zero number [N m/N] or a list of one per rotor");
      }
      v.yaw_coeff_m = k;
    }
  }
  if (m.Raw("cameras")) v.cameras = LoadCameras(m.Sub("cameras"));  // `cameras:` alone or {}: the M100's rig
  m.Finish();
  return v;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = LoadYamlFile(path);
  std::set<std::string> overridden;
  for (const auto& o : overrides) ApplyOverride(root, o, &overridden);

  Scenario s;
  s.path = path;
  s.overrides = overrides;
  YamlMap top(root, path, "", &overridden);
  s.name = top.RequireString("name");
  s.world_path = top.GetExistingPath("world");
  {
    const std::string vpath = top.GetExistingPath("vehicle");
    s.vehicle = LoadVehicleConfig(vpath);
  }
  s.duration_s = top.GetInRange("duration_s", s.duration_s, kDuration);
  s.seed = top.GetUInt("seed", s.seed);
  s.world_radius_m = top.GetInRange("world_radius_m", s.world_radius_m, kWorldRadius);

  YamlMap start = top.Sub("start");
  s.start.p_W = start.GetVec3InRange("position", s.start.p_W, kCoordinate);
  s.start.yaw = start.GetInRange("yaw_deg", 0, kAngleDeg) * kDeg;
  s.start.roll = start.GetInRange("roll_deg", 0, kAngleDeg) * kDeg;
  s.start.pitch = start.GetInRange("pitch_deg", 0, kAngleDeg) * kDeg;
  s.start.v_W = start.GetVec3InRange("velocity", s.start.v_W, kVelocity);
  start.Finish();

  YamlMap mission = top.Sub("mission");
  for (const auto& row : mission.GetRows("waypoints")) {
    if (row.size() != 3 && row.size() != 4) {
      mission.Fail("waypoints", "each waypoint is [x, y, z] or [x, y, z, yaw_deg]");
    }
    for (size_t i = 0; i < row.size(); ++i) mission.CheckRange("waypoints", row[i], i < 3 ? kCoordinate : kAngleDeg);
    guidance::Waypoint w;
    w.p_W = Eigen::Vector3d(row[0], row[1], row[2]);
    w.yaw = row.size() == 4 ? row[3] * kDeg : std::nan("");
    s.mission.waypoints.push_back(w);
  }
  if (s.mission.waypoints.empty()) {
    // No mission: hold the start pose.
    s.mission.waypoints.push_back({s.start.p_W, s.start.yaw});
  }
  // A waypoint without a yaw keeps the heading it inherits.
  double yaw = s.start.yaw;
  for (auto& w : s.mission.waypoints) {
    if (std::isnan(w.yaw)) w.yaw = yaw;
    yaw = w.yaw;
  }
  s.mission.limits.cruise_speed_mps =
      mission.GetInRange("cruise_speed_mps", s.mission.limits.cruise_speed_mps, kSpeed);
  s.mission.limits.max_accel_mps2 =
      mission.GetInRange("max_accel_mps2", s.mission.limits.max_accel_mps2, kAccel);
  s.mission.limits.max_yaw_rate =
      mission.GetInRange("max_yaw_rate_dps", s.mission.limits.max_yaw_rate / kDeg, kYawRateDps) * kDeg;
  s.mission.goal_tolerance_m = mission.GetInRange("goal_tolerance_m", s.mission.goal_tolerance_m, kTolerance);
  mission.Finish();

  YamlMap rates = top.Sub("rates");
  s.rates.physics_hz = rates.GetInRange("physics_hz", s.rates.physics_hz, kPhysicsHz);
  s.rates.control_hz = rates.GetInRange("control_hz", s.rates.control_hz, kRateHz);
  s.rates.log_hz = rates.GetInRange("log_hz", s.rates.log_hz, kRateHz);
  rates.Finish();

  YamlMap ctl = top.Sub("controller");
  auto gain = [&ctl](const std::string& key, Eigen::Vector3d* g) {
    if (!ctl.Has(key)) return;
    *g = ctl.GetVec3InRange(key, *g, kGain);
  };
  gain("kx", &s.gains.kx);
  gain("kv", &s.gains.kv);
  gain("kR", &s.gains.kR);
  gain("kW", &s.gains.kW);
  s.gains.max_tilt_deg = ctl.GetInRange("max_tilt_deg", s.gains.max_tilt_deg, kTiltDeg);
  ctl.Finish();

  YamlMap pass = top.Sub("pass");
  s.pass.no_collision = pass.GetBool("no_collision", s.pass.no_collision);
  const bool reach_goal_given = pass.Has("reach_goal");
  s.pass.reach_goal = pass.GetBool("reach_goal", s.pass.reach_goal);
  s.pass.allow_ground_contact = pass.GetBool("allow_ground_contact", s.pass.allow_ground_contact);
  if (pass.Has("max_pos_rmse_m")) s.pass.max_pos_rmse_m = pass.GetInRange("max_pos_rmse_m", 1, kRmseM);
  if (pass.Has("max_tilt_deg")) s.pass.max_tilt_deg = pass.GetInRange("max_tilt_deg", 1, kPassTiltDeg);
  if (pass.Has("min_explored_fraction")) {
    s.pass.min_explored_fraction = pass.GetNonNegative("min_explored_fraction", 0);
    if (*s.pass.min_explored_fraction > 1) pass.Fail("min_explored_fraction", "expected a fraction in [0, 1]");
  }
  pass.Finish();

  LoadSaa(top.Sub("saa"), s.gains.max_tilt_deg, &s.saa);
  // Off or on, a rate above the physics rate would be a tick of zero steps.
  if (s.saa.perception_hz > s.rates.physics_hz) top.Sub("saa").Fail("perception_hz", "must divide rates.physics_hz");
  LoadExplore(top.Sub("explore"), &s.explore);
  if (s.explore.depth_hz > s.rates.physics_hz) top.Sub("explore").Fail("depth_hz", "must divide rates.physics_hz");
  if (const std::optional<RateProblem> bad = CheckRates(RatesOf(s))) {
    const size_t dot = bad->key.find('.');
    top.Sub(bad->key.substr(0, dot)).Fail(bad->key.substr(dot + 1), bad->what);
  }
  if (s.explore.enabled && !reach_goal_given) s.pass.reach_goal = false;  // exploration has no goal of its own
  LoadNoise(top.Sub("noise"), &s.noise);
  s.events = LoadEvents(top.Raw("events"), path, &overridden);
  {
    const YAML::Node v = top.Raw("vary");
    if (v && !v.IsNull()) {
      if (!v.IsSequence()) top.Fail("vary", "expected a list of {key, range: [lo, hi]} or {key, choices: [...]}");
      for (size_t i = 0; i < v.size(); ++i) {
        YamlMap m(v[i], path, "vary." + std::to_string(i), &overridden);
        VarySpec spec;
        spec.key = m.RequireString("key");
        if (m.Has("range") == m.Has("choices")) m.Fail("", "give exactly one of 'range: [lo, hi]' or 'choices: [...]'");
        if (m.Has("range")) {
          const YAML::Node r = v[i]["range"];
          if (!r.IsSequence() || r.size() != 2) m.Fail("range", "expected [lo, hi]");
          double lo = 0, hi = 0;
          if (!YAML::convert<double>::decode(r[0], lo) || !YAML::convert<double>::decode(r[1], hi) ||
              !std::isfinite(lo) || !std::isfinite(hi) || hi < lo) {
            m.Fail("range", "expected two finite numbers lo <= hi");
          }
          (void)m.Raw("range");
          spec.range = std::make_pair(lo, hi);
        } else {
          const YAML::Node c = m.Raw("choices");
          if (!c.IsSequence() || c.size() == 0) m.Fail("choices", "expected a non-empty list of values");
          for (const auto& e : c) {
            YAML::Emitter out;
            out << YAML::Flow << e;
            spec.choices.push_back(out.c_str());
          }
        }
        m.Finish();
        s.vary.push_back(spec);
      }
    }
  }
  s.encounter = LoadEncounter(top.Raw("encounter"), path, &overridden);
  s.perturb = LoadPerturb(top.Raw("perturb"), path, &overridden);
  YamlMap metrics = top.Sub("metrics");
  s.metrics.near_miss_m = metrics.GetInRange("near_miss_m", s.metrics.near_miss_m, kTolerance);
  s.metrics.score_perception = metrics.GetBool("score_perception", s.metrics.score_perception);
  s.metrics.score_every_frames =
      WholeNumber(metrics, "score_every_frames", s.metrics.score_every_frames, 1, 1000000);
  metrics.Finish();

  top.Finish();
  return s;
}

}  // namespace saa::sim
