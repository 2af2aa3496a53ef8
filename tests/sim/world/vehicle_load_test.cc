// Vehicles from elsewhere: composing any multirotor MJCF with a world (asset paths,
// keyframes, options, orientations), N-rotor allocation and spin directions (the
// allocation of Lee, Leok, McClamroch, CDC 2010, section II, with N columns), the
// `cameras:` rig, and the load-time checks that turn bad vehicles into exit code 2.
// Closed-loop runs use the scenarios' fixed seeds; the SAA runs are capped at 12 s
// of simulated time (the tree is passed and the goal reached by about 10 s).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "sim/render/renderer.h"
#include "sim/world/rig_discovery.h"
#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"
#include "tests/sim/temp_dir.h"
#include "tests/sim/saa_sim_cli.h"

namespace saa::sim {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = SAA_SOURCE_DIR;
const std::string kQuad = kSrc + "/tests/data/menagerie_quad/quad.yaml";
const std::string kQuadCameras = kSrc + "/tests/data/menagerie_quad/quad_cameras.yaml";
const std::string kHexa = kSrc + "/models/hexa.yaml";

RunResult Fly(const std::string& scenario, const std::string& vehicle, std::vector<std::string> sets = {}) {
  sets.push_back("vehicle=" + vehicle);
  Simulation sim(LoadScenario(kSrc + "/" + scenario, sets));
  return sim.Run();
}

bool AnyWarningHas(const Vehicle& v, const std::string& needle) {
  for (const auto& w : v.warnings) {
    if (w.find(needle) != std::string::npos) return true;
  }
  return false;
}

// Runs the program; exit code and stderr.
std::pair<int, std::string> Exec(const std::string& args) { return saa::testing::RunSaaSim(args); }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteFile(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// The current directory moved elsewhere for the lifetime of the object.
class InDirectory {
 public:
  explicit InDirectory(const fs::path& dir) : saved_(fs::current_path()) { fs::current_path(dir); }
  ~InDirectory() { fs::current_path(saved_); }

 private:
  fs::path saved_;
};

// The fixture's MJCF with its assets found from anywhere (an absolute assetdir).
std::string FixtureXml() {
  std::string xml = ReadFile(kSrc + "/tests/data/menagerie_quad/quad.xml");
  xml.replace(xml.find("assetdir=\"assets\""), 17, "assetdir=\"" + kSrc + "/tests/data/menagerie_quad/assets\"");
  return xml;
}

// --- The hexacopter --------------------------------------------------------------

TEST(Hexacopter, SpinsAlternateAndReachThePhysics) {
  Simulation sim(LoadScenario(kSrc + "/scenarios/hover.yaml", {"vehicle=" + kHexa}));
  const Vehicle& v = sim.vehicle();
  ASSERT_EQ(v.rotors.size(), 6u);
  EXPECT_NEAR(v.body.mass_kg, 2.0, 1e-9);  // the MJCF's geom masses
  for (int i = 0; i < 6; ++i) {
    // hexa_m1 +, then alternating by azimuth: rotors i and i + 3 spin opposite ways.
    const double expected = (i % 2 == 0 ? 1 : -1) * 0.016;
    EXPECT_DOUBLE_EQ(v.rotors[i].yaw_coeff_m, expected) << i;
    // The gear had no yaw term; the coefficient is now in the physics.
    const mjtNum* gear = sim.model()->actuator_gear + 6 * v.actuator_ids[i];
    EXPECT_DOUBLE_EQ(gear[5], expected * gear[2]) << i;
  }
  EXPECT_TRUE(AnyWarningHas(v, "alternate by azimuth"));
}

TEST(Hexacopter, HoverAndWaypointsTrackWithinTheM100sError) {
  for (const char* scenario : {"scenarios/hover.yaml", "scenarios/waypoints.yaml"}) {
    const RunResult m100 = Fly(scenario, kSrc + "/models/m100.yaml");
    const RunResult hexa = Fly(scenario, kHexa);
    ASSERT_EQ(hexa.outcome, Outcome::kPass) << scenario << ": " << hexa.reason;
    const double e_m100 = m100.metrics["pos_rmse_m"], e_hexa = hexa.metrics["pos_rmse_m"];
    // With mass- and inertia-normalised gains both track alike (measured 18.889 mm
    // against 18.889 mm in hover, 1.598 mm against 1.598 mm on the square); 5 % leaves
    // room for the hexa's other rotor lag mix while catching a worse allocation.
    EXPECT_LT(e_hexa, 1.05 * e_m100) << scenario;
    EXPECT_TRUE(hexa.metrics["goal_reached"].get<bool>()) << scenario;
    // The log carries one thrust column per rotor.
    EXPECT_EQ(hexa.trajectory.front().thrust_N.size(), 6) << scenario;
  }
}

TEST(Hexacopter, RecoversFrom150DegreesOfRoll) {
  const RunResult r = Fly("tests/data/scenarios/flip.yaml", kHexa);
  ASSERT_NE(r.outcome, Outcome::kCrash) << r.reason;
  double min_z = INFINITY;
  for (const auto& s : r.trajectory) min_z = std::min(min_z, s.p_W.z());
  const double tilt_deg = std::acos(r.trajectory.back().q_WB.toRotationMatrix()(2, 2)) * 180 / M_PI;
  // As for the quadrotors (tests/sim/loop/closed_loop_test.cc): upright, and never fell
  // more than half of its 10 m.
  EXPECT_LT(tilt_deg, 10.0);
  EXPECT_GT(min_z, 5.0);
}

TEST(Hexacopter, WritesOneThrustColumnPerRotor) {
  Simulation sim(LoadScenario(kSrc + "/scenarios/hover.yaml", {"vehicle=" + kHexa, "duration_s=0.05"}));
  const fs::path dir = fs::temp_directory_path() / ("saa_hexa_csv_" + std::to_string(::getpid()));
  RunLogs logs(dir.string(), "--out");
  RunOptions opt;
  opt.logs = &logs;
  WriteRunOutputs(sim.Run(opt), &logs, dir.string());
  const std::string csv = ReadFile((dir / "trajectory.csv").string());
  fs::remove_all(dir);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",f1,f2,f3,f4,f5,f6"), std::string::npos) << header;
  EXPECT_EQ(header.find(",f7"), std::string::npos) << header;
}

