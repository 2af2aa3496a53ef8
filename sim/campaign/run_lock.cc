#include "sim/campaign/run_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/base/atomic_file.h"

namespace saa::sim {
namespace {

std::string LockPath(const std::string& dir) { return dir + "/lock.json"; }

std::string HostName() {
  char buf[256] = "";
  if (gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

// Field 22 of /proc/PID/stat: the process's start time in clock ticks since boot,
// which tells a live process from a later one that reuses its pid. -1 if unknown.
long long ProcStart(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const size_t close = stat.rfind(')');  // the command name may hold spaces and ')'
  if (close == std::string::npos) return -1;
  std::istringstream fields(stat.substr(close + 2));
  std::string f;
  for (int i = 3; i <= 22 && fields >> f; ++i) {
    if (i == 22) {
      try {
        return std::stoll(f);
      } catch (const std::exception&) {
        return -1;
      }
    }
  }
  return -1;
}

std::string Contents(pid_t pid) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const nlohmann::json lock = {{"pid", pid}, {"host", HostName()}, {"start", stamp},
                               {"proc_start", ProcStart(pid)}, {"batch_pid", getpid()}};
  return lock.dump() + "\n";
}

}  // namespace

bool AcquireRunLock(const std::string& dir, pid_t pid) {
  const int fd = open(LockPath(dir).c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return false;
  const std::string text = Contents(pid);
  const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  close(fd);
  return ok;
}

void UpdateRunLock(const std::string& dir, pid_t pid) { WriteFileAtomic(LockPath(dir), Contents(pid)); }

void ReleaseRunLock(const std::string& dir) {
  std::error_code ec;
  std::filesystem::remove(LockPath(dir), ec);
}

std::string LiveRunLockHolder(const std::string& dir) {
  std::ifstream in(LockPath(dir));
  if (!in) return "";
  const nlohmann::json lock = nlohmann::json::parse(in, nullptr, false);
  if (!lock.is_object() || !lock.contains("pid") || !lock["pid"].is_number_integer()) return "";  // unreadable: stale
  const pid_t pid = lock["pid"].get<pid_t>();
  const std::string host = lock.contains("host") && lock["host"].is_string() ? lock["host"].get<std::string>() : "?";
  const std::string since = lock.contains("start") && lock["start"].is_string() ? lock["start"].get<std::string>() : "?";
  const std::string holder = "pid " + std::to_string(pid) + " on " + host + " since " + since;
  if (host != HostName()) return holder + " (another host: remove " + LockPath(dir) + " if it is gone)";
  if (pid <= 0 || (kill(pid, 0) != 0 && errno != EPERM)) return "";
  const long long recorded = lock.contains("proc_start") && lock["proc_start"].is_number_integer()
                                 ? lock["proc_start"].get<long long>()
                                 : -1;
  if (recorded >= 0 && ProcStart(pid) != recorded) return "";  // the pid was reused
  return holder;
}

}  // namespace saa::sim
