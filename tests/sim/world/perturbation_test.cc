// Perturbations: off by default and inert at zero; MuJoCo's fluid model pushes the
// vehicle with the inertia-box drag and the hovering drone settles where the
// controller's gain says, world bodies shielded; the state error is reproducible,
// moves the flight (a bias shifts the true hover point by minus the bias) while the
// recorder keeps the truth; draws are per run; bad values are bad input (exit 2).
#include "sim/scenario/draws.h"
#include "sim/world/perturbation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/base/errors.h"
#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"
#include "tests/sim/saa_sim_cli.h"
#include "tests/sim/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using saa::sim::InputError;
using saa::sim::LoadScenario;
using saa::sim::RunResult;
using saa::sim::Scenario;
using saa::sim::Simulation;
const std::string kSrc = SAA_SOURCE_DIR;
const std::string kHover = kSrc + "/scenarios/hover.yaml";
const std::string kPerturbed = kSrc + "/tests/data/scenarios/perturbed_hover.yaml";

// A hover at (0, 0, 2) from rest with the given overrides.
Scenario Hover(std::vector<std::string> sets) {
  sets.insert(sets.begin(), {"start.velocity=[0, 0, 0]", "duration_s=8"});
  return LoadScenario(kHover, sets);
}

// The inertia-box drag MuJoCo 2.2.2 documents for a body at rest in wind w_W
// (engine_passive.c, mj_inertiaBoxFluidModel): per axis of the inertial frame,
// F_i = -1/2 rho A_i |u_i| u_i with u = -wind and A_i the face of the box whose
// sides are b_x = sqrt(6 (I_yy + I_zz - I_xx) / m), ... Written here independently.
Eigen::Vector3d BoxDrag(const mjModel* m, int body, const Eigen::Matrix3d& R_WI, const Eigen::Vector3d& wind_W,
                        double rho) {
  const double* I = m->body_inertia + 3 * body;
  const double mass = m->body_mass[body];
  const Eigen::Vector3d b(std::sqrt(6 * (I[1] + I[2] - I[0]) / mass), std::sqrt(6 * (I[0] + I[2] - I[1]) / mass),
                          std::sqrt(6 * (I[0] + I[1] - I[2]) / mass));
  const Eigen::Vector3d area(b.y() * b.z(), b.x() * b.z(), b.x() * b.y());
  const Eigen::Vector3d u_I = R_WI.transpose() * -wind_W;
  Eigen::Vector3d f_I;
  for (int i = 0; i < 3; ++i) f_I(i) = -0.5 * rho * area(i) * std::abs(u_I(i)) * u_I(i);
  return R_WI * f_I;
}

// Mean of the logged true positions from t0 on [m].
Eigen::Vector3d MeanPosition(const RunResult& r, double t0) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& s : r.trajectory) {
    if (s.t < t0) continue;
    sum += s.p_W;
    ++n;
  }
  return sum / std::max(n, 1);
}

double MaxDistance(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.trajectory.size(), b.trajectory.size());
  double d = 0;
  for (size_t i = 0; i < std::min(a.trajectory.size(), b.trajectory.size()); ++i) {
    d = std::max(d, (a.trajectory[i].p_W - b.trajectory[i].p_W).norm());
  }
  return d;
}

// metrics.json without the fields that differ between identical runs or name the overrides.
nlohmann::json Comparable(nlohmann::json j) {
  for (const char* k : {"wall_time_s", "real_time_factor", "timing_ms", "overrides", "provenance"}) j.erase(k);
  return j;
}

TEST(Perturb, AbsentIsOffAndAllZeroIsInert) {
  const Scenario plain = LoadScenario(kSrc + "/scenarios/waypoints.yaml", {"duration_s=3"});
  EXPECT_FALSE(plain.perturb.enabled());
  const Scenario zero = LoadScenario(kSrc + "/scenarios/waypoints.yaml",
                                     {"duration_s=3", "perturb.wind.density_kgpm3=0", "perturb.state_noise.tau_s=0"});
  ASSERT_TRUE(zero.perturb.enabled());
  const RunResult a = Simulation(plain).Run(3.0), b = Simulation(zero).Run(3.0);
  EXPECT_FALSE(a.metrics.contains("perturb"));
  ASSERT_TRUE(b.metrics.contains("perturb"));
  EXPECT_EQ(MaxDistance(a, b), 0.0);  // bit for bit: zero wind without density, zero state error
  nlohmann::json mb = b.metrics;
  mb.erase("perturb");
  EXPECT_EQ(Comparable(a.metrics).dump(), Comparable(mb).dump());
}

