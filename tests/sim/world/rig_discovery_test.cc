#include "sim/world/rig_discovery.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/base/errors.h"
#include "tests/sim/render/test_models.h"

namespace saa::sim {
namespace {

using testing::LoadModel;
using testing::MakeData;
using testing::ModelPtr;

// The poses and fovys below are typed decimals and MuJoCo turns xyaxes into a
// quaternion in double precision, so results agree to rounding (~1e-15); 1e-9
// leaves room for that and nothing else.
constexpr double kTol = 1e-9;

// A tilted drone with four pairs, declared out of order, a single chase camera, and
// a pair on the world body that is not the drone's.
const char* const kDrone = R"(
<mujoco>
  <worldbody>
    <camera name="tower_l" pos="0 0 5" xyaxes="0 -1 0 0 0 1"/>
    <camera name="tower_r" pos="0 -0.2 5" xyaxes="0 -1 0 0 0 1"/>
    <body name="drone" pos="1 2 3" euler="10 20 30">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.05" group="3"/>
      <!-- looks along -x_B; its image right is +y_B -->
      <camera name="aft_l" pos="-0.13 -0.05 0" xyaxes="0 1 0 0 0 1" fovy="50"/>
      <camera name="aft_r" pos="-0.13 0.05 0" xyaxes="0 1 0 0 0 1" fovy="50"/>
      <camera name="right_l" pos="0.075 -0.13 0" xyaxes="-1 0 0 0 0 1" fovy="73.74"/>
      <camera name="right_r" pos="-0.075 -0.13 0" xyaxes="-1 0 0 0 0 1" fovy="73.74"/>
      <!-- the front pair yawed by +90 deg: looks along +y_B, image right is +x_B -->
      <camera name="left_l" pos="-0.075 0.13 0.02" xyaxes="1 0 0 0 0 1" fovy="73.74"/>
      <camera name="left_r" pos="0.075 0.13 0.02" xyaxes="1 0 0 0 0 1" fovy="73.74"/>
      <camera name="front_l" pos="0.13 0.075 0" xyaxes="0 -1 0 0 0 1" fovy="73.74"/>
      <camera name="front_r" pos="0.13 -0.075 0" xyaxes="0 -1 0 0 0 1" fovy="73.74"/>
      <camera name="chase" pos="-2 0 1" xyaxes="0 -1 0 0 0 1"/>
    </body>
  </worldbody>
</mujoco>)";

int Body(const ModelPtr& m, const char* name) { return mj_name2id(m.get(), mjOBJ_BODY, name); }
int Camera(const ModelPtr& m, const char* name) { return mj_name2id(m.get(), mjOBJ_CAMERA, name); }

TEST(RigDiscoveryTest, FindsEveryPairOfTheBodyInOrder) {
  const ModelPtr m = LoadModel(kDrone);
  const std::vector<RigBinding> rigs = DiscoverRigs(m.get(), Body(m, "drone"), 320, 240);
  ASSERT_EQ(rigs.size(), 4u);
  const char* const names[] = {"front", "left", "right", "aft"};
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_EQ(rigs[i].rig.name, names[i]);
    EXPECT_EQ(rigs[i].cam_l, Camera(m, (std::string(names[i]) + "_l").c_str()));
    EXPECT_EQ(rigs[i].cam_r, Camera(m, (std::string(names[i]) + "_r").c_str()));
    EXPECT_NEAR(rigs[i].rig.baseline_m, i < 3 ? 0.15 : 0.1, kTol);
    const geometry::PinholeCamera expected = geometry::CameraFromFovy(320, 240, i < 3 ? 73.74 : 50);
    EXPECT_EQ(rigs[i].rig.camera.width, 320);
    EXPECT_EQ(rigs[i].rig.camera.height, 240);
    EXPECT_NEAR(rigs[i].rig.camera.f_px, expected.f_px, kTol);
    EXPECT_NEAR(rigs[i].rig.camera.cx, 159.5, kTol);
    EXPECT_NEAR(rigs[i].rig.camera.cy, 119.5, kTol);
  }
}

