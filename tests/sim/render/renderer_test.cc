#include "sim/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/geometry/camera.h"
#include "sim/base/errors.h"
#include "sim/world/rig_discovery.h"
#include "tests/sim/render/test_models.h"

namespace saa::sim {
namespace {

using testing::DataPtr;
using testing::LoadModel;
using testing::MakeData;
using testing::ModelPtr;

// The convention's framebuffer and quality settings (no multisampling, no shadows).
const std::string kVisual =
    R"(<visual><global offwidth="320" offheight="240"/><quality offsamples="0" shadowsize="0"/></visual>)";

// A pixel whose colour is mostly channel c (0 R, 1 G, 2 B): shading changes the
// brightness of a pure-coloured surface, not which channel dominates.
bool Dominant(const cv::Vec3b& px, int c) {
  const int other = std::max(px[(c + 1) % 3], px[(c + 2) % 3]);
  return px[c] > 40 && px[c] > 2 * other;
}

int CountDominant(const cv::Mat3b& rgb, int c) {
  int n = 0;
  for (const cv::Vec3b& px : rgb) n += Dominant(px, c);
  return n;
}

// Centre of the pixels dominated by channel c, in pixel-index coordinates (x, y).
cv::Point2d DominantCentroid(const cv::Mat3b& rgb, int c) {
  cv::Point2d sum(0, 0);
  int n = 0;
  for (int y = 0; y < rgb.rows; ++y) {
    for (int x = 0; x < rgb.cols; ++x) {
      if (Dominant(rgb(y, x), c)) {
        sum += cv::Point2d(x, y);
        ++n;
      }
    }
  }
  return n > 0 ? sum / n : cv::Point2d(NAN, NAN);
}

TEST(RendererTest, DepthIsZDepthOfATexturedPlaneFacingTheCameraAt5m) {
  const ModelPtr m = LoadModel(R"(
<mujoco>
  <statistic extent="10" center="0 0 0"/>)" +
                               kVisual + R"(
  <asset>
    <texture name="checker" type="cube" builtin="checker" rgb1="0.9 0.9 0.9" rgb2="0.1 0.1 0.1"
             width="64" height="64"/>
    <material name="checker" texture="checker" texuniform="true" texrepeat="2 2"/>
  </asset>
  <worldbody>
    <!-- looks along world +x: MuJoCo cameras look along their -z -->
    <camera name="cam" xyaxes="0 -1 0 0 0 1" fovy="60"/>
    <!-- the face toward the camera is the plane x = 5 m; it fills the view -->
    <geom type="box" pos="5.5 0 0" size="0.5 10 10" material="checker"/>
  </worldbody>
</mujoco>)");
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  r.UpdateScene(d.get());
  const RenderedView v = r.RenderCamera(0, false, true);
  ASSERT_EQ(v.depth_m.rows, 240);
  ASSERT_EQ(v.depth_m.cols, 320);
  // z-depth is 5 m at every pixel, the corners too, where the distance along the
  // ray is 1.27 times larger. 24-bit depth quantisation at 5 m with near = 0.1 m
  // is 5^2 / 0.1 * 2^-24 = 15 um; 1 cm is the brief's bound on the formula.
  double max_error_m = 0;
  for (const float z : v.depth_m) max_error_m = std::max(max_error_m, std::abs(z - 5.0));
  EXPECT_LT(max_error_m, 0.01);
  // The checker texture is drawn: dark and light squares in the gray image.
  double lo = 0, hi = 0;
  cv::minMaxLoc(v.gray, &lo, &hi);
  EXPECT_GT(hi - lo, 100);
}

TEST(RendererTest, ReprojectedDepthLiesOnASphereOfKnownPose) {
  // A yawed drone whose left-looking pair sees a 0.5 m ball 3 m away, off the axis.
  // Fine sphere tessellation: at the default 28 x 16 the inscribed polygon lies up
  // to about 5 mm inside the sphere; at 128 x 64 under 0.5 mm.
  const ModelPtr m = LoadModel(R"(
<mujoco>
  <visual>
    <global offwidth="320" offheight="240"/>
    <quality offsamples="0" shadowsize="0" numslices="128" numstacks="64"/>
  </visual>
  <worldbody>
    <body name="drone" pos="1 2 1.5" euler="0 0 30">
      <freejoint/>
      <geom type="box" size="0.05 0.05 0.05" group="3"/>
      <camera name="left_l" pos="-0.075 0.1 0" xyaxes="1 0 0 0 0 1" fovy="60"/>
      <camera name="left_r" pos="0.075 0.1 0" xyaxes="1 0 0 0 0 1" fovy="60"/>
    </body>
    <geom name="ball" type="sphere" size="0.5" pos="-0.269 4.847 1.8"/>
  </worldbody>
</mujoco>)");
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  const int drone = mj_name2id(m.get(), mjOBJ_BODY, "drone");
  const std::vector<RigBinding> rigs = DiscoverRigs(m.get(), drone, r.width(), r.height());
  ASSERT_EQ(rigs.size(), 1u);
  const geometry::PinholeCamera& cam = rigs[0].rig.camera;

  const mjtNum* q = d->xquat + 4 * drone;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  X_WB.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * drone);
  const Eigen::Isometry3d X_WL = X_WB * rigs[0].rig.X_BL;
  const int ball = mj_name2id(m.get(), mjOBJ_GEOM, "ball");
  const Eigen::Vector3d p_WS = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * ball);

  r.UpdateScene(d.get());
  const RenderedView v = r.RenderCamera(rigs[0].cam_l, false, true);
  int hits = 0;
  double max_error_m = 0;
  for (int y = 0; y < v.depth_m.rows; ++y) {
    for (int x = 0; x < v.depth_m.cols; ++x) {
      const double z = v.depth_m(y, x);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d p_LP_L((x - cam.cx) * z / cam.f_px, (y - cam.cy) * z / cam.f_px, z);
      max_error_m = std::max(max_error_m, std::abs((X_WL * p_LP_L - p_WS).norm() - 0.5));
      ++hits;
    }
  }
  // The ball is about 35 px in radius, so about 3800 pixels; fewer means it was
  // mostly missed and the check below would prove little.
  EXPECT_GT(hits, 3000);
  // Tessellation (< 0.5 mm) and depth quantisation (< 0.1 mm) are far below this
  // bound; a wrong principal point, focal length, flip or X_BL costs centimetres.
  EXPECT_LT(max_error_m, 0.01);
}

