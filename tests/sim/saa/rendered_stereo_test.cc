// The census matcher on rendered pairs: a textured wall facing a stereo rig at a
// known distance must come out at f b / Z, and the textureless sky must be invalid.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/stereo/block_matcher.h"
#include "core/stereo/disparity.h"
#include "sim/render/renderer.h"
#include "sim/world/rig_discovery.h"
#include "tests/sim/render/test_models.h"

namespace saa::sim {
namespace {

// A rig of 0.15 m baseline looking along +x at a random-textured wall whose face
// is at x = wall_x; the upper part of the view is empty sky.
std::string Model(double wall_x) {
  return R"(<mujoco>
  <visual><global offwidth="320" offheight="240"/><quality offsamples="0" shadowsize="0"/>
    <map znear="0.01" zfar="50"/><headlight ambient="0.5 0.5 0.5" diffuse="0.4 0.4 0.4"/></visual>
  <asset>
    <texture name="t" type="cube" builtin="flat" rgb1="0.5 0.45 0.4" mark="random" random="0.5"
             markrgb="0.1 0.1 0.1" width="512" height="512"/>
    <material name="t" texture="t" texuniform="true" texrepeat="1 1"/>
  </asset>
  <worldbody>
    <geom name="wall" type="box" size="0.05 4 1" pos=")" + std::to_string(wall_x + 0.05) + R"( 0 -0.3" material="t"/>
    <body name="rig" pos="0 0 0">
      <camera name="front_l" pos="0 0.075 0" xyaxes="0 -1 0 0 0 1" fovy="73.7398"/>
      <camera name="front_r" pos="0 -0.075 0" xyaxes="0 -1 0 0 0 1" fovy="73.7398"/>
    </body>
  </worldbody>
</mujoco>)";
}


class RenderedWall : public ::testing::TestWithParam<double> {};

TEST_P(RenderedWall, DisparityMatchesFocalTimesBaselineOverDepth) {
  const double Z = GetParam();
  const ModelPtr m = testing::LoadModel(Model(Z));
  const DataPtr d = testing::MakeData(m.get());
  Renderer r(m.get());
  const auto rigs = DiscoverRigs(m.get(), mj_name2id(m.get(), mjOBJ_BODY, "rig"), r.width(), r.height());
  ASSERT_EQ(rigs.size(), 1u);
  r.UpdateScene(d.get());
  const RenderedView l = r.RenderCamera(rigs[0].cam_l, false, true);
  const RenderedView rr = r.RenderCamera(rigs[0].cam_r, false, false);
  stereo::CensusMatcher matcher;
  const cv::Mat1f disp = matcher.Compute(l.gray, rr.gray);
  const double expected = rigs[0].rig.camera.f_px * rigs[0].rig.baseline_m / Z;

  // Wall pixels: the central band of rows below the wall's top edge, away from
  // the left border where the disparity range does not fit.
  double abs_err = 0;
  int n = 0, wall = 0, sky = 0, sky_valid = 0;
  // Matching windows reach half a census plus half an aggregation window across
  // the wall's top edge: estimates there may "fatten" into the sky. Beyond that,
  // sky pixels have no texture at all and must be invalid.
  const int reach = matcher.params().census_window / 2 + matcher.params().aggregation_window / 2;
  for (int x = 100; x < 260; ++x) {  // inside the wall's width at every distance
    int top = 0;
    while (top < disp.rows && !std::isfinite(l.depth_m(top, x))) ++top;
    for (int y = 0; y < top - reach; ++y) {
      ++sky;
      sky_valid += stereo::IsValidDisparity(disp(y, x));
    }
    for (int y = 140; y <= 220; ++y) {
      if (!std::isfinite(l.depth_m(y, x))) continue;
      ++wall;
      if (!stereo::IsValidDisparity(disp(y, x))) continue;
      abs_err += std::abs(disp(y, x) - expected);
      ++n;
    }
  }
  ASSERT_GT(sky, 1000) << "the view should show sky above the wall";
  ASSERT_GT(n, 0.8 * wall) << "most of the textured wall should be matched";
  // 0.25 px: the sub-pixel parabola's bias on census costs is about 0.1-0.2 px.
  EXPECT_LT(abs_err / n, 0.25) << "expected d = " << expected;
  EXPECT_EQ(sky_valid, 0) << "estimates in the textureless sky";
}

INSTANTIATE_TEST_SUITE_P(Distances, RenderedWall, ::testing::Values(2.0, 3.0, 5.0));

}  // namespace
}  // namespace saa::sim
