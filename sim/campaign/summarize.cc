#include "sim/campaign/summarize.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/base/atomic_file.h"
#include "sim/base/errors.h"
#include "sim/campaign/group_stats.h"
#include "sim/campaign/metric_registry.h"
#include "sim/campaign/metrics_schema.h"

namespace saa::sim {
namespace fs = std::filesystem;
namespace {

// Columns of summary.csv: the registry's summary metrics (missing ones stay empty).
// Only fields that are the same whenever and wherever the run flew, so two summaries
// of the same runs are byte-identical; the wall-clock fields go to timing.csv.
std::vector<std::string> SummaryColumns(bool timing) {
  std::vector<std::string> cols;
  if (timing) cols.push_back("run");
  for (const MetricInfo& m : MetricRegistry()) {
    if (m.summary && m.timing == timing) cols.push_back(m.name);
  }
  return cols;
}

// Splits a command line into words as a POSIX shell does for plain characters,
// '...', "..." and backslash escapes (no expansions). Throws on an open quote.
std::vector<std::string> ShellSplit(const std::string& line, const std::string& where) {
  std::vector<std::string> words;
  std::string w;
  bool in_word = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t') {
      if (in_word) words.push_back(w);
      w.clear();
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\\' && i + 1 < line.size()) {
      w += line[++i];
    } else if (c == '\'') {
      const size_t end = line.find('\'', i + 1);
      if (end == std::string::npos) throw InputError(where + ": unterminated ' quote");
      w += line.substr(i + 1, end - i - 1);
      i = end;
    } else if (c == '"') {
      for (++i; i < line.size() && line[i] != '"'; ++i) {
        if (line[i] == '\\' && i + 1 < line.size()) ++i;
        w += line[i];
      }
      if (i >= line.size()) throw InputError(where + ": unterminated \" quote");
    } else {
      w += c;
    }
  }
  if (in_word) words.push_back(w);
  return words;
}

// The run folders named by a manifest (one `saa_sim run ... --out DIR/<run> ...`
// per line): the last component of each --out, so the folder may have moved.
std::vector<std::string> ManifestRuns(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> runs;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const std::string where = file.string() + " line " + std::to_string(n);
    const std::vector<std::string> words = ShellSplit(line, where);
    std::string out;
    for (size_t i = 0; i < words.size(); ++i) {
      if (words[i] == "--out" && i + 1 < words.size()) out = words[i + 1];
      if (words[i].rfind("--out=", 0) == 0) out = words[i].substr(6);
    }
    fs::path p = fs::path(out).lexically_normal();
    if (!p.empty() && p.filename().empty()) p = p.parent_path();  // a trailing '/'
    const std::string run = p.filename().string();
    if (run.empty() || run == "." || run == "..") throw InputError(where + ": no --out <folder>/<run> in the command");
    runs.push_back(run);
  }
  return runs;
}

std::string Cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
  }
  return v.dump();
}

}  // namespace

nlohmann::json Summarize(const std::string& dir) {
  if (std::error_code ec; !fs::is_directory(dir, ec)) throw InputError("summarize: " + dir + " is not a folder");
  // Runs: folders holding metrics.json or log.txt (batch and slurm-batch write log.txt
  // as a run starts), and every run the manifest names. A set: sorted by name.
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && (fs::is_regular_file(e.path() / "metrics.json") || fs::is_regular_file(e.path() / "log.txt"))) {
      names.insert(e.path().filename().string());
    }
  }
  const fs::path manifest = fs::path(dir) / "manifest.txt";
  if (fs::is_regular_file(manifest)) {
    for (const auto& run : ManifestRuns(manifest)) names.insert(run);
  }
  const std::vector<std::string> columns = SummaryColumns(false), timing_columns = SummaryColumns(true);
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv, timing;
  for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i];
  csv << "\n";
  for (size_t i = 0; i < timing_columns.size(); ++i) timing << (i ? "," : "") << timing_columns[i];
  timing << "\n";
  for (const auto& name : names) {
    const fs::path r = fs::path(dir) / name;
    nlohmann::json m;
    if (!fs::is_regular_file(r / "metrics.json")) {
      // Killed (by a batch timeout, a scheduler, a lost node) or never started: a
      // crash, so the summary never counts fewer runs than were planned.
      m = {{"result", "crash"},
           {"reason", !fs::is_directory(r)                  ? "missing: the run never started (no run folder)"
                      : fs::is_regular_file(r / "log.txt") ? "no metrics.json: killed or not finished (see log.txt)"
                                                            : "no metrics.json: killed or not finished"}};
    } else {
      try {
        std::ifstream in(r / "metrics.json");
        m = nlohmann::json::parse(in);
      } catch (const std::exception& e) {
        m = {{"result", "crash"}, {"reason", std::string("unreadable metrics.json: ") + e.what()}};
      }
      if (const std::string bad = CheckRunMetrics(m); !bad.empty()) m = {{"result", "crash"}, {"reason", "malformed metrics.json: " + bad}};
    }
    nlohmann::json row;
    row["run"] = name;
    for (const std::string& k : columns) {
      if (k != "run") row[k] = m.contains(k) ? m[k] : nlohmann::json(nullptr);
    }
    if (m.contains("batch")) {
      row["repeat"] = m["batch"]["repeat"];
    }
    for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << Cell(row[columns[i]]);
    csv << "\n";
    timing << Cell(name);
    for (size_t i = 1; i < timing_columns.size(); ++i) {
      timing << "," << Cell(m.contains(timing_columns[i]) ? m[timing_columns[i]] : nlohmann::json(nullptr));
    }
    timing << "\n";
    rows.push_back(row);
  }
  WriteFileAtomic(dir + "/summary.json", rows.dump(2) + "\n");
  WriteFileAtomic(dir + "/summary.csv", csv.str());
  WriteFileAtomic(dir + "/timing.csv", timing.str());
  WriteCampaignStats(dir);  // stats.json, stats.csv: rates, intervals and risk ratios per group
  return rows;
}

}  // namespace saa::sim