TEST(Perturb, MujocoPushesTheVehicleWithTheInertiaBoxDragAndShieldsWorldBodies) {
  const Scenario sc = LoadScenario(kSrc + "/scenarios/thrown_box.yaml",
                                   {"perturb.wind.speed_mps=8", "perturb.wind.toward_deg=30",
                                    "perturb.wind.vertical_mps=-1", "perturb.wind.density_kgpm3=1.1"});
  saa::sim::ScenarioModel bound = saa::sim::LoadScenarioModel(sc);
  mjModel* m = bound.model.get();
  const saa::sim::Perturbation p(m, bound.vehicle.body_id, sc);
  const Eigen::Vector3d wind_W(8 * std::cos(M_PI / 6), 8 * std::sin(M_PI / 6), -1);
  EXPECT_NEAR((Eigen::Vector3d(m->opt.wind) - wind_W).norm(), 0, 1e-12);
  EXPECT_EQ(m->opt.density, 1.1);
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  const int vb = bound.vehicle.body_id;
  const Eigen::Matrix3d R_WI = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->ximat + 9 * vb);
  const Eigen::Vector3d want = BoxDrag(m, vb, R_WI, wind_W, 1.1);
  const Eigen::Vector3d got(d->qfrc_passive + bound.vehicle.qvel_adr);  // a free joint's force, world [N]
  EXPECT_GT(want.norm(), 0.5);  // a real push: about 1/2 rho A W^2 with A the box's face
  EXPECT_NEAR((got - want).norm(), 0, 1e-9 * want.norm()) << got.transpose() << " vs " << want.transpose();
  EXPECT_GT(got.dot(wind_W), 0);  // downwind
  const int box = mj_name2id(m, mjOBJ_BODY, "box");
  ASSERT_GT(box, 0);
  const int adr = m->jnt_dofadr[m->body_jntadr[box]];
  for (int i = 0; i < 6; ++i) EXPECT_EQ(d->qfrc_passive[adr + i], 0.0) << "the thrown box is shielded, dof " << i;
  mj_deleteData(d);
}

TEST(Perturb, SteadyWindDisplacesTheHoverByDragOverGainAndTiltsItByDragOverWeight) {
  const Scenario sc = Hover({"perturb.wind.speed_mps=8", "perturb.wind.toward_deg=90"});
  const RunResult r = Simulation(sc).Run(8.0);
  const Eigen::Vector3d e = MeanPosition(r, 5.0) - Eigen::Vector3d(0, 0, 2);
  const auto& last = r.trajectory.back();
  // The drag on the settled, nearly still drone, in its attitude at the end.
  saa::sim::ScenarioModel bound = saa::sim::LoadScenarioModel(sc);
  const mjModel* m = bound.model.get();
  const int vb = bound.vehicle.body_id;
  const Eigen::Quaterniond q_BI(m->body_iquat[4 * vb], m->body_iquat[4 * vb + 1], m->body_iquat[4 * vb + 2],
                                m->body_iquat[4 * vb + 3]);
  const Eigen::Matrix3d R_WI = (last.q_WB * q_BI).toRotationMatrix();
  const Eigen::Vector3d F = BoxDrag(m, vb, R_WI, Eigen::Vector3d(0, 8, 0) - last.v_W, 1.204);
  const double mass = bound.vehicle.body.mass_kg;
  // Lee's position loop without an integrator: m k_x e balances the drag.
  const double e_want = F.y() / (mass * sc.gains.kx.y());
  EXPECT_GT(e_want, 0.01);
  EXPECT_NEAR(e.y(), e_want, 0.05 * e_want) << "downwind offset";
  EXPECT_NEAR(e.x(), 0, 0.05 * e_want);
  const double tilt = std::acos(std::clamp(last.q_WB.toRotationMatrix()(2, 2), -1.0, 1.0));
  const double tilt_want = std::atan2(std::hypot(F.x(), F.y()), mass * 9.81 - F.z());
  EXPECT_NEAR(tilt, tilt_want, 0.05 * tilt_want) << "into the wind";
  EXPECT_LT(last.q_WB.toRotationMatrix()(1, 2), 0);  // body z leans upwind (-y)
  const nlohmann::json& w = r.metrics.at("perturb").at("wind");
  EXPECT_EQ(w.at("speed_mps"), 8.0);
  EXPECT_NEAR(w.at("mean_W")[1].get<double>(), 8.0, 1e-12);
}

TEST(Perturb, GustsAreAStationaryGaussMarkovProcess) {
  std::mt19937_64 rng(7);
  const double sigma = 0.8, tau = 0.5, dt = 0.002;
  saa::sim::GaussMarkov3 g(Eigen::Vector3d(sigma, sigma, 0), tau, &rng);
  const int n = 400000;  // 800 s: 1600 correlation times
  double sq = 0, lag = 0;
  const int k = static_cast<int>(tau / dt);
  std::vector<double> xs;
  xs.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& x = g.Step(dt, &rng);
    EXPECT_EQ(x.z(), 0.0);
    xs.push_back(x.x());
    sq += x.x() * x.x();
  }
  for (int i = k; i < n; ++i) lag += xs[i] * xs[i - k];
  EXPECT_NEAR(std::sqrt(sq / n), sigma, 0.05 * sigma);
  EXPECT_NEAR(lag / (n - k) / (sq / n), std::exp(-1.0), 0.06);  // autocorrelation e^-1 at one tau
}

