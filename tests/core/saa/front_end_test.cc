// Tests core/saa/front_end.cc, paper.cc and stereo_stage.cc against independent
// geometry: the grid frame G turns with the drone's yaw only (Godaliyadda, Kwon, Moore,
// Cheng, "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones": the OG
// is gravity-aligned and drone-centred), points of every pair land in G where
// equations (1)-(2) and the rig's pose put them, the paper's avoid setpoints respect
// the altitude floor, and the stereo stage's threads change nothing.
#include "core/saa/front_end.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/saa/paper.h"
#include "core/saa/stereo_stage.h"
#include "core/stereo/disparity.h"

namespace saa {
namespace {

// Matrix products of a few doubles: rounding only.
constexpr double kTol = 1e-9;

Eigen::Matrix3d Rzyx(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A pair looking along body direction (cos a, sin a, 0), offset 0.1 m along it.
geometry::StereoRig Rig(const char* name, double azimuth) {
  geometry::StereoRig rig;
  rig.name = name;
  rig.camera = geometry::CameraFromFovy(320, 240, 60.0);
  rig.baseline_m = 0.15;
  const Eigen::Vector3d z_B(std::cos(azimuth), std::sin(azimuth), 0);  // optical axis
  const Eigen::Vector3d y_B(0, 0, -1);                                 // image down
  Eigen::Matrix3d R_BC;
  R_BC << y_B.cross(z_B), y_B, z_B;  // columns: x right, y down, z forward
  rig.X_BL.linear() = R_BC;
  rig.X_BL.translation() = 0.1 * z_B;
  return rig;
}

std::vector<geometry::StereoRig> ThreeRigs() {
  return {Rig("front", 0), Rig("left", M_PI / 2), Rig("right", -M_PI / 2)};
}

// Disparities with one valid pixel at the principal point of pair `which`, depth z_m.
std::vector<cv::Mat1f> OnePixel(const std::vector<geometry::StereoRig>& rigs, size_t which, double z_m) {
  std::vector<cv::Mat1f> d;
  for (size_t i = 0; i < rigs.size(); ++i) {
    cv::Mat1f img(240, 320, stereo::kInvalidDisparity);
    // The principal point (159.5, 119.5) is between pixels; use a pixel and its exact ray.
    if (i == which) img(120, 160) = static_cast<float>(rigs[i].camera.f_px * rigs[i].baseline_m / z_m);
    d.push_back(img);
  }
  return d;
}

TEST(FrontEndGridFrame, TurnsWithYawOnlyAndSitsAtTheBody) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), tilt(-1.2, 1.2);
  for (int i = 0; i < 200; ++i) {
    const double yaw = angle(rng), pitch = tilt(rng), roll = tilt(rng);
    const Eigen::Vector3d p(1, -2, 3);
    const Eigen::Isometry3d X_WG = GridFrame(Rzyx(yaw, pitch, roll), p);
    EXPECT_LT((X_WG.linear() - Rzyx(yaw, 0, 0)).norm(), kTol);
    EXPECT_LT((X_WG.translation() - p).norm(), kTol);
    EXPECT_NEAR(X_WG.linear()(2, 2), 1.0, kTol);  // gravity-aligned
  }
}

// The points of disparities seen at attitude R_WB, in G, within the default 20 m range.
std::vector<Eigen::Vector3d> Points(const std::vector<geometry::StereoRig>& rigs, const std::vector<cv::Mat1f>& d,
                                    const Eigen::Matrix3d& R_WB, double range_m = grid::GridParams{}.outer_range_m) {
  std::vector<Eigen::Vector3d> pts;
  PointsInGrid(rigs, d, R_WB, range_m, pts);
  return pts;
}

TEST(FrontEndPointsInGrid, EachPairsPointLandsWhereItsRigAndAttitudePutIt) {
  const std::vector<geometry::StereoRig> rigs = ThreeRigs();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), tilt(-0.5, 0.5);
  for (size_t which = 0; which < rigs.size(); ++which) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Matrix3d R_WB = Rzyx(angle(rng), tilt(rng), tilt(rng));
      const double z = 4.0;
      const std::vector<Eigen::Vector3d> pts = Points(rigs, OnePixel(rigs, which, z), R_WB);
      ASSERT_EQ(pts.size(), 1u);
      // Independently: the pixel's ray in C, to B by the rig, to W by the attitude, to G by -yaw.
      const geometry::PinholeCamera& c = rigs[which].camera;
      const double zf = rigs[which].camera.f_px * rigs[which].baseline_m /
                        static_cast<float>(c.f_px * rigs[which].baseline_m / z);  // the float disparity's depth
      const Eigen::Vector3d p_C((160 - c.cx) * zf / c.f_px, (120 - c.cy) * zf / c.f_px, zf);
      const Eigen::Vector3d p_B = rigs[which].X_BL * p_C;
      const Eigen::Vector3d p_G = Rzyx(std::atan2(R_WB(1, 0), R_WB(0, 0)), 0, 0).transpose() * (R_WB * p_B);
      EXPECT_LT((pts[0] - p_G).norm(), 1e-6) << rigs[which].name;
    }
  }
}