// --- The cameras: block and hiding the vehicle by body ---------------------------

TEST(CamerasBlock, GivesTheM100sRig) {
  Simulation m100(LoadScenario(kSrc + "/scenarios/hover.yaml"));
  Simulation hexa(LoadScenario(kSrc + "/scenarios/hover.yaml", {"vehicle=" + kHexa}));
  const auto a = DiscoverRigs(m100.model(), m100.vehicle().body_id, 320, 240);
  const auto b = DiscoverRigs(hexa.model(), hexa.vehicle().body_id, 320, 240);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a[i].rig.name, b[i].rig.name);
    // The M100's MJCF states its poses to 4 digits: rounding of those literals.
    EXPECT_NEAR(a[i].rig.baseline_m, b[i].rig.baseline_m, 1e-9) << a[i].rig.name;
    EXPECT_LT((a[i].rig.X_BL.matrix() - b[i].rig.X_BL.matrix()).norm(), 1e-9) << a[i].rig.name;
    EXPECT_NEAR(a[i].rig.camera.f_px, b[i].rig.camera.f_px, 1e-6) << a[i].rig.name;
  }
  EXPECT_GE(mj_name2id(hexa.model(), mjOBJ_CAMERA, "depth_front"), 0);
  EXPECT_NEAR(hexa.model()->cam_fovy[mj_name2id(hexa.model(), mjOBJ_CAMERA, "depth_front")],
              m100.model()->cam_fovy[mj_name2id(m100.model(), mjOBJ_CAMERA, "depth_front")], 1e-9);
}