// A drone whose group-3 hull stands between its camera and a blue wall.
const std::string kHullModel = R"(
<mujoco>)" + kVisual + R"(
  <worldbody>
    <geom name="wall" type="box" pos="3.5 0 1" size="0.5 5 5" rgba="0 0 1 1"/>
    <body name="drone" pos="0 0 1">
      <freejoint/>
      <geom name="hull" type="box" size="0.3 0.3 0.3" group="3" rgba="1 0 0 1"/>
      <camera name="behind_hull" pos="-0.8 0 0" xyaxes="0 -1 0 0 0 1" fovy="60"/>
    </body>
  </worldbody>
</mujoco>)";

TEST(RendererTest, CameraViewsHideTheVehicleGroup) {
  const ModelPtr m = LoadModel(kHullModel);
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  r.UpdateScene(d.get());
  const RenderedView v = r.RenderCamera(0, true, true);
  EXPECT_EQ(CountDominant(v.rgb, 0), 0);
  EXPECT_TRUE(Dominant(v.rgb(120, 160), 2));
  // The wall's face is 3.8 m ahead (camera at x = -0.8 m, face at x = 3 m); the hull
  // would be at 0.5 m. Same depth bound as the depth test.
  EXPECT_NEAR(v.depth_m(120, 160), 3.8, 0.01);

  // A chase view with group 3 enabled does show the hull, so the hull is drawable.
  mjvCamera chase;
  mjv_defaultCamera(&chase);
  chase.type = mjCAMERA_FREE;
  chase.lookat[0] = 0;
  chase.lookat[1] = 0;
  chase.lookat[2] = 1;
  chase.distance = 2.5;
  chase.azimuth = 0;  // from -x, looking along +x at the hull and the wall behind it
  chase.elevation = -10;
  mjvOption opt;
  mjv_defaultOption(&opt);
  opt.geomgroup[3] = 1;
  EXPECT_TRUE(Dominant(r.RenderFree(chase, opt, false).rgb(120, 160), 0));
  opt.geomgroup[3] = 0;
  EXPECT_TRUE(Dominant(r.RenderFree(chase, opt, false).rgb(120, 160), 2));
}

