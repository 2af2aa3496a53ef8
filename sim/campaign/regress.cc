#include "sim/campaign/regress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "sim/campaign/group_stats.h"
#include "sim/base/errors.h"
#include "sim/base/atomic_file.h"
#include "sim/campaign/junit.h"
#include "sim/campaign/metric_registry.h"
#include "sim/campaign/metrics_schema.h"

namespace saa::sim {
namespace fs = std::filesystem;
namespace {

// Run folder name -> metrics.json of every run in dir.
std::map<std::string, nlohmann::json> Runs(const std::string& dir) {
  if (std::error_code ec; !fs::is_directory(dir, ec)) throw InputError("regress: " + dir + " is not a folder");
  std::map<std::string, nlohmann::json> runs;
  for (const auto& e : fs::directory_iterator(dir)) {
    const fs::path m = e.path() / "metrics.json";
    if (!e.is_directory() || !fs::is_regular_file(m)) continue;
    std::ifstream in(m);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) throw InputError("regress: " + m.string() + ": not valid JSON");
    RequireRunMetrics(j, "regress: " + m.string());  // a list, or a field of the wrong type, is bad input
    runs[e.path().filename().string()] = j;
  }
  if (runs.empty()) throw InputError("regress: " + dir + " has no run folders with metrics.json");
  return runs;
}

std::string Num(const nlohmann::json& v) {
  if (v.is_null()) return "-";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return v.get<std::string>();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
  return buf;
}

}  // namespace

int RunRegressCommand(const RegressCommand& cmd) {
  // The judged metrics and their tolerances come from the registry (sim/campaign/metric_registry.h);
  // the tolerances file only overrides.
  const std::map<std::string, double> tolerances = Tolerances(cmd.tolerances);
  const auto base = Runs(cmd.baseline);
  const auto cur = Runs(cmd.current);
  nlohmann::json report = {{"baseline", cmd.baseline}, {"current", cmd.current}, {"rows", nlohmann::json::array()}};
  int regressions = 0;
  // Campaign groups (>= 20 runs, stats.json on both sides) are judged by their statistics; run changes are info.
  const std::set<std::string> campaign = CampaignGroupRuns(cmd.baseline, cmd.current);
  auto row = [&](const std::string& run, const std::string& metric, const nlohmann::json& b, const nlohmann::json& c,
                 const std::string& rule_verdict) {
    const std::string verdict = rule_verdict == "REGRESSION" && metric != "(run)" && campaign.count(run) ? "info" : rule_verdict;
    std::string delta = "-";
    if (b.is_number() && c.is_number()) delta = Num(c.get<double>() - b.get<double>());
    std::printf("%-24s %-24s %10s %10s %10s  %s\n", run.c_str(), metric.c_str(), Num(b).c_str(), Num(c).c_str(),
                delta.c_str(), verdict.c_str());
    report["rows"].push_back({{"run", run}, {"metric", metric}, {"baseline", b}, {"current", c}, {"verdict", verdict}});
    if (verdict == "REGRESSION") ++regressions;
  };
  std::printf("%-24s %-24s %10s %10s %10s  %s\n", "run", "metric", "baseline", "current", "delta", "verdict");
  for (const auto& [run, b] : base) {
    const auto it = cur.find(run);
    if (it == cur.end()) {
      row(run, "(run)", "present", "missing", "REGRESSION");
      continue;
    }
    const nlohmann::json& c = it->second;
    auto get = [](const nlohmann::json& j, const std::string& k) { return j.contains(k) ? j[k] : nlohmann::json(nullptr); };
    for (const MetricInfo& m : MetricRegistry()) {
      const nlohmann::json bv = get(b, m.name), cv = get(c, m.name);
      bool bad = false;
      switch (m.worse) {
        case Worse::kNone:
          if (m.timing && m.summary) row(run, m.name, bv, cv, "info");
          continue;
        case Worse::kNotPass: bad = bv == "pass" && cv != "pass"; break;
        case Worse::kTrue: bad = bv == false && cv == true; break;
        case Worse::kFalse: bad = bv == true && cv != true; break;
        case Worse::kHigher:
        case Worse::kLower: {
          if (bv.is_null() && cv.is_null()) continue;
          const double sign = m.worse == Worse::kHigher ? 1 : -1;
          if (bv.is_number() && cv.is_number()) {
            bad = sign * (cv.get<double>() - bv.get<double>()) > tolerances.at(m.name) + 1e-12;
          } else {
            bad = bv.is_number() && !cv.is_number();  // the metric disappeared
          }
          break;
        }
      }
      row(run, m.name, bv, cv, bad ? "REGRESSION" : "ok");
    }
  }
  for (const auto& [run, c] : cur) {
    if (!base.count(run)) row(run, "(run)", "missing", "present", "new");
  }
  // Campaign groups, when both sides have stats.json; clearance_p5 moves as min_clearance_m may.
  regressions += CompareCampaignStats(cmd.baseline, cmd.current, tolerances.at("min_clearance_m"), &report);
  // Provenance of both sides, so machine differences can be told from code changes.
  auto provenance = [](const std::map<std::string, nlohmann::json>& runs) {
    return runs.begin()->second.contains("provenance") ? runs.begin()->second["provenance"] : nlohmann::json(nullptr);
  };
  report["provenance"] = {{"baseline", provenance(base)}, {"current", provenance(cur)}};
  std::printf("baseline provenance: %s\ncurrent provenance:  %s\n", provenance(base).dump().c_str(),
              provenance(cur).dump().c_str());
  report["regressions"] = regressions;
  WriteFileAtomic(cmd.current + "/regress.json", report.dump(2) + "\n");
  if (!cmd.junit.empty()) WriteJUnit(cmd.junit, "saa_sim regress " + cmd.current, RegressJUnitCases(report));
  std::printf("regress: %d regression%s\n", regressions, regressions == 1 ? "" : "s");
  return regressions ? 1 : 0;
}

}  // namespace saa::sim
