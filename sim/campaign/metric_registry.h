// Every top-level field of metrics.json, in one table: what it means, its unit,
// which way is worse and by how much a change may move that way before `regress`
// calls it a regression, whether it is a summary.csv column and the report's label
// for it, and whether it is a timing (different between identical runs). summarize,
// regress and the report (via `saa_sim registry`) all read this table;
// results/tolerances.yaml only overrides tolerances.
//
// Adding a metric: compute it, write it into metrics.json, add its row here (the
// registry test fails until both sides agree).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace saa::sim {

// Which change of a metric is bad.
enum class Worse {
  kNone,      // not judged (a description, a count for context, a record)
  kHigher,    // a rise beyond the tolerance regresses
  kLower,     // a drop beyond the tolerance regresses
  kTrue,      // false -> true regresses (e.g. collided)
  kFalse,     // true -> anything else regresses (e.g. goal_reached)
  kNotPass,   // "pass" -> anything else regresses (the run's result)
};

struct MetricInfo {
  std::string name;        // key in metrics.json
  std::string unit;        // "m", "s", "%", "" (a count, flag, fraction or text)
  std::string meaning;     // one line
  Worse worse = Worse::kNone;
  double tolerance = 0;    // allowed move the bad way, in the metric's unit, with its reason in the table
  bool summary = false;    // a summary.csv / summary.json column (a timing: a timing.csv column)
  std::string label;       // the report's summary-table title ("" = not shown)
  bool timing = false;     // wall-clock: timing.csv, reported by regress as info, never judged
  bool in_metrics = true;  // false: a summary column that is not a metrics.json key (run, repeat, the campaign's)
  std::optional<double> fallback;   // the value a run that does not record it used (near_miss_m)
  std::vector<std::string> values;  // the values it takes, or an object's keys, in the order to show them
};

// The table, in summary.csv's column order for the summary columns.
const std::vector<MetricInfo>& MetricRegistry();
const MetricInfo* FindMetric(const std::string& name);

// The judged metrics' tolerances, with results/tolerances.yaml's overrides applied
// (path "" = none). Throws InputError for a key that is not a judged metric.
std::map<std::string, double> Tolerances(const std::string& overrides_path);

// The registry as JSON (an array of objects, "default" and "values" where known), for
// the report, which copies none of it.
nlohmann::json MetricRegistryJson();

}  // namespace saa::sim