TEST(CamerasBlock, VehicleIsHiddenFromItsOwnCamerasByBody) {
  // The hexa's geoms are in group 0, and its front arms cross the front pair's view.
  Simulation sim(LoadScenario(kSrc + "/scenarios/hover.yaml", {"vehicle=" + kHexa, "duration_s=0.01"}));
  (void)sim.Run(0.0);  // the start state
  mjModel* m = const_cast<mjModel*>(sim.model());
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] == sim.vehicle().body_id) {
      EXPECT_EQ(m->geom_group[g], kVehicleGeomGroup);
    }
  }
  const int cam = mj_name2id(m, mjOBJ_CAMERA, "front_l");
  auto nearest_m = [&] {
    Renderer r(m);
    r.UpdateScene(sim.data());
    double lo;
    cv::minMaxLoc(r.RenderCamera(cam, false, true).depth_m, &lo);
    return lo;
  };
  // 2 m up, looking level: the nearest thing in view is the ground at the bottom edge,
  // 2 m / tan(36.9 deg) = 2.7 m away.
  EXPECT_GT(nearest_m(), 2.0);
  // Put the arm in front of the camera back into a drawn group: it is 0.1-0.3 m away.
  const int arm = mj_name2id(m, mjOBJ_GEOM, "hexa_arm1");
  m->geom_group[arm] = 0;
  EXPECT_LT(nearest_m(), 0.5);
}

// --- The Menagerie-layout fixture -----------------------------------------------

class MenagerieFixture : public saa::testing::TempDirTest {};

TEST_F(MenagerieFixture, FliesHoverAndWaypointsFromAnotherWorkingDirectory) {
  const InDirectory elsewhere(dir_);
  for (const char* scenario : {"scenarios/hover.yaml", "scenarios/waypoints.yaml"}) {
    Simulation sim(LoadScenario(kSrc + "/" + scenario, {"vehicle=" + kQuad}));
    const Vehicle& v = sim.vehicle();
    EXPECT_NEAR(v.body.mass_kg, 1.325, 1e-9);  // 4 x 0.25 kg rotors + 0.325 kg body
    // The world's options rule: no air drag from the vehicle's <option density>.
    EXPECT_EQ(sim.model()->opt.density, 0.0);
    EXPECT_EQ(sim.model()->opt.viscosity, 0.0);
    EXPECT_EQ(sim.model()->nkey, 0);
    EXPECT_TRUE(AnyWarningHas(v, "<option timestep=\"0.01\" density=\"1.225\""));
    EXPECT_TRUE(AnyWarningHas(v, "<keyframe>"));
    EXPECT_TRUE(AnyWarningHas(v, "<light name=\"spotlight\""));
    // The OBJ mesh and the PNG texture were found from here.
    EXPECT_EQ(sim.model()->nmesh, 1);
    EXPECT_GE(mj_name2id(sim.model(), mjOBJ_TEXTURE, "quad_shell_texture"), 0);
    const RunResult r = sim.Run();
    ASSERT_EQ(r.outcome, Outcome::kPass) << scenario << ": " << r.reason;
    EXPECT_TRUE(r.metrics["goal_reached"].get<bool>());
    EXPECT_EQ(r.metrics["warnings"].size(), v.warnings.size());
  }
}