TEST(RigDiscoveryTest, PoseOfACameraYawedBy90DegIsInTheOpenCvFrame) {
  const ModelPtr m = LoadModel(kDrone);
  const std::vector<RigBinding> rigs = DiscoverRigs(m.get(), Body(m, "drone"), 320, 240);
  ASSERT_EQ(rigs.size(), 4u);
  // Front: x_C = -y_B (right), y_C = -z_B (down), z_C = +x_B (forward).
  Eigen::Matrix3d R_BL_front;
  // clang-format off
  R_BL_front << 0, 0, 1,
               -1, 0, 0,
                0, -1, 0;
  // Left: x_C = +x_B, y_C = -z_B, z_C = +y_B.
  Eigen::Matrix3d R_BL_left;
  R_BL_left << 1, 0, 0,
               0, 0, 1,
               0, -1, 0;
  // clang-format on
  EXPECT_TRUE(rigs[0].rig.X_BL.linear().isApprox(R_BL_front, kTol)) << rigs[0].rig.X_BL.linear();
  EXPECT_TRUE(rigs[1].rig.X_BL.linear().isApprox(R_BL_left, kTol)) << rigs[1].rig.X_BL.linear();
  const Eigen::Matrix3d R_yaw90 = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(rigs[1].rig.X_BL.linear().isApprox(R_yaw90 * rigs[0].rig.X_BL.linear(), kTol));
  EXPECT_TRUE(rigs[1].rig.X_BL.translation().isApprox(Eigen::Vector3d(-0.075, 0.13, 0.02), kTol));
}

TEST(RigDiscoveryTest, PosesAgreeWithMuJoCoCameraPosesOfATiltedBody) {
  const ModelPtr m = LoadModel(kDrone);
  const int drone = Body(m, "drone");
  const testing::DataPtr d = MakeData(m.get());
  const mjtNum* q = d->xquat + 4 * drone;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  X_WB.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * drone);
  const Eigen::Matrix3d R_CmC = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (const RigBinding& b : DiscoverRigs(m.get(), drone, 320, 240)) {
    SCOPED_TRACE(b.rig.name);
    const Eigen::Isometry3d X_WL = X_WB * b.rig.X_BL;
    // cam_xmat is row-major.
    const Eigen::Matrix3d R_WLm =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->cam_xmat + 9 * b.cam_l);
    EXPECT_TRUE(X_WL.linear().isApprox(R_WLm * R_CmC, kTol));
    EXPECT_TRUE(
        X_WL.translation().isApprox(Eigen::Map<const Eigen::Vector3d>(d->cam_xpos + 3 * b.cam_l), kTol));
    // R is at (baseline, 0, 0) in L.
    const Eigen::Vector3d p_WR = X_WL * Eigen::Vector3d(b.rig.baseline_m, 0, 0);
    EXPECT_TRUE(p_WR.isApprox(Eigen::Map<const Eigen::Vector3d>(d->cam_xpos + 3 * b.cam_r), kTol));
  }
}

TEST(RigDiscoveryTest, PairsBelongToTheirBody) {
  const ModelPtr m = LoadModel(kDrone);
  const std::vector<RigBinding> world = DiscoverRigs(m.get(), Body(m, "world"), 320, 240);
  ASSERT_EQ(world.size(), 1u);
  EXPECT_EQ(world[0].rig.name, "tower");
  EXPECT_NEAR(world[0].rig.baseline_m, 0.2, kTol);
}

// A drone with only the given cameras; the world body also holds world_cameras.
std::string DroneWith(const std::string& cameras, const std::string& world_cameras = "") {
  return R"(<mujoco><worldbody>)" + world_cameras + R"(
    <body name="drone" pos="0 0 1"><freejoint/><geom type="box" size="0.1 0.1 0.05" group="3"/>)" +
         cameras + R"(</body></worldbody></mujoco>)";
}