TEST(RendererTest, AppendedGeomsShowInFreeViewsUntilTheNextUpdate) {
  const ModelPtr m = LoadModel(kHullModel);
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  mjvCamera fixed;
  mjv_defaultCamera(&fixed);
  fixed.type = mjCAMERA_FIXED;
  fixed.fixedcamid = 0;
  mjvOption opt;  // groups 0-2, like the camera views
  mjv_defaultOption(&opt);
  opt.geomgroup[3] = 0;

  r.UpdateScene(d.get());
  // A green marker ball on the camera's axis, in front of the wall.
  mjvScene* scn = r.scene();
  ASSERT_LT(scn->ngeom, scn->maxgeom);
  const mjtNum size[3] = {0.3, 0, 0};
  const mjtNum pos[3] = {1.5, 0, 1};
  const float green[4] = {0, 1, 0, 1};
  mjv_initGeom(scn->geoms + scn->ngeom, mjGEOM_SPHERE, size, pos, nullptr, green);
  ++scn->ngeom;

  EXPECT_FALSE(Dominant(r.RenderCamera(0, true, false).rgb(120, 160), 1));
  EXPECT_TRUE(Dominant(r.RenderFree(fixed, opt, false).rgb(120, 160), 1));
  // RenderFree rebuilt the scene with its options; the marker survived it, and the
  // camera view (which rebuilds again) still leaves it out.
  EXPECT_FALSE(Dominant(r.RenderCamera(0, true, false).rgb(120, 160), 1));
  EXPECT_TRUE(Dominant(r.RenderFree(fixed, opt, false).rgb(120, 160), 1));
  // The next frame's update clears it.
  r.UpdateScene(d.get());
  EXPECT_FALSE(Dominant(r.RenderFree(fixed, opt, false).rgb(120, 160), 1));
}

TEST(RendererTest, ImagesAreUprightNotMirroredAndCentredAtTheMiddlePixel) {
  // An odd framebuffer size: rows of 3 * 161 bytes are not 4-byte aligned, which
  // shears the image unless the read-back packs them, and the principal point
  // (80, 60) falls on a pixel centre.
  const ModelPtr m = LoadModel(R"(
<mujoco>
  <visual><global offwidth="161" offheight="121"/><quality offsamples="0" shadowsize="0"/></visual>
  <worldbody>
    <camera name="cam" xyaxes="0 -1 0 0 0 1" fovy="60"/>
    <!-- thin plates facing the camera at x = 5 m: red 1 m up and 1 m to the camera's
         right (world -y), green 1 m to its left -->
    <geom type="box" pos="5 -1 1" size="0.005 0.5 0.5" rgba="1 0 0 1"/>
    <geom type="box" pos="5 1 0" size="0.005 0.3 0.3" rgba="0 1 0 1"/>
  </worldbody>
</mujoco>)");
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  r.UpdateScene(d.get());
  const RenderedView v = r.RenderCamera(0, true, false);
  const geometry::PinholeCamera cam = geometry::CameraFromFovy(161, 121, 60);
  // A plate parallel to the image plane projects affinely, so its pixels' centroid
  // is the projection of its centre; rasterising its edges moves it < 0.5 px.
  const cv::Point2d red = DominantCentroid(v.rgb, 0);
  EXPECT_NEAR(red.x, cam.cx + cam.f_px * 1 / 5.0, 0.5);
  EXPECT_NEAR(red.y, cam.cy - cam.f_px * 1 / 5.0, 0.5);
  const cv::Point2d green = DominantCentroid(v.rgb, 1);
  EXPECT_NEAR(green.x, cam.cx - cam.f_px * 1 / 5.0, 0.5);
  EXPECT_NEAR(green.y, cam.cy, 0.5);
}