TEST_F(MenagerieFixture, EulerAnglesAreReadWithTheVehiclesOwnCompilerSettings) {
  // The fixture restated in radians and with fixed-axis "ZYX" euler angles, composed
  // with a world in MuJoCo's default degrees and "xyz": the mesh geom must sit as
  // MuJoCo itself places it when it compiles the vehicle file on its own.
  std::string xml = FixtureXml();
  xml.replace(xml.find("<compiler autolimits"), 20, "<compiler angle=\"radian\" eulerseq=\"ZYX\" autolimits");
  xml.replace(xml.find("euler=\"0 0 90\""), 14, "euler=\"0.3 0.2 1.1\"");
  WriteFile(dir_ / "v.xml", xml);
  std::vector<std::string> warnings;
  VehicleConfig c = LoadVehicleConfig(kQuad);
  c.model_path = (dir_ / "v.xml").string();
  const ModelPtr composed = LoadComposedModel(kSrc + "/models/worlds/empty.xml", c, &warnings);
  // MuJoCo 2.2.2 on the file alone, with assetdir (which it rejects) as its two dirs.
  std::string native_xml = xml;
  const std::string dirs = "meshdir=\"" + kSrc + "/tests/data/menagerie_quad/assets\" texturedir=\"" + kSrc +
                           "/tests/data/menagerie_quad/assets\"";
  const size_t at = native_xml.find("assetdir=\""), end = native_xml.find('"', at + 10);
  native_xml.replace(at, end - at + 1, dirs);
  WriteFile(dir_ / "native.xml", native_xml);
  char error[1000] = "";
  const ModelPtr native(mj_loadXML((dir_ / "native.xml").string().c_str(), nullptr, error, sizeof(error)));
  ASSERT_TRUE(native) << error;
  auto mesh_geom = [](const mjModel* m) {
    for (int i = 0; i < m->ngeom; ++i) {
      if (m->geom_type[i] == mjGEOM_MESH) return i;
    }
    return -1;
  };
  const int a = mesh_geom(composed.get()), b = mesh_geom(native.get());
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  const Eigen::Map<const Eigen::Vector4d> q_a(composed->geom_quat + 4 * a), q_b(native->geom_quat + 4 * b);
  // Rounding of the 17-digit quaternion written into the composed MJCF.
  EXPECT_LT((q_a - q_b).norm(), 1e-12) << q_a.transpose() << " vs " << q_b.transpose();
  // And not the reading in the world's degrees (a broken conversion would be far off).
  EXPECT_GT((q_a - Eigen::Vector4d(1, 0, 0, 0)).norm(), 0.1);
}

TEST(Menagerie, FixtureFliesTreeApproachWithACamerasBlock) {
  const RunResult r = Fly("scenarios/tree_approach.yaml", kQuadCameras, {"duration_s=12"});
  ASSERT_EQ(r.outcome, Outcome::kPass) << r.reason;
  EXPECT_FALSE(r.metrics["collided"].get<bool>());
  EXPECT_TRUE(r.metrics["goal_reached"].get<bool>());
  EXPECT_GT(r.metrics["avoid_commands"].get<int>(), 0);  // the pairs saw the tree
}

TEST(Menagerie, MiniFliesTreeApproachWithACamerasBlock) {
  const RunResult r = Fly("scenarios/tree_approach.yaml", kSrc + "/models/mini_cameras.yaml", {"duration_s=12"});
  ASSERT_EQ(r.outcome, Outcome::kPass) << r.reason;
  EXPECT_FALSE(r.metrics["collided"].get<bool>());
  EXPECT_GT(r.metrics["avoid_commands"].get<int>(), 0);
}

// --- Composition from other folders ---------------------------------------------

class Composition : public saa::testing::TempDirTest {};

TEST_F(Composition, WorldAssetsResolveAgainstTheWorldFile) {
  // A world with its own texturedir beside it, loaded from a third folder.
  fs::create_directories(dir_ / "w" / "tex");
  fs::create_directories(dir_ / "cwd");
  fs::copy_file(kSrc + "/tests/data/menagerie_quad/assets/quad_shell_texture.png", dir_ / "w/tex/ground.png");
  WriteFile(dir_ / "w/world.xml",
            "<mujoco><compiler texturedir=\"tex\"/><visual><global offwidth=\"320\" offheight=\"240\"/></visual>"
            "<asset><texture name=\"g\" type=\"2d\" file=\"ground.png\"/><material name=\"g\" texture=\"g\"/></asset>"
            "<worldbody><geom name=\"ground\" type=\"plane\" size=\"20 20 1\" material=\"g\"/></worldbody></mujoco>\n");
  const InDirectory elsewhere(dir_ / "cwd");
  std::vector<std::string> warnings;
  const ModelPtr m = LoadComposedModel((dir_ / "w/world.xml").string(), LoadVehicleConfig(kQuad), &warnings);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_TEXTURE, "g"), 0);
  EXPECT_EQ(m->ntex, 2);  // the world's and the vehicle's
}

