// A run's CSV logs (trajectory.csv, clearance.csv, decisions.csv), streamed to disk
// as the run goes, so a long run's memory stays flat and a stopped run keeps what it
// flew. Each file is written as DIR/.NAME.partial and renamed into place by Commit;
// metrics.json is written after, so a folder with metrics.json has complete logs.
// Without a folder the rows go nowhere (tests and `saa_sim render` read RunResult).
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

namespace saa::sim {

class CsvLog {
 public:
  // dir "": rows are dropped. Otherwise opens DIR/.NAME.partial; throws std::runtime_error
  // with the system's reason if it cannot.
  CsvLog(const std::string& dir, const std::string& name);
  ~CsvLog();  // an uncommitted partial file is removed
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  void Append(std::string_view text);
  // Flushes and renames the partial file to DIR/NAME; throws on a write error (disk full).
  void Commit();
  bool streamed() const { return !path_.empty(); }

 private:
  std::string path_, partial_;  // DIR/NAME and DIR/.NAME.partial ("" in memory)
  std::FILE* file_ = nullptr;
};

class RunLogs {
 public:
  // dir "": no logs. Otherwise creates DIR and opens the three logs: an unwritable
  // folder is found here, before the first step (InputError naming option and reason;
  // a folder it made is removed again).
  RunLogs(const std::string& dir, const std::string& option);
  void Commit();  // all three, in place

  CsvLog& trajectory() { return *trajectory_; }
  CsvLog& clearance() { return *clearance_; }
  CsvLog& decisions() { return *decisions_; }

 private:
  std::optional<CsvLog> trajectory_, clearance_, decisions_;
};

}  // namespace saa::sim
