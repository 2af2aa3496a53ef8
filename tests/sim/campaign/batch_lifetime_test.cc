// A batch that survives its own death: its children die with it, a run folder holds
// a lock naming the live process, `--resume` never starts a run whose process still
// lives (and takes over a stale lock), re-runs interrupted runs, and with
// `--retry crash` re-runs crashed ones.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/sim/temp_dir.h"

namespace {

namespace fs = std::filesystem;
const std::string kSrc = SAA_SOURCE_DIR;
const std::string kSim = std::string(SAA_BINARY_DIR) + "/bin/saa_sim";

struct Outcome {
  int code;
  std::string err;
};

Outcome Exec(const std::string& args) {
  FILE* p = popen((kSim + " " + args + " 2>&1 >/dev/null").c_str(), "r");
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string Host() {
  char buf[256] = "";
  gethostname(buf, sizeof buf - 1);
  return buf;
}

// Field 22 of /proc/PID/stat, as the lock records it.
long long ProcStart(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));
  std::string f;
  for (int i = 3; i <= 22; ++i) fields >> f;
  return std::stoll(f);
}

class BatchLifetime : public saa::testing::TempDirTest {
 protected:
  std::string Scenario(const std::string& name, const std::string& extra) {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << "name: " << name << "\nworld: " << kSrc << "/models/worlds/empty.xml\nvehicle: " << kSrc
                     << "/models/m100.yaml\nstart: {position: [0, 0, 2]}\nseed: 5\n" << extra;
    return p.string();
  }
  void Lock(const fs::path& run, pid_t pid, long long proc_start) {
    fs::create_directories(run);
    std::ofstream(run / "lock.json") << nlohmann::json{{"pid", pid}, {"host", Host()}, {"start", "2026-01-01T00:00:00Z"},
                                                       {"proc_start", proc_start}}
                                            .dump();
    std::ofstream(run / "log.txt") << "";
  }
};

// Kill -9 the batch parent: its running child gets SIGTERM from the kernel instead of
// flying on as an orphan. The test is the children's subreaper, so it sees them end.
TEST_F(BatchLifetime, ChildrenDieWithTheBatch) {
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  const std::string s = Scenario("long", "duration_s: 600\n");
  const fs::path out = dir_ / "out";
  const pid_t batch = fork();
  ASSERT_GE(batch, 0);
  if (batch == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(kSim.c_str(), kSim.c_str(), "batch", s.c_str(), "-j", "1", "--images", "none", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // The lock names the child once it is forked.
  pid_t child = 0;
  for (int i = 0; i < 600 && child <= 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::ifstream in(out / "long" / "lock.json");
    const nlohmann::json lock = nlohmann::json::parse(in, nullptr, false);
    if (lock.is_object() && lock["pid"].get<pid_t>() != batch) {
      child = lock["pid"].get<pid_t>();
      EXPECT_EQ(lock["host"], Host());
      EXPECT_EQ(lock["batch_pid"].get<pid_t>(), batch);
      EXPECT_TRUE(lock["start"].is_string());
    }
  }
  ASSERT_GT(child, 0) << "no child in the lock";
  ASSERT_EQ(kill(batch, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(batch, &status, 0), batch);
  // Reparented to us; it must end on its own (killed by its death signal).
  bool ended = false;
  for (int i = 0; i < 300 && !ended; ++i) {
    ended = waitpid(child, &status, WNOHANG) == child;
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!ended) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
  }
  EXPECT_TRUE(ended) << "the run outlived its batch";
  // Killed by SIGTERM, or stopped on it and exited (a run that records an interruption).
  EXPECT_TRUE((WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) || WIFEXITED(status)) << status;
}

// A run folder whose lock names a live process here (this test) is not started again;
// a lock whose process is gone is stale and the run is flown.
TEST_F(BatchLifetime, ResumeNeverStartsALiveRun) {
  const std::string a = Scenario("alive", "duration_s: 0.1\n");
  const std::string b = Scenario("stale", "duration_s: 0.1\n");
  const fs::path out = dir_ / "out";
  Lock(out / "alive", getpid(), ProcStart(getpid()));
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  waitpid(gone, nullptr, 0);
  Lock(out / "stale", gone, 12345);
  // A live pid with another start time is a reused pid: stale too.
  const std::string c = Scenario("reused", "duration_s: 0.1\n");
  Lock(out / "reused", getpid(), ProcStart(getpid()) + 1);
  const Outcome o = Exec("batch " + a + " " + b + " " + c + " --resume --images none --out " + out.string());
  EXPECT_EQ(o.code, 1) << o.err;  // the live run has no result yet
  EXPECT_NE(o.err.find("alive: skipped (still running: pid " + std::to_string(getpid())), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out / "alive" / "metrics.json"));
  EXPECT_TRUE(fs::exists(out / "alive" / "lock.json"));
  for (const char* run : {"stale", "reused"}) {
    EXPECT_TRUE(fs::exists(out / run / "metrics.json")) << run;
    EXPECT_FALSE(fs::exists(out / run / "lock.json")) << run << ": the lock outlived the run";
  }
}

// --resume keeps complete runs, re-runs interrupted ones, and with --retry crash
// re-runs crashed ones too. A marker file shows whether a run folder was redone.
TEST_F(BatchLifetime, ResumeRetriesInterruptedAndOnRequestCrashedRuns) {
  const std::string ok = Scenario("ok", "duration_s: 0.1\n");
  const std::string bad = Scenario("diverges", "duration_s: 0.5\nworld_radius_m: 1.5\n");
  const fs::path out = dir_ / "out";
  const std::string cmd = "batch " + ok + " " + bad + " --images none --out " + out.string();
  ASSERT_EQ(Exec(cmd).code, 1);
  auto mark = [&](const char* run) { std::ofstream(out / run / "marker") << "x"; };
  auto redone = [&](const char* run) { return !fs::exists(out / run / "marker"); };
  mark("ok");
  mark("diverges");
  EXPECT_EQ(Exec(cmd + " --resume").code, 1);
  EXPECT_FALSE(redone("ok"));
  EXPECT_FALSE(redone("diverges"));
  EXPECT_EQ(Exec(cmd + " --resume --retry crash").code, 1);
  EXPECT_FALSE(redone("ok"));
  EXPECT_TRUE(redone("diverges"));
  {
    std::ifstream in(out / "diverges" / "metrics.json");
    EXPECT_EQ(nlohmann::json::parse(in)["result"], "crash");
  }
  // An interrupted run is no result: --resume flies it again.
  std::ofstream(out / "ok" / "metrics.json") << R"({"scenario": "ok", "result": "interrupted", "reason": "SIGTERM"})";
  mark("ok");
  EXPECT_EQ(Exec(cmd + " --resume").code, 1);
  EXPECT_TRUE(redone("ok"));
  std::ifstream in(out / "ok" / "metrics.json");
  EXPECT_EQ(nlohmann::json::parse(in)["result"], "pass");
  // --retry needs --resume.
  EXPECT_EQ(Exec(cmd + " --retry crash").code, 2);
}

}  // namespace
