// A run streams its logs to its folder as it goes, and SIGTERM or SIGINT stops it
// with a valid record of what it flew: metrics.json marked `interrupted`, complete CSV
// rows up to the stop, no partial files, exit 128 + the signal. An output folder that
// cannot be written is bad input before the first step.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/sim/saa_sim_cli.h"
#include "tests/sim/temp_dir.h"

namespace {

namespace fs = std::filesystem;
const std::string kSrc = SAA_SOURCE_DIR;
const std::string kSim = std::string(SAA_BINARY_DIR) + "/bin/saa_sim";

class StreamedRun : public saa::testing::TempDirTest {
 protected:
  // A hover that would never end on its own (SAA off: it flies far faster than real time).
  std::string Endless() {
    const fs::path p = dir_ / "endless.yaml";
    std::ofstream(p) << "name: endless\nworld: " << kSrc << "/models/worlds/empty.xml\nvehicle: " << kSrc
                     << "/models/m100.yaml\nstart: {position: [0, 0, 2]}\nseed: 5\nduration_s: 1e9\n";
    return p.string();
  }

  // Starts `saa_sim ARGS...` with its output discarded.
  static pid_t Start(std::vector<std::string> args) {
    const pid_t pid = fork();
    if (pid == 0) {
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      dup2(null, 2);
      std::vector<char*> argv{const_cast<char*>(kSim.c_str())};
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(kSim.c_str(), argv.data());
      _exit(127);
    }
    return pid;
  }

  // Waits until FILE exists and holds at least `bytes` (the run is flying), up to 60 s.
  static bool WaitForBytes(const fs::path& file, std::uintmax_t bytes) {
    for (int i = 0; i < 600; ++i) {
      std::error_code ec;
      if (fs::file_size(file, ec) >= bytes && !ec) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  // Sends sig to a run and checks what it leaves in out: exit 128 + sig, a metrics.json
  // marked interrupted naming the signal, and trajectory.csv rows at log_hz up to its time.
  void StopAndCheck(int sig, const char* name) {
    const fs::path out = dir_ / "out";
    const pid_t pid = Start({"run", Endless(), "--out", out.string()});
    ASSERT_GT(pid, 0);
    // Rows reach the disk in 64 KiB blocks while the run flies.
    ASSERT_TRUE(WaitForBytes(out / ".trajectory.csv.partial", 1 << 16)) << "the log is not streamed";
    ASSERT_EQ(kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed instead of stopping: " << status;
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);

    std::ifstream in(out / "metrics.json");
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
    ASSERT_TRUE(m.is_object()) << "no valid metrics.json";
    EXPECT_EQ(m["result"], "interrupted");
    EXPECT_NE(m["reason"].get<std::string>().find(name), std::string::npos) << m["reason"];
    const double t = m["sim_time_s"].get<double>();
    EXPECT_GT(t, 1.0);

    // One row per 1/log_hz (100 Hz) from t = 0 up to the stop, plus the header: every
    // row complete, none lost in a buffer.
    std::ifstream csv(out / "trajectory.csv");
    std::string line, last;
    long rows = -1;
    while (std::getline(csv, line)) {
      ++rows;
      last = line;
    }
    EXPECT_NEAR(rows, t * 100, 1.5);
    EXPECT_EQ(std::count(last.begin(), last.end(), ','), 27) << last;  // 24 state columns + 4 rotors - 1
    for (const auto& e : fs::directory_iterator(out)) {
      EXPECT_NE(e.path().extension(), ".partial") << "left behind: " << e.path();
    }
  }
};

TEST_F(StreamedRun, SigtermLeavesAnInterruptedRecordOfWhatWasFlown) { StopAndCheck(SIGTERM, "SIGTERM"); }

TEST_F(StreamedRun, SigintLeavesAnInterruptedRecordOfWhatWasFlown) { StopAndCheck(SIGINT, "SIGINT"); }

// Found before the first step: an endless run under a folder that cannot exist returns
// at once (the timeout turns a regression into a failure, not a hang).
TEST_F(StreamedRun, UnwritableOutputIsBadInputBeforeTheRun) {
  std::ofstream(dir_ / "file") << "x";
  const std::string scenario = Endless();
  for (const fs::path& out : {dir_ / "file" / "out", fs::path("/proc/saa_out"), dir_ / std::string(300, 'a')}) {
    const auto [code, err] = saa::testing::RunSaaSim("run " + scenario + " --out " + out.string(),
                                                     saa::testing::Capture::kStderr, "timeout 60");
    EXPECT_EQ(code, 2) << out << ": " << err;
    EXPECT_NE(err.find("--out"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    std::error_code ec;
    EXPECT_FALSE(fs::exists(out, ec)) << out;
  }
}

// The batch parent stopped by SIGTERM stops its children, which record what they flew;
// --resume then flies the interrupted run again (from the start).
TEST_F(StreamedRun, StoppedBatchLeavesInterruptedRunsThatResumeRuns) {
  const fs::path out = dir_ / "batch";
  const pid_t batch = Start({"batch", Endless(), "-j", "1", "--images", "none", "--out", out.string()});
  ASSERT_GT(batch, 0);
  ASSERT_TRUE(WaitForBytes(out / "endless" / ".trajectory.csv.partial", 1 << 16));
  ASSERT_EQ(kill(batch, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(batch, &status, 0), batch);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream in(out / "endless" / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
  ASSERT_TRUE(m.is_object());
  EXPECT_EQ(m["result"], "interrupted");
  EXPECT_TRUE(fs::exists(out / "endless" / "trajectory.csv"));

  const pid_t resumed = Start({"batch", Endless(), "-j", "1", "--images", "none", "--resume", "--out", out.string()});
  // Flown again: its old record goes and a new log grows.
  EXPECT_TRUE(WaitForBytes(out / "endless" / ".trajectory.csv.partial", 1 << 16)) << "not resumed";
  EXPECT_FALSE(fs::exists(out / "endless" / "metrics.json"));
  kill(resumed, SIGTERM);
  waitpid(resumed, &status, 0);
}

}  // namespace
