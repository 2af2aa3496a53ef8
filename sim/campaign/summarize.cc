#include "sim/campaign/summarize.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/base/atomic_file.h"
#include "sim/campaign/campaign_run.h"
#include "sim/campaign/group_stats.h"
#include "sim/campaign/metric_registry.h"

namespace saa::sim {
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

// A derived summary column (in_metrics false) of a classified run.
nlohmann::json Derived(const CampaignRun& r, const std::string& k) {
  auto text = [&](const std::string& v) { return r.grouped ? nlohmann::json(v) : nlohmann::json(nullptr); };
  if (k == "run") return r.run;
  if (k == "repeat") return r.repeat >= 0 ? nlohmann::json(r.repeat) : nlohmann::json(nullptr);
  if (k == "config") return text(r.config);
  if (k == "saa") return text(r.saa);
  if (k == "twin") return r.twin.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.twin);
  if (k == "crash") return r.crash;
  if (k == "clearance_m") return std::isfinite(r.min_clearance_m) ? nlohmann::json(r.min_clearance_m) : nlohmann::json(nullptr);
  if (k == "near_miss") return r.crash ? nlohmann::json(nullptr) : nlohmann::json(r.near_miss);
  throw std::logic_error("summarize: no value for the derived column " + k);
}

// One summary row: the registry's summary columns of the run's metrics.json, and the
// columns derived from its classification.
nlohmann::json Row(const RunRecord& rec, const std::vector<std::string>& columns) {
  nlohmann::json row;
  for (const std::string& k : columns) {
    const MetricInfo* info = FindMetric(k);
    if (!info->in_metrics) {
      row[k] = Derived(rec.run, k);
    } else {
      row[k] = rec.metrics.contains(k) ? rec.metrics[k] : nlohmann::json(nullptr);
    }
  }
  return row;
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
  const std::vector<RunRecord> runs = ReadRuns(dir, "summarize");
  const std::vector<std::string> columns = SummaryColumns(false), timing_columns = SummaryColumns(true);
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv, timing;
  for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i];
  csv << "\n";
  for (size_t i = 0; i < timing_columns.size(); ++i) timing << (i ? "," : "") << timing_columns[i];
  timing << "\n";
  std::vector<CampaignRun> classified;
  for (const RunRecord& rec : runs) {
    const nlohmann::json row = Row(rec, columns);
    for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << Cell(row[columns[i]]);
    csv << "\n";
    timing << Cell(rec.run.run);
    for (size_t i = 1; i < timing_columns.size(); ++i) {
      const std::string& k = timing_columns[i];
      timing << "," << Cell(rec.metrics.contains(k) ? rec.metrics[k] : nlohmann::json(nullptr));
    }
    timing << "\n";
    rows.push_back(row);
    classified.push_back(rec.run);
  }
  WriteFileAtomic(dir + "/summary.json", rows.dump(2) + "\n");
  WriteFileAtomic(dir + "/summary.csv", csv.str());
  WriteFileAtomic(dir + "/timing.csv", timing.str());
  WriteCampaignStats(dir, classified);  // stats.json, stats.csv: rates, intervals and risk ratios per group
  return rows;
}

}  // namespace saa::sim
