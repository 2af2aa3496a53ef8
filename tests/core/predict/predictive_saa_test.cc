// Tests for core/predict/predictive_saa on synthetic frames (no simulator): the
// probable ROI cells a box or a trunk would fill, frame after frame, with the drone
// following the evasive reference exactly. A box thrown head-on at 6 m/s is dodged with
// room to spare and never braked for; a trunk ahead at 4 m/s triggers avoidance at the
// speed-aware range, not at the paper's 1.5 m, and is flown round without a stop at each
// side-step; an object seen once threatens only inside the paper's bubble; nothing in view
// continues.
#include "core/predict/predictive_saa.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace saa::predict {
namespace {

std::string Fmt(const Eigen::Vector3d& x) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.2f %.2f %.2f)", x.x(), x.y(), x.z());
  return b;
}

std::vector<geometry::StereoRig> M100Rigs() {
  std::vector<geometry::StereoRig> rigs(3);
  const Eigen::Vector3d z_fwd[] = {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  const Eigen::Vector3d x_right[] = {{0, -1, 0}, {1, 0, 0}, {-1, 0, 0}};
  const Eigen::Vector3d pos[] = {{0.13, 0.075, 0}, {-0.075, 0.13, 0}, {0.075, -0.13, 0}};
  for (int i = 0; i < 3; ++i) {
    rigs[i].camera = geometry::CameraFromFovy(320, 240, 73.7398);
    rigs[i].baseline_m = 0.15;
    Eigen::Matrix3d R;
    R.col(0) = x_right[i];
    R.col(2) = z_fwd[i];
    R.col(1) = z_fwd[i].cross(x_right[i]);
    rigs[i].X_BL.linear() = R;
    rigs[i].X_BL.translation() = pos[i];
  }
  return rigs;
}

// ROI cells overlapped by the axis-aligned box centre_G +- half_m (G frame).
std::vector<int> BoxCells(const grid::GridLayout& L, const Eigen::Vector3d& centre_G,
                          const Eigen::Vector3d& half_m) {
  std::vector<int> cells;
  const Eigen::Vector3d lo = (centre_G - half_m + L.roi_half_m) / L.roi_cell_m;
  const Eigen::Vector3d hi = (centre_G + half_m + L.roi_half_m) / L.roi_cell_m;
  for (int k = static_cast<int>(std::floor(lo.z())); k <= static_cast<int>(std::floor(hi.z()));
       ++k) {
    for (int j = static_cast<int>(std::floor(lo.y())); j <= static_cast<int>(std::floor(hi.y()));
         ++j) {
      for (int i = static_cast<int>(std::floor(lo.x())); i <= static_cast<int>(std::floor(hi.x()));
           ++i) {
        const Eigen::Vector3i ijk(i, j, k);
        if ((ijk.array() < 0).any() || (ijk.array() >= L.roi_dims.array()).any()) continue;
        cells.push_back(L.RoiIndex(ijk));
      }
    }
  }
  return cells;
}

// The SAA's input of a level drone at p_W flying v_W at time t_s toward waypoint_W.
PredictiveInput LevelInput(const grid::GridLayout& L, double t_s, const Eigen::Vector3d& p_W,
                           const Eigen::Vector3d& v_W, const Eigen::Vector3d& waypoint_W) {
  PredictiveInput in;
  in.t_s = t_s;
  in.layout = &L;
  in.X_WG = GridPose(0, p_W);
  in.p_WB = p_W;
  in.v_WB_W = v_W;
  in.waypoint_W = waypoint_W;
  in.altitude_m = p_W.z();
  return in;
}

// Flies the drone `steps` 1 ms steps from time t0_s: continuing, its velocity follows
// v_cmd with a 0.3 s lag; evading, it flies the SAA's evasive reference exactly.
// at(p) sees each position.
template <class F>
void Fly(PredictiveSaa& saa, const Eigen::Vector3d& v_cmd, double t0_s, int steps,
         Eigen::Vector3d& p, Eigen::Vector3d& v, F at) {
  for (int k = 1; k <= steps; ++k) {
    if (!saa.evading()) {
      v += (v_cmd - v) * (1e-3 / 0.3);
      p += v * 1e-3;
    } else {
      const RefState s = saa.reference().StateAt(t0_s + k * 1e-3);
      p = s.p;
      v = s.v;
    }
    at(p);
  }
}

struct ThrowResult {
  double min_gap_m = 1e9;  // closest centre-to-centre distance [m]
  int first_avoid = -1;    // frame of the first avoid decision
  int brakes = 0;          // brake decisions
  double max_jump_m = 0;   // largest setpoint change between consecutive avoid frames [m]
};

// A 0.4 m box thrown head-on (0.1 m off the line) at speed_mps from 7 m at a hovering
// drone, 20 Hz frames; the drone flies the evasive reference exactly.
ThrowResult Throw(double speed_mps) {
  const grid::GridLayout L = grid::MakeGridLayout(grid::GridParams{});
  PredictiveSaa saa(M100Rigs());
  const Eigen::Vector3d hover(0, 0, 1.5), box0(7, 0.1, 1.5), box_v(-speed_mps, 0, 0),
      half(0.2, 0.2, 0.2);
  const double dt = 0.05;
  Eigen::Vector3d p = hover, v = Eigen::Vector3d::Zero();
  ThrowResult res;
  std::optional<Eigen::Vector3d> last_setpoint;
  for (int n = 0; n <= static_cast<int>(14 / speed_mps / dt); ++n) {
    const double t = n * dt;
    const Eigen::Vector3d box = box0 + t * box_v;
    PredictiveInput in = LevelInput(L, t, p, v, hover);
    // The box is probable when a pair sees it (its cells inside the ROI).
    std::vector<int> cells;
    if (saa.coverage().SeesPoint_B(box - p)) cells = BoxCells(L, box - p, half);
    in.probable_cells = cells;
    const PredictiveDecision d = saa.Step(in);
    if (getenv("DBG")) {
      std::printf(
          "box frame %d box %s p %s kind %d sp %s feas %d kept %d clear %.2f intr %.3f tracks", n,
          Fmt(box).c_str(), Fmt(p).c_str(), static_cast<int>(d.kind), Fmt(d.setpoint_W).c_str(),
          d.evasion.feasible, d.evasion.kept_current, d.evasion.clearance_m,
          d.evasion.intrusion_ms);
      for (const auto& tk : d.tracks) {
        std::printf(" [%d st%d s%d v %s sv %.2f]", tk.id, static_cast<int>(tk.state), tk.is_static,
                    Fmt(tk.kf.v()).c_str(), tk.kf.SpeedSigma());
      }
      std::printf("\n");
    }
    res.brakes += d.kind == avoid::AvoidKind::kBrake;
    if (d.kind == avoid::AvoidKind::kAvoid) {
      if (res.first_avoid < 0) res.first_avoid = n;
      if (last_setpoint)
        res.max_jump_m = std::max(res.max_jump_m, (d.setpoint_W - *last_setpoint).norm());
      last_setpoint = d.setpoint_W;
    }
    // The drone flies the reference exactly until the next frame; gaps every 1 ms.
    for (int k = 1; k <= 50; ++k) {
      const double tk = t + k * 1e-3;
      if (saa.evading()) {
        const RefState s = saa.reference().StateAt(tk);
        p = s.p;
        v = s.v;
      }
      res.min_gap_m = std::min(res.min_gap_m, (p - (box0 + tk * box_v)).norm());
    }
  }
  std::printf(
      "throw at %.0f m/s: first avoid at frame %d (box %.2f m out), closest centre distance %.2f "
      "m\n",
      speed_mps, res.first_avoid, 7 - speed_mps * res.first_avoid * dt, res.min_gap_m);
  return res;
}

// Contact: the drone's radius (0.33 m, half the M100's 0.65 m wheelbase) plus the box's
// half diagonal (0.35 m).
constexpr double kContact = 0.33 + 0.35;

TEST(PredictiveSaaTest, BoxThrownHeadOnAtFourMetresPerSecondIsDodgedWithRoom) {
  const ThrowResult r = Throw(4.0);
  ASSERT_GE(r.first_avoid, 0);
  EXPECT_EQ(r.brakes, 0);  // never a brake in its path
  EXPECT_GT(r.min_gap_m, kContact + 0.5);
  EXPECT_LE(r.max_jump_m, 3.0 + 1e-9);  // no setpoint jump beyond the reach
}

TEST(PredictiveSaaTest, BoxThrownHeadOnAtSixMetresPerSecondMisses) {
  const ThrowResult r = Throw(6.0);
  ASSERT_GE(r.first_avoid, 0);
  EXPECT_EQ(r.brakes, 0);
  EXPECT_GT(r.min_gap_m, kContact);
  EXPECT_LE(r.max_jump_m, 3.0 + 1e-9);
}

TEST(PredictiveSaaTest, TrunkAheadAtFourMetresPerSecondIsAvoidedAtTheSpeedAwareRange) {
  const grid::GridLayout L = grid::MakeGridLayout(grid::GridParams{});
  PredictiveSaa saa(M100Rigs());
  const Eigen::Vector3d trunk(12, 0, 1.5),
      trunk_half(0.2, 0.2, 3.0);  // a 0.4 m trunk, ground to 4.5 m
  const double dt = 0.05;
  Eigen::Vector3d p(0, 0, 1.5), v(4, 0, 0);
  double range_at_avoid = -1, min_range = 1e9, governed_max = 0;
  bool avoided = false;
  for (int n = 0; n < 100; ++n) {
    PredictiveInput in = LevelInput(L, n * dt, p, v, Eigen::Vector3d(30, 0, 1.5));
    const std::vector<int> cells = BoxCells(L, trunk - p, trunk_half);
    in.probable_cells = cells;
    const PredictiveDecision d = saa.Step(in);
    double nearest = 1e9;  // to the trunk's cell centres, what the SAA sees
    for (const Object& o : d.objects) nearest = std::min(nearest, (o.nearest_W - p).norm());
    if (getenv("DBG")) {
      std::printf(
          "trunk frame %d p %s v %s near %.2f kind %d sp %s feas %d kept %d clear %.2f threats "
          "%zu\n",
          n, Fmt(p).c_str(), Fmt(v).c_str(), nearest, static_cast<int>(d.kind),
          Fmt(d.setpoint_W).c_str(), d.evasion.feasible, d.evasion.kept_current,
          d.evasion.clearance_m, d.threats.size());
    }
    if (d.kind != avoid::AvoidKind::kContinue && !avoided) {
      avoided = true;
      range_at_avoid = nearest;
      EXPECT_EQ(d.kind, avoid::AvoidKind::kAvoid);
      ASSERT_EQ(d.threats.size(), 1u);
      EXPECT_FALSE(d.threats[0].moving);  // the trunk is static, not closing at 4 m/s
      EXPECT_TRUE(d.evasion.feasible);
    }
    // Continuing, the drone cruises at 4 m/s toward the waypoint, governed, its velocity
    // following the command with a 0.3 s lag; avoiding, it flies the reference exactly.
    const Eigen::Vector3d cruise(4, 0, 0);
    const Eigen::Vector3d v_cmd = GovernVelocity(cruise, d.d_free, saa.params().governor);
    EXPECT_LE(v_cmd.norm(), cruise.norm() + 1e-12);
    if (avoided && !saa.evading()) governed_max = std::max(governed_max, v_cmd.norm());
    Fly(saa, v_cmd, n * dt, 50, p, v, [&](const Eigen::Vector3d& q) {
      // Distance to the trunk's true surface (its box).
      min_range = std::min(min_range, ((q - trunk).cwiseAbs() - trunk_half).cwiseMax(0.0).norm());
    });
  }
  ASSERT_TRUE(avoided);
  std::printf(
      "trunk at 4 m/s: avoid at %.2f m, closest approach to its surface %.3f m, final %s, governed "
      "<= %.2f m/s\n",
      range_at_avoid, min_range, Fmt(p).c_str(), governed_max);
  // s_eff(4 m/s) = 3.30 m: the avoid starts within a frame (0.2 m) of it, not at 1.5 m.
  EXPECT_LE(range_at_avoid, 3.30 + 1e-9);
  EXPECT_GT(range_at_avoid, 3.30 - 0.2 - 1e-9);
  // And the drone stays out of the paper's bubble around the trunk's surface, up to the
  // frame-to-frame creep of the governed approach (0.1 m).
  EXPECT_GT(min_range, 1.5 - 0.1);
}

// A trunk dead ahead of a drone cruising at 1.5 m/s to a waypoint beyond it (the suite's
// tree_approach): the drone continues governed, flies the evasive reference exactly when
// evading, and its velocity follows the governed cruise with a 0.3 s lag otherwise.
// Returns the time it passes 1 m beyond the trunk (-1: never within 40 s) and the closest
// approach of its centre to the trunk's surface.
struct PassResult {
  double pass_time_s = -1;
  double min_range_m = 1e9;
};
PassResult FlyPastTrunk(bool go_around, bool early_resume = true) {
  const grid::GridLayout L = grid::MakeGridLayout(grid::GridParams{});
  // The scenario loader's settings for 10 Hz frames and 50 ms latency: one braking
  // deceleration (the evasive reference's) for the bubble and the governor.
  PredictiveParams params;
  params.go_around = go_around;
  params.early_resume = early_resume;
  params.threat.latency_s = params.governor.latency_s = 0.05 + 0.04;
  params.threat.frame_period_s = params.governor.frame_period_s = 0.1;
  params.threat.brake_fraction =
      params.evasion.reference.brake_fraction * params.evasion.reference.accel_fraction;
  params.governor.brake_accel_mps2 = BrakeAcceleration(params.threat);
  PredictiveSaa saa(M100Rigs(), params);
  // A 0.4 m trunk from the ground to 3 m under a 2.2 m wide canopy up to 5 m: the drone at
  // 2 m cannot pass under it (1 m to the canopy, less than the bubble).
  const Eigen::Vector3d trunk(6, 0, 1.5), trunk_half(0.2, 0.2, 1.5), goal(12, 0, 2);
  const Eigen::Vector3d canopy(6, 0, 4), canopy_half(1.1, 1.1, 1.0);
  const double dt = 0.1, cruise = 1.5;  // 10 Hz frames, as the suite
  Eigen::Vector3d p(0, 0, 2), v = Eigen::Vector3d::Zero();
  PassResult res;
  for (int n = 0; n < 400 && res.pass_time_s < 0; ++n) {
    PredictiveInput in = LevelInput(L, n * dt, p, v, goal);
    in.resume_speed_mps = cruise;
    std::vector<int> cells = BoxCells(L, trunk - p, trunk_half);
    for (int c : BoxCells(L, canopy - p, canopy_half)) cells.push_back(c);
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    in.probable_cells = cells;
    const PredictiveDecision d = saa.Step(in);
    const Eigen::Vector3d to_goal = goal - p;
    const Eigen::Vector3d want = to_goal.norm() > 1e-9 ? Eigen::Vector3d(to_goal.normalized() * cruise)
                                                       : Eigen::Vector3d::Zero();
    const Eigen::Vector3d v_cmd = GovernVelocity(want, d.d_free, saa.params().governor);
    Fly(saa, v_cmd, n * dt, 100, p, v, [&](const Eigen::Vector3d& q) {
      const double gap = ((q - trunk).cwiseAbs() - trunk_half).cwiseMax(0.0).norm();
      const double gap_c = ((q - canopy).cwiseAbs() - canopy_half).cwiseMax(0.0).norm();
      res.min_range_m = std::min({res.min_range_m, gap, gap_c});
    });
    if (p.x() > trunk.x() + 1.0) res.pass_time_s = (n + 1) * dt;
  }
  std::printf(
      "trunk ahead, go_around %d, early_resume %d: passed at %.1f s, closest approach to its "
      "surface %.2f m\n",
      go_around, early_resume, res.pass_time_s, res.min_range_m);
  return res;
}

TEST(PredictiveSaaTest, TrunkDeadAheadIsFlownAroundNotHeldBefore) {
  const PassResult r = FlyPastTrunk(true);
  // 7 m at 1.5 m/s is under 5 s; going around and the governed approach take longer,
  // but well inside tree_approach's 20 s.
  EXPECT_GT(r.pass_time_s, 0);
  EXPECT_LT(r.pass_time_s, 15);
  // Out of the bubble around the surface, up to the creep of the governed approach.
  EXPECT_GT(r.min_range_m, 1.5 - 0.1);
  // Ranked by the straight line to the waypoint, the setpoints end on the bubble before
  // the trunk: the drone creeps from hold to hold and takes far longer, if it passes.
  const PassResult held = FlyPastTrunk(false);
  EXPECT_TRUE(held.pass_time_s < 0 || held.pass_time_s > r.pass_time_s + 5) << held.pass_time_s;
}

TEST(PredictiveSaaTest, GoingRoundATrunkDoesNotStopAtEachSideStep) {
  // Settling at every setpoint before resuming: each side-step ends in a stop, the resumed
  // cruise toward the waypoint is threatened again, and the next side-step starts from rest.
  const PassResult settled = FlyPastTrunk(true, false);
  const PassResult on = FlyPastTrunk(true, true);
  ASSERT_GT(settled.pass_time_s, 0);
  ASSERT_GT(on.pass_time_s, 0);
  // Measured 11.1 s settled against 7.4 s; 2 s is well over the jitter of a 10 Hz frame
  // schedule.
  EXPECT_LT(on.pass_time_s, settled.pass_time_s - 2) << on.pass_time_s << " vs " << settled.pass_time_s;
  EXPECT_GT(on.min_range_m, 1.5 - 0.1);  // the same bubble, up to the governed creep
}

TEST(PredictiveSaaTest, AnObjectSeenOnceThreatensOnlyInsideThePapersBubble) {
  // A 0.4 m blob ahead of a drone cruising at 2 m/s, in its first frame (a tentative
  // track): at 2 m it is inside the speed-aware range (s_eff about 2.3 m at 2 m/s) but
  // outside the paper's 1.5 m bubble, at 1.2 m inside both.
  const grid::GridLayout L = grid::MakeGridLayout(grid::GridParams{});
  const Eigen::Vector3d p(0, 0, 2), v(2, 0, 0), goal(10, 0, 2), half(0.2, 0.2, 0.2);
  for (const double ahead_m : {2.0, 1.2}) {
    PredictiveSaa saa(M100Rigs());
    PredictiveInput in = LevelInput(L, 0, p, v, goal);
    const std::vector<int> cells = BoxCells(L, Eigen::Vector3d(ahead_m + 0.2, 0, 0), half);
    in.probable_cells = cells;
    const PredictiveDecision d = saa.Step(in);
    ASSERT_EQ(saa.tracker().tracks().size(), 1u);
    EXPECT_EQ(saa.tracker().tracks()[0].state, TrackState::kTentative);
    if (ahead_m > 1.5) {
      EXPECT_TRUE(d.threats.empty()) << ahead_m;
      EXPECT_EQ(d.kind, avoid::AvoidKind::kContinue);
      // Confirmed in the next frame, the same blob is a threat at the speed-aware range.
      PredictiveInput next = LevelInput(L, 0.1, p, v, goal);
      next.probable_cells = cells;
      EXPECT_FALSE(saa.Step(next).threats.empty());
    } else {
      ASSERT_EQ(d.threats.size(), 1u) << ahead_m;
      EXPECT_TRUE(d.threats[0].verdict.floor);
    }
  }
}

TEST(PredictiveSaaTest, NothingInViewContinuesAndTheRearIsBlind) {
  const grid::GridLayout L = grid::MakeGridLayout(grid::GridParams{});
  PredictiveSaa saa(M100Rigs());
  PredictiveInput in;
  in.layout = &L;
  in.p_WB = Eigen::Vector3d(0, 0, 2);
  in.X_WG = GridPose(0, in.p_WB);
  in.waypoint_W = Eigen::Vector3d(5, 0, 2);
  in.altitude_m = 2;
  const PredictiveDecision d = saa.Step(in);
  EXPECT_EQ(d.kind, avoid::AvoidKind::kContinue);
  EXPECT_EQ(d.setpoint_W, in.waypoint_W);
  EXPECT_FALSE(saa.evading());
  const auto& dirs = CubeDirections();
  for (int k = 0; k < kNumDirections; ++k) {
    if (dirs[k].isApprox(Eigen::Vector3d(-1, 0, 0))) {
      EXPECT_EQ(d.d_free[k], 1.5 + 1.0);  // behind: no pair
    }
    if (dirs[k].isApprox(Eigen::Vector3d(1, 0, 0))) {
      EXPECT_EQ(d.d_free[k], 6.0);  // ahead: to the ROI's face
    }
    if (dirs[k].isApprox(Eigen::Vector3d(0, 0, 1))) {
      EXPECT_EQ(d.d_free[k], 1.5 + 1.0);  // up: no pair
    }
  }
}

}  // namespace
}  // namespace saa::predict