// Open ground with a camera 1 m up looking straight up (only sky in view) and one
// looking along +x at a wall 80 m away; extent 4 m puts the far plane at 200 m.
std::string SkyModel(bool skybox) {
  return R"(
<mujoco>
  <statistic extent="4" center="0 0 0"/>)" +
         kVisual + R"(
  <asset>)" +
         (skybox ? R"(
    <texture type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0" width="32" height="32"/>)"
                 : "") +
         R"(
  </asset>
  <worldbody>
    <geom type="plane" size="20 20 1" rgba="0.5 0.5 0.5 1"/>
    <geom name="far_wall" type="box" pos="81 0 0" size="1 200 80" rgba="0.3 0.3 0.3 1"/>
    <camera name="up" pos="0 0 1" xyaxes="1 0 0 0 -1 0" fovy="60"/>
    <camera name="at_far_wall" pos="0 0 1" xyaxes="0 -1 0 0 0 1" fovy="60"/>
  </worldbody>
</mujoco>)";
}

TEST(RendererTest, SkyHasInfiniteDepthWithAndWithoutASkybox) {
  for (const bool skybox : {false, true}) {
    SCOPED_TRACE(skybox ? "skybox" : "no skybox");
    const ModelPtr m = LoadModel(SkyModel(skybox));
    const DataPtr d = MakeData(m.get());
    Renderer r(m.get());
    r.UpdateScene(d.get());
    const RenderedView v = r.RenderCamera(0, false, true);
    int not_sky = 0;
    for (const float z : v.depth_m) not_sky += !(std::isinf(z) && z > 0);
    EXPECT_EQ(not_sky, 0);
    // The skybox is drawn (the sky is not black) although its depth reads as sky.
    EXPECT_EQ(cv::mean(v.gray)[0] > 20, skybox);
  }
}

TEST(RendererTest, GeomsBeforeTheSkyboxKeepTheirDepth) {
  // The wall's face is 80 m ahead; through the corner pixels 111 m along the ray,
  // inside the skybox's nearest 0.69 * 200 m = 138 m.
  const ModelPtr m = LoadModel(SkyModel(true));
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  r.UpdateScene(d.get());
  const RenderedView v = r.RenderCamera(1, false, true);
  // Depth quantisation at 80 m with near = 0.04 m: 80^2 / 0.04 * 2^-24 = 1 cm.
  EXPECT_NEAR(v.depth_m(120, 160), 80.0, 0.05);
  EXPECT_NEAR(v.depth_m(0, 0), 80.0, 0.05);
}

TEST(RendererTest, OutputsOnlyWhatIsAsked) {
  const ModelPtr m = LoadModel(kHullModel);
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  EXPECT_EQ(r.width(), 320);
  EXPECT_EQ(r.height(), 240);
  r.UpdateScene(d.get());
  const RenderedView gray_only = r.RenderCamera(0, false, false);
  EXPECT_EQ(gray_only.gray.size(), cv::Size(320, 240));
  EXPECT_TRUE(gray_only.rgb.empty());
  EXPECT_TRUE(gray_only.depth_m.empty());
  const RenderedView all = r.RenderCamera(0, true, true);
  EXPECT_EQ(all.rgb.size(), cv::Size(320, 240));
  EXPECT_EQ(all.depth_m.size(), cv::Size(320, 240));
  // The gray image is the same whichever outputs come with it.
  EXPECT_EQ(cv::norm(gray_only.gray, all.gray, cv::NORM_INF), 0);
  cv::Mat1b gray_of_rgb;
  cv::cvtColor(all.rgb, gray_of_rgb, cv::COLOR_RGB2GRAY);
  EXPECT_EQ(cv::norm(gray_of_rgb, all.gray, cv::NORM_INF), 0);
}

