// `saa_sim stats --by`: bins follow the range the runs' scenario declares (not the
// drawn values' extremes), the scenario loaded with the runs' --set overrides but not
// their draws; a key drawn from choices has a cell per choice in the declared order;
// a moved scenario file is found at its path's tail below the working directory;
// without a readable scenario file the bins span the drawn values and say why.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/sim/saa_sim_cli.h"
#include "tests/sim/temp_dir.h"

namespace {

namespace fs = std::filesystem;
const std::string kThrowSmall = std::string(SAA_SOURCE_DIR) + "/tests/data/scenarios/throw_small.yaml";

nlohmann::json Read(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class Envelope : public saa::testing::TempDirTest {
 protected:
  // A throw_small run of the given draws; sets: its other --set overrides.
  void Run(const std::string& id, double speed, const std::string& bearing, bool collided,
           const std::string& file = kThrowSmall, const std::vector<std::string>& sets = {}) {
    fs::create_directories(dir_ / id);
    char s[64];
    std::snprintf(s, sizeof s, "encounter.speed_mps=%g", speed);
    const std::vector<std::string> drawn = {"encounter.bearing_deg=" + bearing, s};
    std::vector<std::string> overrides = sets;
    overrides.insert(overrides.end(), drawn.begin(), drawn.end());
    const nlohmann::json m = {{"scenario", "throw_small"}, {"seed", 7},          {"result", collided ? "fail" : "pass"},
                              {"collided", collided},      {"saa_enabled", true}, {"min_clearance_m", 1.0},
                              {"scenario_file", file},     {"overrides", overrides},
                              {"batch", {{"repeat", 0}, {"drawn", drawn}}}};
    std::ofstream(dir_ / id / "metrics.json") << m.dump(2);
  }
  nlohmann::json Stats(const std::string& by) {
    const auto [code, text] = saa::testing::RunSaaSim("stats " + dir_.string() + " " + by, saa::testing::Capture::kBoth);
    EXPECT_EQ(code, 0) << text;
    return Read(dir_ / "stats_by.json");
  }
};

TEST_F(Envelope, BinsDivideTheDeclaredRangeNotTheDrawnOne) {
  // Drawn 3.2 ... 3.8 m/s of the declared [3, 5]: the drawn extremes would make [3.2, 3.5) and [3.5, 3.8].
  Run("r0", 3.2, "0", true);
  Run("r1", 3.5, "90", false);
  Run("r2", 3.8, "0", false);
  const nlohmann::json b = Stats("--by speed_mps:2");
  const nlohmann::json& axis = b["bins"]["throw_small"]["encounter.speed_mps"];
  EXPECT_EQ(axis["labels"], nlohmann::json::array({"[3, 4)", "[4, 5]"}));
  EXPECT_EQ(axis["range"], nlohmann::json::array({3.0, 5.0}));
  EXPECT_EQ(axis["from"], "declared");
  ASSERT_EQ(b["cells"].size(), 1u);  // all three in the first bin; the empty one is still in the labels
  EXPECT_EQ(b["cells"][0]["encounter.speed_mps"], "[3, 4)");
  EXPECT_EQ(b["cells"][0]["n"], 3);
  EXPECT_EQ(b["cells"][0]["collisions"], 1);
}

TEST_F(Envelope, ChoicesAreCellsInTheDeclaredOrder) {
  Run("r0", 4.5, "180", false);
  Run("r1", 3.5, "0", true);
  const nlohmann::json b = Stats("--by bearing_deg:5");  // choices: BINS does not apply
  EXPECT_EQ(b["bins"]["throw_small"]["encounter.bearing_deg"]["labels"], nlohmann::json::array({"0", "90", "180"}));
  ASSERT_EQ(b["cells"].size(), 2u);
  EXPECT_EQ(b["cells"][0]["encounter.bearing_deg"], "0");  // in the declared order, not as text ("0" < "180")
  EXPECT_EQ(b["cells"][1]["encounter.bearing_deg"], "180");
}

TEST_F(Envelope, TheRunsSetsApplyButNotTheirDraws) {
  // --set encounter.speed_mps=[3, 9] widened the range the runs drew from.
  Run("r0", 8.5, "0", false, kThrowSmall, {"seed=7", "encounter.speed_mps=[3, 9]"});
  Run("r1", 3.5, "90", false, kThrowSmall, {"seed=7", "encounter.speed_mps=[3, 9]"});
  const nlohmann::json b = Stats("--by speed_mps:3");
  EXPECT_EQ(b["bins"]["throw_small"]["encounter.speed_mps"]["labels"],
            nlohmann::json::array({"[3, 5)", "[5, 7)", "[7, 9]"}));
}

TEST_F(Envelope, AMovedScenarioFileIsFoundBelowTheWorkingDirectory) {
  // Flown from a checkout at /gone; stats runs in this one's root.
  Run("r0", 3.2, "0", false, "/gone/checkout/tests/data/scenarios/throw_small.yaml");
  const auto [code, text] = saa::testing::RunSaaSim("stats " + dir_.string() + " --by speed_mps:2",
                                                    saa::testing::Capture::kBoth, "cd " SAA_SOURCE_DIR " &&");
  ASSERT_EQ(code, 0) << text;
  const nlohmann::json axis = Read(dir_ / "stats_by.json")["bins"]["throw_small"]["encounter.speed_mps"];
  EXPECT_EQ(axis["from"], "declared");
  EXPECT_EQ(axis["labels"], nlohmann::json::array({"[3, 4)", "[4, 5]"}));
  EXPECT_EQ(axis["note"], "read from tests/data/scenarios/throw_small.yaml: the recorded "
                          "/gone/checkout/tests/data/scenarios/throw_small.yaml is gone");
}

TEST_F(Envelope, WithoutTheScenarioFileTheDrawnValuesSpanTheBinsAndSaySo) {
  Run("r0", 3.2, "0", false, (dir_ / "moved.yaml").string());
  Run("r1", 3.8, "0", false, (dir_ / "moved.yaml").string());
  const auto [code, text] = saa::testing::RunSaaSim("stats " + dir_.string() + " --by speed_mps:2",
                                                    saa::testing::Capture::kBoth);
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("2 bins of the drawn values [3.2, 3.8] (the scenario could not be read"), std::string::npos)
      << text;
  const nlohmann::json axis = Read(dir_ / "stats_by.json")["bins"]["throw_small"]["encounter.speed_mps"];
  EXPECT_EQ(axis["from"], "drawn");
  EXPECT_EQ(axis["labels"], nlohmann::json::array({"[3.2, 3.5)", "[3.5, 3.8]"}));
  EXPECT_NE(axis["note"].get<std::string>().find("moved.yaml"), std::string::npos) << axis.dump();
}

}  // namespace
