// `saa_sim regress`: a short fixed-seed batch matches the committed short baseline
// (tests/data/baseline_short/, made by `scripts/run --baseline`), and a planted
// regression — worse clearance and a collision — is caught.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/sim/temp_dir.h"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
const std::string kSrc = SAA_SOURCE_DIR;
const std::string kSim = std::string(SAA_BINARY_DIR) + "/bin/saa_sim";
const fs::path kBaseline = fs::path(kSrc) / "tests/data/baseline_short";

int Exec(const std::string& args) {
  // From the source tree, since the batch arguments name scenarios relative to it.
  const int status = std::system(("cd " + kSrc + " && " + kSim + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json Read(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

void Write(const fs::path& p, const nlohmann::json& j) { std::ofstream(p) << j.dump(2); }

class Regress : public saa::testing::TempDirTest {
 protected:
  // A copy of the committed short baseline to tamper with.
  fs::path Copy() {
    const fs::path c = dir_ / "current";
    fs::copy(kBaseline, c, fs::copy_options::recursive);
    return c;
  }
  std::string Args(const fs::path& current) const {
    return "regress --baseline " + kBaseline.string() + " --current " + current.string() +
           " --tolerances " + kSrc + "/results/tolerances.yaml";
  }
};

TEST_F(Regress, ShortFixedSeedBatchMatchesTheCommittedBaseline) {
  std::ifstream in(kSrc + "/tests/data/baseline_short.args");
  std::string args((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  args.erase(args.find_last_not_of(" \n") + 1);
  const fs::path current = dir_ / "batch";
  ASSERT_EQ(Exec("batch " + args + " --out " + current.string()), 0);
  EXPECT_EQ(Exec(Args(current)), 0);
  EXPECT_EQ(Read(current / "regress.json")["regressions"], 0);
}

TEST_F(Regress, CatchesWorseClearanceAndACollision) {
  const fs::path current = Copy();
  ASSERT_EQ(Exec(Args(current)), 0);  // an untouched copy is no regression
  nlohmann::json m = Read(current / "tree_approach/metrics.json");
  m["min_clearance_m"] = m["min_clearance_m"].get<double>() - 0.3;
  m["collided"] = true;
  Write(current / "tree_approach/metrics.json", m);
  EXPECT_EQ(Exec(Args(current)), 1);
  int flagged = 0;
  const nlohmann::json report = Read(current / "regress.json");
  for (const auto& row : report["rows"]) {
    if (row["verdict"] != "REGRESSION") continue;
    const std::string run = row["run"];
    if (run.rfind("group ", 0) == 0) {  // the baseline has stats.json: its group may regress too
      EXPECT_NE(run.find("tree_approach"), std::string::npos) << run;
      continue;
    }
    EXPECT_EQ(run, "tree_approach");
    flagged += row["metric"] == "min_clearance_m" || row["metric"] == "collided";
  }
  EXPECT_EQ(flagged, 2);
}

TEST_F(Regress, WithinToleranceIsNoRegressionAndTimingNeverFails) {
  const fs::path current = Copy();
  nlohmann::json m = Read(current / "thrown_box/metrics.json");
  m["min_clearance_m"] = m["min_clearance_m"].get<double>() - 0.05;  // tolerance 0.10
  m["wall_time_s"] = 1e6;
  m["real_time_factor"] = 1e-6;
  Write(current / "thrown_box/metrics.json", m);
  EXPECT_EQ(Exec(Args(current)), 0);
}

TEST_F(Regress, MissingRunFailsAndNewRunIsReported) {
  fs::path current = Copy();
  fs::rename(current / "thrown_box", current / "thrown_box_renamed");
  EXPECT_EQ(Exec(Args(current)), 1);
  bool missing = false, added = false;
  const nlohmann::json report = Read(current / "regress.json");
  for (const auto& row : report["rows"]) {
    missing |= row["run"] == "thrown_box" && row["verdict"] == "REGRESSION";
    added |= row["run"] == "thrown_box_renamed" && row["verdict"] == "new";
  }
  EXPECT_TRUE(missing);
  EXPECT_TRUE(added);
}

}  // namespace