TEST_F(Composition, TheWorldsCompilerRulesAndTheVehiclesIsWarned) {
  // A world with its own compiler settings; the vehicle's differing ones are dropped
  // with a warning each, its autolimits kept, its angle unit used for its own eulers.
  WriteFile(dir_ / "world.xml",
            "<mujoco><compiler angle=\"radian\" boundmass=\"0.001\"/>"
            "<visual><global offwidth=\"320\" offheight=\"240\"/></visual>"
            "<worldbody><geom name=\"ground\" type=\"plane\" size=\"20 20 1\"/></worldbody></mujoco>\n");
  std::string xml = FixtureXml();
  xml.replace(xml.find("<compiler autolimits"), 20, "<compiler boundmass=\"0.01\" inertiafromgeom=\"true\" autolimits");
  WriteFile(dir_ / "v.xml", xml);
  VehicleConfig c = LoadVehicleConfig(kQuad);
  c.model_path = (dir_ / "v.xml").string();
  std::vector<std::string> warnings;
  const ModelPtr m = LoadComposedModel((dir_ / "world.xml").string(), c, &warnings);
  auto has = [&](const std::string& needle) {
    for (const auto& w : warnings) {
      if (w.find(needle) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("<compiler boundmass=\"0.01\"> overridden by the world's boundmass=\"0.001\"")) << warnings.size();
  EXPECT_TRUE(has("<compiler inertiafromgeom=\"true\"> dropped"));
  EXPECT_FALSE(has("autolimits"));
  // Its motors (ctrlrange without ctrllimited) compiled: autolimits was kept.
  const int a = mj_name2id(m.get(), mjOBJ_ACTUATOR, "thrust1");
  ASSERT_GE(a, 0);
  EXPECT_TRUE(m->actuator_ctrllimited[a]);
  // The vehicle's euler="0 0 90" is read in its own degrees, not the world's radians:
  // the mesh geom sits as in a world of MuJoCo's default degrees.
  std::vector<std::string> ignored;
  const ModelPtr in_degrees = LoadComposedModel(kSrc + "/models/worlds/empty.xml", LoadVehicleConfig(kQuad), &ignored);
  auto mesh_quat = [](const mjModel* model) {
    for (int g = 0; g < model->ngeom; ++g) {
      if (model->geom_type[g] == mjGEOM_MESH)
        return Eigen::Vector4d(Eigen::Map<const Eigen::Vector4d>(model->geom_quat + 4 * g));
    }
    return Eigen::Vector4d(Eigen::Vector4d::Zero());
  };
  EXPECT_LT((mesh_quat(m.get()) - mesh_quat(in_degrees.get())).norm(), 1e-12);
  EXPECT_GT(mesh_quat(m.get()).norm(), 0.5);
}

TEST_F(Composition, IncludesResolveAgainstTheIncludingFile) {
  // The fixture's actuators moved into parts/motors.xml, included with a relative path.
  fs::create_directories(dir_ / "parts");
  std::string xml = FixtureXml();
  const size_t a0 = xml.find("  <actuator>"), a1 = xml.find("</actuator>") + 11;
  WriteFile(dir_ / "parts/motors.xml", "<mujoco>\n" + xml.substr(a0, a1 - a0) + "\n</mujoco>\n");
  xml.replace(a0, a1 - a0, "  <include file=\"parts/motors.xml\"/>");
  WriteFile(dir_ / "v.xml", xml);
  WriteFile(dir_ / "v.yaml", "model: v.xml\nbody: quad\nrotors: [thrust1, thrust2, thrust3, thrust4]\n");
  fs::create_directories(dir_ / "cwd");
  const InDirectory elsewhere(dir_ / "cwd");
  Simulation sim(
      LoadScenario(kSrc + "/scenarios/hover.yaml", {"vehicle=" + (dir_ / "v.yaml").string(), "duration_s=0.1"}));
  EXPECT_EQ(sim.model()->nu, 4);
  EXPECT_EQ(sim.vehicle().rotors.size(), 4u);
}

// --- Bad vehicles: exit 2 at load, nothing written --------------------------------

class BadVehicle : public saa::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    out_ = (dir_ / "out").string();
  }
  // A vehicle YAML (beside the fixture's MJCF variant, if one is given).
  std::string Vehicle(const std::string& yaml, const std::string& xml = "") {
    if (!xml.empty()) WriteFile(dir_ / "v.xml", xml);
    WriteFile(dir_ / "v.yaml", yaml);
    return (dir_ / "v.yaml").string();
  }
  std::string Scenario(const std::string& vehicle, const std::string& extra = "") {
    WriteFile(dir_ / "s.yaml", "name: t\nworld: " + kSrc + "/models/worlds/empty.xml\nvehicle: " + vehicle +
                                   "\nstart: {position: [0, 0, 2]}\nduration_s: 0.1\n" + extra);
    return (dir_ / "s.yaml").string();
  }
  void ExpectRejected(const std::string& scenario, std::initializer_list<std::string> needles) {
    const auto [code, err] = Exec("run " + scenario + " --out " + out_);
    EXPECT_EQ(code, 2) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "expected one line: " << err;
    for (const auto& n : needles) EXPECT_NE(err.find(n), std::string::npos) << "'" << n << "' not in: " << err;
    EXPECT_FALSE(fs::exists(out_)) << "output written";
  }
  std::string out_;
};

