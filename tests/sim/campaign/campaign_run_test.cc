// The one classification of runs (sim/campaign/campaign_run.h) as summarize writes it:
// an interrupted run is a crash outside the rates, with no clearance, in summary.csv
// and stats.json alike; a collision counts 0 m; each SAA-on run finds the SAA-off
// twin of its draw; runs without a readable metrics.json are crash rows in no group;
// stats.json lists the SAA-on failures in order and says whether the batch is a campaign.
#include "sim/campaign/campaign_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/sim/saa_sim_cli.h"
#include "tests/sim/temp_dir.h"

namespace {

namespace fs = std::filesystem;

nlohmann::json Read(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class RunClass : public saa::testing::TempDirTest {
 protected:
  // A run's metrics.json as `saa_sim run` writes its campaign fields.
  void Run(const std::string& id, const std::string& result, bool saa, bool collided, nlohmann::json clearance,
           int seed, const std::string& config = "") {
    fs::create_directories(dir_ / id);
    nlohmann::json m = {{"scenario", "throw"}, {"seed", seed},           {"result", result},
                        {"reason", ""},        {"collided", collided},   {"min_clearance_m", clearance},
                        {"near_miss_m", 0.5},  {"saa_enabled", saa},     {"goal_reached", !collided},
                        {"batch", {{"repeat", seed - 100}, {"drawn", {"encounter.speed_mps=" + std::to_string(seed)}}}}};
    if (!config.empty()) m["batch"]["config"] = config;
    if (!saa) m["batch"]["twin"] = true;
    std::ofstream(dir_ / id / "metrics.json") << m.dump(2);
  }
  // {run: summary.json row} after summarize.
  std::map<std::string, nlohmann::json> Summarize() {
    saa::testing::RunSaaSim("summarize " + dir_.string());
    std::map<std::string, nlohmann::json> rows;
    for (const auto& row : Read(dir_ / "summary.json")) rows[row["run"].get<std::string>()] = row;
    return rows;
  }
};

TEST_F(RunClass, AnInterruptedRunIsACrashWithoutClearanceEverywhere) {
  Run("a_r00", "pass", true, false, 0.3, 100);
  Run("a_r01", "interrupted", true, false, 0.2, 101);  // stopped at 0.2 m: no result, no near miss
  Run("a_r02", "fail", true, true, 0.0, 102);
  auto rows = Summarize();
  EXPECT_EQ(rows["a_r01"]["crash"], true);
  EXPECT_TRUE(rows["a_r01"]["clearance_m"].is_null());
  EXPECT_TRUE(rows["a_r01"]["near_miss"].is_null());
  EXPECT_EQ(rows["a_r00"]["crash"], false);
  EXPECT_EQ(rows["a_r00"]["near_miss"], true);  // 0.3 m < near_miss_m 0.5 m
  EXPECT_DOUBLE_EQ(rows["a_r00"]["clearance_m"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(rows["a_r02"]["clearance_m"].get<double>(), 0.0);
  const nlohmann::json g = Read(dir_ / "stats.json")["groups"][0];
  EXPECT_EQ(g["n"], 2);
  EXPECT_EQ(g["crashes"], 1);
  EXPECT_EQ(g["near_misses"], 2);
  EXPECT_DOUBLE_EQ(g["clearance_p50"].get<double>(), 0.15);  // of 0 and 0.3 m; the interrupted 0.2 m left out
  std::ifstream csv(dir_ / "summary.csv");
  std::string header;
  std::getline(csv, header);
  const std::string tail = ",sim_time_s,config,saa,twin,crash,clearance_m,near_miss";
  ASSERT_GE(header.size(), tail.size());
  EXPECT_EQ(header.substr(header.size() - tail.size()), tail) << header;
}

TEST_F(RunClass, EachSaaOnRunFindsTheTwinOfItsDrawAndConfiguration) {
  Run("t_r00_fast", "pass", true, false, 1.0, 100, "fast");
  Run("t_r00_fast_off", "reference", false, true, 0.0, 100, "fast");
  Run("t_r00_slow", "fail", true, true, 0.0, 100, "slow");
  Run("t_r00_slow_off", "reference", false, false, 0.4, 100, "slow");
  Run("t_r01_fast", "pass", true, false, 2.0, 101, "fast");  // its twin never flew
  auto rows = Summarize();
  EXPECT_EQ(rows["t_r00_fast"]["twin"], "t_r00_fast_off");
  EXPECT_EQ(rows["t_r00_slow"]["twin"], "t_r00_slow_off");
  EXPECT_TRUE(rows["t_r01_fast"]["twin"].is_null());
  EXPECT_TRUE(rows["t_r00_fast_off"]["twin"].is_null());
  EXPECT_EQ(rows["t_r00_slow"]["config"], "slow");
  EXPECT_EQ(rows["t_r00_slow_off"]["saa"], "off");
  const nlohmann::json stats = Read(dir_ / "stats.json");
  EXPECT_EQ(stats["campaign"], true);
  // SAA-on failures only (the twin's 0.4 m is a reference), collisions first.
  EXPECT_EQ(stats["failures"], nlohmann::json::array({"t_r00_slow"}));
  for (const auto& g : stats["groups"]) {
    if (g["saa"] != "on") continue;
    EXPECT_EQ(g["twins_collisions"], g["config"] == "fast" ? 1 : 0) << g.dump();
  }
}

TEST_F(RunClass, FailuresAreOrderedCollisionsFirstThenByClearance) {
  Run("c", "pass", true, false, 0.45, 102);
  Run("a", "fail", true, true, 0.0, 100);
  Run("b", "pass", true, false, 0.05, 101);
  Run("d", "pass", true, false, 0.6, 103);  // beyond near_miss_m
  Summarize();
  const nlohmann::json stats = Read(dir_ / "stats.json");
  EXPECT_EQ(stats["failures"], nlohmann::json::array({"a", "b", "c"}));
  EXPECT_EQ(stats["campaign"], false);  // no twin, no configuration
}

TEST_F(RunClass, RunsWithoutReadableMetricsAreCrashesInNoGroup) {
  Run("a", "pass", true, false, 1.0, 100);
  fs::create_directories(dir_ / "b_killed");
  std::ofstream(dir_ / "b_killed" / "log.txt") << "started\n";
  fs::create_directories(dir_ / "c_malformed");
  std::ofstream(dir_ / "c_malformed" / "metrics.json") << R"({"scenario": "throw", "result": 3})";
  auto rows = Summarize();
  for (const char* run : {"b_killed", "c_malformed"}) {
    EXPECT_EQ(rows[run]["result"], "crash") << run;
    EXPECT_EQ(rows[run]["crash"], true) << run;
    EXPECT_TRUE(rows[run]["saa"].is_null()) << run;
    EXPECT_TRUE(rows[run]["config"].is_null()) << run;
  }
  const nlohmann::json stats = Read(dir_ / "stats.json");
  ASSERT_EQ(stats["groups"].size(), 1u);  // no ("", "", "on") group for the malformed run
  EXPECT_EQ(stats["groups"][0]["n"], 1);
  EXPECT_EQ(stats["groups"][0]["crashes"], 0);
  EXPECT_EQ(stats["unread"], nlohmann::json::array({"b_killed", "c_malformed"}));
}

TEST(RunClassOf, ReadsTheRunsOwnNearMissDistanceAndKeepsItsSetsApartFromItsDraws) {
  const nlohmann::json m = {{"scenario", "s"},
                            {"seed", 3},
                            {"result", "pass"},
                            {"collided", false},
                            {"min_clearance_m", 0.8},
                            {"near_miss_m", 1.0},
                            {"scenario_file", "/x/s.yaml"},
                            {"overrides", {"seed=3", "saa.perception_hz=5", "encounter.speed_mps=2.5"}},
                            {"batch", {{"repeat", 0}, {"drawn", {"encounter.speed_mps=2.5"}}}}};
  const saa::sim::CampaignRun r = saa::sim::ClassifyRun("s_r00", m);
  EXPECT_TRUE(r.near_miss);  // 0.8 m under the run's 1.0 m
  EXPECT_EQ(r.saa, "on");    // no saa_enabled, not a twin
  EXPECT_EQ(r.sets, (std::vector<std::string>{"seed=3", "saa.perception_hz=5"}));
  EXPECT_EQ(r.drawn.at("encounter.speed_mps"), "2.5");
  const saa::sim::CampaignRun crash = saa::sim::ClassifyRun("s_r01", {{"result", "crash"}, {"collided", true}});
  EXPECT_TRUE(crash.crash);
  EXPECT_FALSE(crash.near_miss);
  EXPECT_TRUE(std::isnan(crash.min_clearance_m));
}

}  // namespace