// RenderCameraGray gives RenderCamera's gray image into a caller's image, whose
// storage it keeps from view to view once it has the framebuffer's size.
TEST(RendererTest, GrayIntoAGivenImageIsTheViewsGrayAndKeepsItsStorage) {
  const ModelPtr m = LoadModel(kHullModel);
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  r.UpdateScene(d.get());
  cv::Mat1b gray;
  r.RenderCameraGray(0, gray);
  ASSERT_EQ(gray.size(), cv::Size(320, 240));
  EXPECT_EQ(cv::norm(gray, r.RenderCamera(0, false, false).gray, cv::NORM_INF), 0);
  EXPECT_GT(cv::countNonZero(gray), 0);  // a view, not a cleared buffer
  const uchar* storage = gray.data;
  d->qpos[0] += 0.5;  // another view of the same model
  mj_forward(m.get(), d.get());
  r.UpdateScene(d.get());
  r.RenderCameraGray(0, gray);
  EXPECT_EQ(gray.data, storage);
  EXPECT_EQ(cv::norm(gray, r.RenderCamera(0, false, false).gray, cv::NORM_INF), 0);
  cv::Mat1b small(10, 10);
  r.RenderCameraGray(0, small);  // a wrong-sized image is remade
  EXPECT_EQ(small.size(), cv::Size(320, 240));
}

TEST(RendererTest, TwoRenderersShareTheContextWithoutInterfering) {
  const ModelPtr m_a = LoadModel(kHullModel);
  const ModelPtr m_b = LoadModel(R"(
<mujoco>
  <visual><global offwidth="64" offheight="48"/><quality offsamples="0" shadowsize="0"/></visual>
  <worldbody>
    <geom type="box" pos="3 0 0" size="0.5 5 5" rgba="0 1 0 1"/>
    <camera name="cam" xyaxes="0 -1 0 0 0 1" fovy="60"/>
  </worldbody>
</mujoco>)");
  const DataPtr d_a = MakeData(m_a.get());
  const DataPtr d_b = MakeData(m_b.get());
  Renderer a(m_a.get());
  Renderer b(m_b.get());
  a.UpdateScene(d_a.get());
  b.UpdateScene(d_b.get());
  const RenderedView a1 = a.RenderCamera(0, true, false);
  const RenderedView b1 = b.RenderCamera(0, true, false);
  const RenderedView a2 = a.RenderCamera(0, true, false);
  EXPECT_EQ(b1.rgb.size(), cv::Size(64, 48));
  EXPECT_TRUE(Dominant(b1.rgb(24, 32), 1));
  // Rendering is deterministic, so interleaving leaves a's image unchanged.
  EXPECT_EQ(cv::norm(a1.rgb, a2.rgb, cv::NORM_INF), 0);
}

TEST(RendererTest, RejectsAnUnusableFramebufferSize) {
  ModelPtr m = LoadModel(kHullModel);
  m->vis.global.offwidth = 0;
  try {
    Renderer r(m.get());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("offwidth"), std::string::npos) << e.what();
  }
}

TEST(RendererTest, RejectsMisuse) {
  const ModelPtr m = LoadModel(kHullModel);
  const DataPtr d = MakeData(m.get());
  Renderer r(m.get());
  EXPECT_THROW(r.RenderCamera(0, false, false), std::logic_error);
  r.UpdateScene(d.get());
  EXPECT_THROW(r.RenderCamera(1, false, false), std::out_of_range);
  EXPECT_THROW(r.RenderCamera(-1, false, false), std::out_of_range);
}

}  // namespace
}  // namespace saa::sim