TEST_F(BadVehicle, SameSpinOnEachSideIsSingularAndNamesTheRotors) {
  // An older Skydio X2 revision: thrust1 and thrust4 (the -y side) spin one way,
  // thrust2 and thrust3 (+y) the other, so yaw torque is a multiple of roll.
  std::string xml = FixtureXml();
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"site=\"thrust3\" gear=\"0 0 1 0 0 -.0201\"", "site=\"thrust3\" gear=\"0 0 1 0 0 .0201\""},
           {"site=\"thrust4\" gear=\"0 0 1 0 0 .0201\"", "site=\"thrust4\" gear=\"0 0 1 0 0 -.0201\""}}) {
    xml.replace(xml.find(from), from.size(), to);
  }
  const std::string v = Vehicle("model: v.xml\nbody: quad\nrotors: [thrust1, thrust2, thrust3, thrust4]\n", xml);
  ExpectRejected(Scenario(v), {"v.yaml:3:", "'rotors'", "singular", "'thrust2'", "'thrust3'", "'thrust4'", "'thrust1'",
                               "spin the same way"});
}

TEST_F(BadVehicle, CoincidentSameSpinRotorsAreNamed) {
  std::string xml = FixtureXml();
  xml.replace(xml.find("  </actuator>"), 0,
              "    <motor class=\"quad\" name=\"thrust1b\" site=\"thrust1\" gear=\"0 0 1 0 0 -.0201\"/>\n");
  const std::string v = Vehicle("model: v.xml\nbody: quad\nrotors: [thrust1, thrust1b, thrust3, thrust4]\n", xml);
  ExpectRejected(Scenario(v), {"'rotors'", "'thrust1' and 'thrust1b' are coincident and spin the same way"});
}

TEST_F(BadVehicle, CoaxialOppositeSpinPairIsFine) {
  // Not bad: the same rotor site with the opposite spin adds a fifth, coaxial rotor.
  std::string xml = FixtureXml();
  xml.replace(xml.find("  </actuator>"), 0,
              "    <motor class=\"quad\" name=\"thrust1b\" site=\"thrust1\" gear=\"0 0 1 0 0 .0201\"/>\n");
  const std::string v =
      Vehicle("model: v.xml\nbody: quad\nrotors: [thrust1, thrust1b, thrust2, thrust3, thrust4]\n", xml);
  const auto [code, err] = Exec("run " + Scenario(v) + " --out " + out_);
  EXPECT_NE(code, 2) << err;
  EXPECT_TRUE(fs::exists(out_ + "/metrics.json"));
}

TEST_F(BadVehicle, RotorListedTwice) {
  const std::string v = Vehicle("model: " + kSrc +
                                "/models/m100.xml\nbody: m100\n"
                                "rotors: [m100_fl, m100_fr, m100_rr, m100_fl]\n");
  ExpectRejected(Scenario(v), {"v.yaml:3:", "'rotors'", "'m100_fl' is listed twice"});
}