// DiscoverRigs on the drone throws InputError whose message holds every one of words.
void ExpectInputError(const std::string& xml, const std::vector<std::string>& words) {
  const ModelPtr m = LoadModel(xml);
  try {
    DiscoverRigs(m.get(), Body(m, "drone"), 320, 240);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    for (const std::string& w : words) {
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << "'" << w << "' not in: " << e.what();
    }
  }
}

const char* const kFrontL = R"(<camera name="front_l" pos="0.13 0.075 0" xyaxes="0 -1 0 0 0 1"/>)";

TEST(RigDiscoveryTest, BodyWithoutPairsHasNoRigs) {
  const ModelPtr m = LoadModel(DroneWith(R"(<camera name="chase" pos="-2 0 1" xyaxes="0 -1 0 0 0 1"/>)"));
  EXPECT_TRUE(DiscoverRigs(m.get(), Body(m, "drone"), 320, 240).empty());
}

TEST(RigDiscoveryTest, RejectsAnIncompletePair) {
  ExpectInputError(DroneWith(kFrontL), {"front_l", "front_r", "drone"});
  ExpectInputError(DroneWith(R"(<camera name="front_r" pos="0.13 -0.075 0" xyaxes="0 -1 0 0 0 1"/>)"),
                   {"front_r", "front_l"});
}

TEST(RigDiscoveryTest, RejectsAPartnerOnAnotherBody) {
  ExpectInputError(DroneWith(kFrontL, R"(<camera name="front_r" pos="0 0 1" xyaxes="0 -1 0 0 0 1"/>)"),
                   {"front_l", "front_r", "world"});
}

TEST(RigDiscoveryTest, RejectsMismatchedOrientations) {
  // front_r yawed by about 1 deg.
  ExpectInputError(
      DroneWith(std::string(kFrontL) +
                R"(<camera name="front_r" pos="0.13 -0.075 0" xyaxes="0.0175 -0.9998 0 0 0 1"/>)"),
      {"front_r", "orientation"});
}

TEST(RigDiscoveryTest, RejectsARightCameraNotAlongPlusXOfTheLeft) {
  // On the image's left (swapped cameras).
  ExpectInputError(DroneWith(std::string(kFrontL) +
                             R"(<camera name="front_r" pos="0.13 0.225 0" xyaxes="0 -1 0 0 0 1"/>)"),
                   {"front_r", "+x"});
  // 1 cm below the left camera's x axis.
  ExpectInputError(DroneWith(std::string(kFrontL) +
                             R"(<camera name="front_r" pos="0.13 -0.075 -0.01" xyaxes="0 -1 0 0 0 1"/>)"),
                   {"front_r", "+x"});
  // Ahead of it, along the optical axis.
  ExpectInputError(DroneWith(std::string(kFrontL) +
                             R"(<camera name="front_r" pos="0.28 0.075 0" xyaxes="0 -1 0 0 0 1"/>)"),
                   {"front_r", "+x"});
}

TEST(RigDiscoveryTest, RejectsDifferentFovys) {
  ExpectInputError(
      DroneWith(std::string(kFrontL) +
                R"(<camera name="front_r" pos="0.13 -0.075 0" xyaxes="0 -1 0 0 0 1" fovy="60"/>)"),
      {"front_r", "fovy"});
}

TEST(RigDiscoveryTest, RejectsACameraNotFixedToTheBody) {
  ExpectInputError(
      DroneWith(R"(<camera name="front_l" pos="0.13 0.075 0" xyaxes="0 -1 0 0 0 1" mode="trackcom"/>)" +
                std::string(R"(<camera name="front_r" pos="0.13 -0.075 0" xyaxes="0 -1 0 0 0 1"/>)")),
      {"front_l", "fixed"});
}

}  // namespace
}  // namespace saa::sim