TEST(FrontEndPointsInGrid, ALevelDroneSeesFrontLeftAndRightAlongGsAxes) {
  const std::vector<geometry::StereoRig> rigs = ThreeRigs();
  const Eigen::Vector3d expected_dir[] = {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  for (size_t which = 0; which < rigs.size(); ++which) {
    // Any yaw: G turns with it, so the directions in G do not change.
    for (double yaw : {0.0, 1.0, -2.5}) {
      const auto pts = Points(rigs, OnePixel(rigs, which, 5.0), Rzyx(yaw, 0, 0));
      ASSERT_EQ(pts.size(), 1u);
      EXPECT_GT(pts[0].dot(expected_dir[which]), 5.0) << rigs[which].name;  // 5 m plus the 0.1 m offset
      EXPECT_LT((pts[0] - pts[0].dot(expected_dir[which]) * expected_dir[which]).norm(), 0.05);  // half a pixel off axis
    }
  }
}

TEST(FrontEndPointsInGrid, PointsBeyondTheOuterRangeAreDropped) {
  const std::vector<geometry::StereoRig> rigs = ThreeRigs();
  const double range = grid::GridParams{}.outer_range_m;
  EXPECT_EQ(Points(rigs, OnePixel(rigs, 0, range - 1), Eigen::Matrix3d::Identity()).size(), 1u);
  EXPECT_EQ(Points(rigs, OnePixel(rigs, 0, range + 1), Eigen::Matrix3d::Identity()).size(), 0u);
}

// A wall of points 1 m ahead, low over the ground: the paper's avoid setpoint never
// goes below min_altitude_m, and without the floor it would.
TEST(PaperAlgorithm, AvoidSetpointsStayAboveTheAltitudeFloor) {
  const std::vector<geometry::StereoRig> rigs = ThreeRigs();
  PaperParams params;
  params.front.grid.drop_ground = false;
  params.min_altitude_m = 1.0;
  auto decide_at = [&](double altitude_m) {
    PaperAlgorithm paper(rigs, params);
    std::vector<cv::Mat1f> d(3, cv::Mat1f(240, 320, stereo::kInvalidDisparity));
    d[0] = cv::Mat1f(240, 320, static_cast<float>(rigs[0].camera.f_px * rigs[0].baseline_m / 1.0));
    Frame in;
    in.rigs = rigs;
    in.disparities = d;
    in.p_WB = Eigen::Vector3d(0, 0, altitude_m);
    in.altitude_m = altitude_m;
    in.waypoint_W = Eigen::Vector3d(10, 0, altitude_m);
    Decision dec;
    for (int frame = 0; frame < 3; ++frame) dec = paper.Step(in);  // the temporal filter needs history
    return std::pair(dec, paper.last_avoid());
  };
  const auto [floored, floored_search] = decide_at(0.6);
  ASSERT_EQ(floored.action, Action::kAvoid);
  EXPECT_EQ(floored.manoeuvre.reference, Manoeuvre::Reference::kDamped);
  EXPECT_GE(floored.setpoint_W.z(), params.min_altitude_m - 1e-9);
  EXPECT_GE(floored_search.setpoint_G.z(), params.min_altitude_m - 0.6 - 1e-9);
  EXPECT_FALSE(floored.detections.probable_W.empty());  // the wall, in W
  // Without the floor the nearest clear candidate is lower: the floor is what binds.
  params.min_altitude_m = 0;
  const auto [free, free_search] = decide_at(0.6);
  ASSERT_EQ(free.action, Action::kAvoid);
  EXPECT_LT(free.setpoint_W.z(), 1.0);
}

// Images alone (no disparities from the loop, as on a real drone): the paper's
// algorithm matches them itself and decides as it does on the loop's disparities.
TEST(PaperAlgorithm, ImagesAloneDecideAsTheLoopsDisparitiesDo) {
  const std::vector<geometry::StereoRig> rigs = ThreeRigs();
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> grey(0, 255);
  std::vector<StereoImages> pairs(3);
  for (StereoImages& p : pairs) {  // a textured wall 1 m ahead of every pair: disparity 24 px
    p.left.create(240, 320);
    for (auto& v : p.left) v = static_cast<uint8_t>(grey(rng));
    p.right = cv::Mat1b(240, 320);
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x) p.right(y, x) = p.left(y, std::min(x + 24, 319));
  }
  PaperParams params;
  StereoStage stereo([&] { return std::make_unique<stereo::CensusMatcher>(params.stereo); }, 1, 3);
  const std::vector<cv::Mat1f> d = stereo.Match(pairs, nullptr);
  PaperAlgorithm given(rigs, params), alone(rigs, params);
  Frame in;
  in.rigs = rigs;
  in.pairs = pairs;
  in.p_WB = in.waypoint_W = Eigen::Vector3d(0, 0, 2);
  in.waypoint_W.x() = 10;
  in.altitude_m = 2;
  for (int frame = 0; frame < 3; ++frame) {
    Frame with = in;
    with.disparities = d;
    const Decision a = given.Step(with), b = alone.Step(in);
    EXPECT_EQ(a.action, b.action);
    EXPECT_EQ(a.setpoint_W, b.setpoint_W);
    EXPECT_EQ(a.detections.probable_W, b.detections.probable_W);
  }
  EXPECT_NE(given.last_avoid().kind, avoid::AvoidKind::kContinue);  // the walls are threats
}