TEST_F(BadVehicle, SameSignYawListIsSingular) {
  // The old README recipe: one sign for every rotor.
  const std::string v = Vehicle("model: " + kSrc +
                                "/models/hexa.xml\nbody: hexa\n"
                                "rotors: [hexa_m1, hexa_m2, hexa_m3, hexa_m4, hexa_m5, hexa_m6]\n"
                                "yaw_coeff_m: [0.016, 0.016, 0.016, 0.016, 0.016, 0.016]\n");
  ExpectRejected(Scenario(v), {"'rotors'", "singular", "yaw_coeff_m", "spin the same way"});
}

TEST_F(BadVehicle, YawListOfTheWrongLength) {
  const std::string v = Vehicle("model: " + kSrc +
                                "/models/hexa.xml\nbody: hexa\n"
                                "rotors: [hexa_m1, hexa_m2, hexa_m3, hexa_m4, hexa_m5, hexa_m6]\n"
                                "yaw_coeff_m: [0.016, -0.016]\n");
  ExpectRejected(Scenario(v), {"v.yaml:4:", "'yaw_coeff_m'", "one signed value per rotor (6)"});
}

TEST_F(BadVehicle, FewerThanFourRotors) {
  const std::string v = Vehicle("model: " + kSrc +
                                "/models/m100.xml\nbody: m100\n"
                                "rotors: [m100_fl, m100_fr, m100_rr]\n");
  ExpectRejected(Scenario(v), {"'rotors'", "at least 4"});
}

TEST_F(BadVehicle, SaaWithoutStereoPairs) {
  ExpectRejected(Scenario(kQuad, "saa: {enabled: true}\n"),
                 {"s.yaml:6:", "'saa.enabled'", "no stereo pairs", "cameras:"});
}

TEST_F(BadVehicle, SaaWithoutStereoPairsSetOnTheCommandLine) {
  const auto [code, err] =
      Exec("run " + Scenario(kSrc + "/models/mini.yaml") + " --set saa.enabled=true --out " + out_);
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("--set saa.enabled"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(BadVehicle, ExplorationWithACamerasBlockButNoDepthCamera) {
  ExpectRejected(Scenario(kSrc + "/models/mini_cameras.yaml", "explore: {enabled: true}\n"),
                 {"explore.depth_camera", "'depth_front'"});
}

TEST_F(BadVehicle, MissingAssetNamesTheElementAndWhereItLooked) {
  std::string xml = FixtureXml();
  xml.replace(xml.find("quad_shell.obj"), 14, "absent.obj");
  const std::string v = Vehicle("model: v.xml\nbody: quad\nrotors: [thrust1, thrust2, thrust3, thrust4]\n", xml);
  ExpectRejected(Scenario(v), {"v.xml:", "<mesh file=\"absent.obj\">", "no file at", "assets/absent.obj"});
}

// --- A vehicle YAML that contradicts the MJCF: warned, the YAML wins --------------

TEST(Contradictions, ThrustLimitAndYawFromTheYamlWinAndAreWritten) {
  const fs::path dir = fs::temp_directory_path() / ("saa_contradict_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  WriteFile(dir / "v.yaml", "model: " + kSrc +
                                "/models/m100.xml\nbody: m100\n"
                                "rotors: [m100_fl, m100_fr, m100_rr, m100_rl]\nthrust_max_n: 10\n"
                                "yaw_coeff_m: [0.02, -0.02, 0.02, -0.02]\n");
  Simulation sim(LoadScenario(kSrc + "/scenarios/hover.yaml", {"vehicle=" + (dir / "v.yaml").string()}));
  fs::remove_all(dir);
  const Vehicle& v = sim.vehicle();
  EXPECT_TRUE(AnyWarningHas(v, "thrust_max_n"));
  EXPECT_TRUE(AnyWarningHas(v, "the vehicle YAML wins"));
  for (int i = 0; i < 4; ++i) {
    const int a = v.actuator_ids[i];
    EXPECT_DOUBLE_EQ(sim.model()->actuator_ctrlrange[2 * a + 1], 10.0);  // gear_z is 1
    EXPECT_DOUBLE_EQ(sim.model()->actuator_gear[6 * a + 5], i % 2 == 0 ? 0.02 : -0.02);
    EXPECT_DOUBLE_EQ(v.rotors[i].f_max_N, 10.0);
  }
}

}  // namespace
}  // namespace saa::sim