TEST(Perturb, StateErrorIsReproducibleMovesTheFlightAndLeavesTheRecorderTheTruth) {
  const std::vector<std::string> noise = {"perturb.state_noise.pos_sigma_x_m=0.05",
                                          "perturb.state_noise.vel_sigma_y_mps=0.1", "perturb.state_noise.tau_s=0.3"};
  auto fly = [&](std::vector<std::string> sets) { return Simulation(Hover(sets)).Run(4.0); };
  const RunResult a = fly(noise), b = fly(noise), clean = fly({});
  EXPECT_EQ(MaxDistance(a, b), 0.0);       // same seed, same flight
  EXPECT_GT(MaxDistance(a, clean), 5e-3);  // the noise flew
  std::vector<std::string> other = noise;
  other.push_back("seed=2");
  EXPECT_GT(MaxDistance(a, fly(other)), 5e-3);
  const nlohmann::json& s = a.metrics.at("perturb").at("state_noise");
  EXPECT_NEAR(s.at("pos_error_rms_m")[0].get<double>(), 0.05, 0.03);
  EXPECT_EQ(s.at("pos_error_rms_m")[1].get<double>(), 0.0);

  // A bias: the controller holds its estimate on the point, so the truth sits at minus the bias.
  const RunResult biased = Simulation(Hover({"perturb.state_noise.pos_bias_x_m=0.3"})).Run(8.0);
  EXPECT_NEAR(MeanPosition(biased, 5.0).x(), -0.3, 0.01);
  EXPECT_GT(biased.metrics.at("pos_rmse_m").get<double>(), 0.2);  // scored against the truth
}

TEST(Perturb, RangesAndChoicesAreDrawnPerRunAndRecorded) {
  const Scenario sc = LoadScenario(kPerturbed);
  const std::vector<std::string> d1 = Draws(sc, 1), d2 = Draws(sc, 2);
  ASSERT_EQ(d1.size(), 3u);  // pos_bias_x_m, speed_mps, toward_deg (key order)
  EXPECT_EQ(d1[0].rfind("perturb.state_noise.pos_bias_x_m=", 0), 0u);
  EXPECT_EQ(d1[1].rfind("perturb.wind.speed_mps=", 0), 0u);
  EXPECT_NE(d1, d2);
  // A run given the draws (as a batch gives them with --draw) flies and records them.
  std::vector<std::string> sets = d1;
  const Scenario drawn = LoadScenario(kPerturbed, sets);
  const RunResult r = Simulation(drawn).Run(1.0);
  const double speed = std::stod(d1[1].substr(d1[1].find('=') + 1));
  EXPECT_EQ(r.metrics.at("perturb").at("wind").at("speed_mps").get<double>(), speed);
  EXPECT_GE(speed, 3.0);
  EXPECT_LE(speed, 5.0);
  // A single run of the file with its ranges draws from its seed, the same each time,
  // and records what it drew.
  const RunResult s1 = Simulation(sc).Run(1.0), s2 = Simulation(sc).Run(1.0);
  EXPECT_EQ(s1.metrics.at("perturb").dump(), s2.metrics.at("perturb").dump());
  EXPECT_EQ(MaxDistance(s1, s2), 0.0);
  EXPECT_EQ(s1.metrics.at("drawn"), nlohmann::json(Draws(sc, sc.seed)));
}

class PerturbBadInput : public saa::testing::TempDirTest {};

TEST_F(PerturbBadInput, ValuesOutsideTheirBoundsAndUnknownKeysAreInputErrorsNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"perturb.wind.speed_mps=50", "30"},
      {"perturb.wind.speed_mps=[4, 2]", "lo <= hi"},
      {"perturb.wind.density_kgpm3={choices: [1.2, 5]}", "2"},
      {"perturb.wind.gust_tau_s=0", "correlation time"},
      {"perturb.wind.gust=1", "gust"},
      {"perturb.state_noise.pos_sigma_x_m=-0.1", "GNSS"},
      {"perturb.state_noise.vel_bias_z_mps=[1, 2, 3]", "[lo, hi]"},
      {"perturb.state_noise=3", "mapping"},
      {"perturb.gusts=1", "gusts"},
  };
  for (const auto& [set, words] : cases) {
    try {
      (void)LoadScenario(kHover, {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const InputError& e) {
      const std::string key = set.substr(0, set.find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << set << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << set << ": " << e.what();
    }
  }
  // The program: exit 2, one line naming the key, no output.
  const auto [code, text] = saa::testing::RunSaaSim("run " + kHover + " --out " + (dir_ / "out").string() +
                                                    " --set perturb.wind.speed_mps=-3");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("perturb.wind.speed_mps"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "metrics.json"));
}

}  // namespace