// saa.threads: each thread matches its pairs with its own matcher, so any count gives
// the same disparities bit for bit as one thread; a count below 1 is an error.
TEST(StereoStage, ThreadsGiveTheSameDisparitiesAsOne) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> grey(0, 255);
  std::vector<StereoImages> pairs(3);
  for (StereoImages& p : pairs) {
    p.left.create(240, 320);
    for (auto& v : p.left) v = static_cast<uint8_t>(grey(rng));
    p.right = cv::Mat1b(240, 320);
    // The left image shifted by 7 px, so every pair has matches.
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x) p.right(y, x) = p.left(y, std::min(x + 7, 319));
  }
  const stereo::MatcherParams mp;
  const MatcherFactory census = [&] { return std::make_unique<stereo::CensusMatcher>(mp); };
  StereoStage single(census, 1, 3);
  stereo::StageTimes t1;
  const std::vector<cv::Mat1f> want = single.Match(pairs, &t1);
  EXPECT_GT(cv::countNonZero(want[0] >= 0), 10000);
  for (int threads : {2, 3, 8}) {
    StereoStage multi(census, threads, 3);
    for (int frame = 0; frame < 2; ++frame) {  // reused matchers too
      stereo::StageTimes t;
      const std::vector<cv::Mat1f> got = multi.Match(pairs, &t);
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(cv::norm(got[i], want[i], cv::NORM_INF), 0.0) << threads << " threads, pair " << i;
      }
      EXPECT_GT(t.match_ms, 0.0);  // summed over the pairs
    }
  }
  EXPECT_THROW(StereoStage(census, 0, 3), std::invalid_argument);
}

}  // namespace
}  // namespace saa
