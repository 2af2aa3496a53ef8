// Campaign batches: SAA-off twins (<run>_off, result "reference", outside the exit
// code, skipped in JUnit) and named configurations (<run>_<NAME>, batch.config),
// from the command line and from a suite's `twins: true`.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/sim/temp_dir.h"
#include "tests/sim/saa_sim_cli.h"

namespace {

namespace fs = std::filesystem;
const std::string kSrc = SAA_SOURCE_DIR;

std::pair<int, std::string> Exec(const std::string& args) {
  return saa::testing::RunSaaSim(args, saa::testing::Capture::kBoth);
}

nlohmann::json Read(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class CampaignBatch : public saa::testing::TempDirTest {
 protected:
  // A one-second SAA-on hover (ten frames), goal where it starts unless told otherwise.
  std::string Scenario(const std::string& name, const std::string& extra) {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << "name: " << name << "\nworld: " << kSrc << "/models/worlds/throw.xml\nvehicle: " << kSrc
                     << "/models/m100.yaml\nstart: {position: [0, 0, 2]}\nseed: 9\nduration_s: 1\n"
                     << "saa: {enabled: true, perception_hz: 10}\n"
                     << extra;
    return p.string();
  }
};

TEST_F(CampaignBatch, TwinsAreReferencesOutsideTheExitCode) {
  const std::string f = Scenario("calm", "");
  const fs::path out = dir_ / "out", xml = dir_ / "j.xml";
  const auto [code, text] =
      Exec("batch " + f + " --twins --repeat 2 -j 2 --images none --out " + out.string() + " --junit " + xml.string());
  EXPECT_EQ(code, 0) << text;
  std::set<std::string> runs;
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.is_directory()) runs.insert(e.path().filename().string());
  }
  EXPECT_EQ(runs, (std::set<std::string>{"calm_r00", "calm_r00_off", "calm_r01", "calm_r01_off"}));
  const nlohmann::json twin = Read(out / "calm_r01_off/metrics.json");
  EXPECT_EQ(twin["result"], "reference");
  EXPECT_EQ(twin["saa_enabled"], false);
  EXPECT_EQ(twin["batch"]["twin"], true);
  EXPECT_EQ(twin["seed"], Read(out / "calm_r01/metrics.json")["seed"]);  // the same draw
  EXPECT_EQ(Read(out / "calm_r01/metrics.json")["saa_enabled"], true);
  std::ifstream in(xml);
  const std::string junit((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(junit.find("tests=\"4\" failures=\"0\" errors=\"0\" skipped=\"2\""), std::string::npos) << junit;

  // Failing runs fail the batch; their twins are still references, skipped in JUnit.
  const std::string far = Scenario("far", "mission: {waypoints: [[20, 0, 2]]}\n");
  const fs::path out2 = dir_ / "out2", xml2 = dir_ / "j2.xml";
  EXPECT_EQ(Exec("batch " + far + " --twins --images none --out " + out2.string() + " --junit " + xml2.string()).first,
            1);
  EXPECT_EQ(Read(out2 / "far_off/metrics.json")["result"], "reference");
  std::ifstream in2(xml2);
  const std::string junit2((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_NE(junit2.find("tests=\"2\" failures=\"1\" errors=\"0\" skipped=\"1\""), std::string::npos) << junit2;
}

TEST_F(CampaignBatch, ConfigurationsFlyTheSameDrawsUnderTheirNames) {
  const std::string f = Scenario("cfg", "vary: [{key: mission.goal_tolerance_m, range: [0.2, 0.4]}]\n");
  const fs::path out = dir_ / "out";
  const auto [code, text] = Exec("batch " + f +
                                 " --images none -j 2 --config slow:saa.perception_hz=5 "
                                 "--config big:saa.avoid.bubble_radius_m=2.5,saa.latency_s=0.1 --out " +
                                 out.string());
  ASSERT_EQ(code, 0) << text;
  const nlohmann::json slow = Read(out / "cfg_slow/metrics.json"), big = Read(out / "cfg_big/metrics.json");
  EXPECT_EQ(slow["batch"]["config"], "slow");
  EXPECT_EQ(big["batch"]["config"], "big");
  EXPECT_EQ(slow["batch"]["drawn"], big["batch"]["drawn"]);  // the same draw under both
  EXPECT_FALSE(fs::exists(out / "cfg"));                     // only the named configurations fly
  EXPECT_NE(big["overrides"].dump().find("saa.latency_s=0.1"), std::string::npos) << big["overrides"].dump();
}

TEST_F(CampaignBatch, SuiteTwinsKeyAndBadConfigurations) {
  Scenario("a", "");
  const fs::path suite = dir_ / "suite.yaml";
  std::ofstream(suite) << "scenarios: [a.yaml]\ntwins: true\n";
  const auto [code, text] = Exec("batch " + suite.string() + " --manifest --out " + (dir_ / "o").string());
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("/a_off --quiet"), std::string::npos) << text;
  EXPECT_NE(text.find("--set saa.enabled=false"), std::string::npos);
  EXPECT_NE(text.find("--batch-twin"), std::string::npos);
  for (const std::string bad :
       {"nocolon", "off:saa.latency_s=0.1", "x:justtext", "x/y:saa.latency_s=1", "x:saa.no_such_key=1"}) {
    const auto [c, t] = Exec("batch " + suite.string() + " --manifest --config " + bad);
    EXPECT_EQ(c, 2) << bad << ": " << t;
    EXPECT_NE(t.find(bad.find("no_such") != std::string::npos ? "no_such_key" : "--config"), std::string::npos) << t;
  }
}

}  // namespace
