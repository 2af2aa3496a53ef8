#include "sim/campaign/envelope.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include "sim/base/atomic_file.h"
#include "sim/base/errors.h"
#include "sim/campaign/binomial.h"
#include "sim/campaign/group_stats.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace fs = std::filesystem;
namespace {

// One --by: the key as given and its bin count.
struct BySpec {
  std::string spec;  // as given, for messages
  std::string name;  // the key or its last part
  int bins = 5;
};

BySpec ParseBy(const std::string& spec) {
  BySpec b{spec, spec};
  const size_t colon = spec.rfind(':');
  if (colon == std::string::npos) return b;
  b.name = spec.substr(0, colon);
  char* end = nullptr;
  const long n = std::strtol(spec.c_str() + colon + 1, &end, 10);
  if (!end || *end != '\0' || colon + 1 == spec.size() || n < 1 || n > 100) {
    throw InputError("stats: --by " + spec + ": expected KEY or KEY:BINS with BINS a whole number in [1, 100]");
  }
  b.bins = static_cast<int>(n);
  return b;
}

// The drawn key a --by names: itself, or the one drawn key it is the last part of.
std::string ResolveKey(const BySpec& b, const std::set<std::string>& drawn_keys, const std::string& dir) {
  std::vector<std::string> matches;
  for (const auto& k : drawn_keys) {
    if (k == b.name ||
        (k.size() > b.name.size() && k.compare(k.size() - b.name.size() - 1, b.name.size() + 1, "." + b.name) == 0)) {
      matches.push_back(k);
    }
  }
  if (matches.empty()) {
    std::string known;
    for (const auto& k : drawn_keys) known += (known.empty() ? "" : ", ") + k;
    throw InputError("stats: --by " + b.spec + ": no run in " + dir + " drew '" + b.name +
                     "' (drawn: " + (known.empty() ? "nothing" : known) + ")");
  }
  if (matches.size() > 1)
    throw InputError("stats: --by " + b.spec + ": '" + b.name + "' is ambiguous: " + matches[0] + ", " + matches[1]);
  return matches[0];
}

// What a scenario declares for a drawn key: a range or choices (vary:, encounter:, perturb:).
struct Declared {
  std::optional<std::pair<double, double>> range;
  std::vector<std::string> choices;
};
std::optional<Declared> DeclaredFor(const Scenario& sc, const std::string& key) {
  for (const VarySpec& v : sc.vary) {
    if (v.key == key) return Declared{v.param.range, v.param.choices};
  }
  auto find = [&](const std::string& prefix, const auto& params) -> std::optional<Declared> {
    if (key.rfind(prefix, 0) != 0) return std::nullopt;
    const auto it = params.find(key.substr(prefix.size()));
    if (it == params.end() || !it->second.drawn()) return std::nullopt;
    return Declared{it->second.range, it->second.choices};
  };
  if (auto d = find("encounter.", sc.encounter.params)) return d;
  return find("perturb.", sc.perturb.params);
}

std::optional<double> Number(const std::string& s) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || !end || *end != '\0' || !std::isfinite(x)) return std::nullopt;
  return x;
}

// "[lo, hi)" or, closed, "[lo, hi]", each "%.4g".
std::string Interval(double lo, double hi, bool closed) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.4g, %.4g%c", lo, hi, closed ? ']' : ')');
  return buf;
}

// One key's cells in one scenario: BINS equal bins of a range, or a cell per value.
struct Axis {
  std::vector<std::string> labels;                // in order; a value outside them is appended
  std::optional<std::pair<double, double>> range;  // numbers: [lo, hi]
  int bins = 1;
  std::string from;  // "declared" (the scenario's range or choices) or "drawn" (the values)
  std::string note;  // why the drawn values

  static Axis Bins(double lo, double hi, int bins, std::string from) {
    Axis a;
    a.range = {lo, hi};
    a.bins = hi > lo ? bins : 1;
    a.from = std::move(from);
    const double w = (hi - lo) / a.bins;
    for (int i = 0; i < a.bins; ++i) {
      const bool last = i + 1 == a.bins;
      a.labels.push_back(Interval(lo + i * w, last ? hi : lo + (i + 1) * w, last));
    }
    return a;
  }

  // The index of value's cell.
  size_t Index(const std::string& value) {
    std::string label = value;
    const std::optional<double> x = Number(value);
    if (range && x) {
      const auto [lo, hi] = *range;
      const double tol = 1e-9 * std::max(1.0, std::abs(hi - lo));
      if (*x < lo - tol || *x > hi + tol) {
        label = "outside " + Interval(lo, hi, true);
      } else {
        const double w = (hi - lo) / bins;
        return w > 0 ? std::clamp(static_cast<int>(std::floor((*x - lo) / w)), 0, bins - 1) : 0;
      }
    }
    const auto it = std::find(labels.begin(), labels.end(), label);
    if (it != labels.end()) return it - labels.begin();
    labels.push_back(label);
    return labels.size() - 1;
  }
};

// The axis from the drawn values: their extremes in BINS bins when all are numbers,
// else a cell per value (numbers in numeric order).
Axis DrawnAxis(const std::string& key, int bins, const std::vector<const CampaignRun*>& runs, std::string note) {
  std::vector<std::string> values;
  bool numeric = true;
  double lo = 0, hi = 0;
  for (const CampaignRun* r : runs) {
    const auto it = r->drawn.find(key);
    if (it == r->drawn.end()) continue;
    const std::optional<double> x = Number(it->second);
    numeric = numeric && x;
    if (x) {
      lo = values.empty() ? *x : std::min(lo, *x);
      hi = values.empty() ? *x : std::max(hi, *x);
    }
    values.push_back(it->second);
  }
  Axis a;
  if (numeric) {
    a = Axis::Bins(lo, hi, bins, "drawn");
  } else {
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    a.labels = values;
    a.from = "drawn";
  }
  a.note = std::move(note);
  return a;
}

// The scenario file a run recorded or, when it has moved (a checkout flown elsewhere),
// the file at the same path's tail below the working directory
// (/elsewhere/scenarios/campaigns/x.yaml -> scenarios/campaigns/x.yaml, then
// campaigns/x.yaml, then x.yaml); note says which when it is not the recorded one.
std::string ScenarioFile(const std::string& recorded, std::string* note) {
  std::error_code ec;
  if (fs::is_regular_file(recorded, ec)) return recorded;
  const fs::path p(recorded);
  std::vector<fs::path> parts(p.begin(), p.end());
  for (size_t i = 1; i < parts.size(); ++i) {
    fs::path tail;
    for (size_t j = i; j < parts.size(); ++j) tail /= parts[j];
    if (fs::is_regular_file(tail, ec)) {
      *note = "read from " + tail.string() + ": the recorded " + recorded + " is gone";
      return tail.string();
    }
  }
  return recorded;  // LoadScenario says it cannot be opened
}

// The axis of key in one scenario's runs, from the range or choices its file declares.
Axis ScenarioAxis(const std::string& key, int bins, const std::vector<const CampaignRun*>& runs) {
  const CampaignRun* first = nullptr;
  for (const CampaignRun* r : runs) {
    if (!first && !r->scenario_file.empty()) first = r;
  }
  if (!first) return DrawnAxis(key, bins, runs, "the runs record no scenario_file");
  std::string note;
  const std::string file = ScenarioFile(first->scenario_file, &note);
  std::optional<Declared> d;
  try {
    d = DeclaredFor(LoadScenario(file, first->sets), key);
  } catch (const std::exception& e) {
    return DrawnAxis(key, bins, runs, std::string("the scenario could not be read: ") + e.what());
  }
  if (!d) return DrawnAxis(key, bins, runs, file + " declares no range or choices for it");
  Axis a;
  if (d->range) {
    a = Axis::Bins(d->range->first, d->range->second, bins, "declared");
  } else {
    a.labels = d->choices;
    a.from = "declared";
  }
  a.note = note;
  return a;
}

nlohmann::json AxisJson(const Axis& a) {
  return {{"labels", a.labels},
          {"range", a.range ? nlohmann::json::array({a.range->first, a.range->second}) : nlohmann::json(nullptr)},
          {"from", a.from},
          {"note", a.note}};
}

void PrintAxis(const std::string& scenario, const std::string& key, const Axis& a) {
  const std::string n = std::to_string(a.labels.size());
  const std::string what = a.range ? n + " bins of the " + a.from + (a.from == "declared" ? " range " : " values ") +
                                         Interval(a.range->first, a.range->second, true)
                                   : n + (a.from == "declared" ? " declared choices" : " drawn values");
  std::printf("%s in %s: %s%s\n", key.c_str(), scenario.c_str(), what.c_str(),
              a.note.empty() ? "" : (" (" + a.note + ")").c_str());
}

using Cells = std::map<std::pair<GroupKey, std::vector<size_t>>, std::vector<const CampaignRun*>>;

using Axes = std::map<std::string, std::map<std::string, Axis>>;  // scenario -> key -> axis

void PrintCells(const std::vector<std::string>& keys, const Cells& cells, const Axes& axes) {
  std::printf("%-28s", "group");
  for (const std::string& k : keys) std::printf(" %-22s", k.c_str());
  std::printf(" %5s %5s %7s %17s %6s\n", "n", "coll", "rate", "ci95", "near");
  for (const auto& [cell, members] : cells) {
    const Counts c = Count(members);
    std::printf("%-28s", GroupName(cell.first).c_str());
    for (size_t i = 0; i < keys.size(); ++i) {
      std::printf(" %-22s", axes.at(std::get<0>(cell.first)).at(keys[i]).labels[cell.second[i]].c_str());
    }
    const stats::Interval ci = stats::Wilson(c.collisions, c.n);
    std::printf(" %5d %5d %7s %17s %6d\n", c.n, c.collisions,
                c.n ? ShortNumber(static_cast<double>(c.collisions) / c.n).c_str() : "-",
                Interval(ci.lo, ci.hi, true).c_str(), c.near_misses);
  }
}

}  // namespace

int RunStatsCommand(const StatsCommand& cmd) {
  std::vector<CampaignRun> runs = LoadCampaignRuns(cmd.dir, "stats");
  runs.erase(std::remove_if(runs.begin(), runs.end(), [](const CampaignRun& r) { return !r.grouped; }), runs.end());
  if (runs.empty()) throw InputError("stats: " + cmd.dir + " has no run folders with metrics.json");
  if (cmd.by.empty()) throw InputError("stats: give at least one --by KEY[:BINS]");
  std::set<std::string> drawn_keys;
  std::map<std::string, std::vector<const CampaignRun*>> by_scenario;
  for (const auto& r : runs) {
    for (const auto& [k, v] : r.drawn) drawn_keys.insert(k);
    by_scenario[r.scenario].push_back(&r);
  }
  std::vector<std::string> keys;
  std::vector<int> bins;
  for (const std::string& spec : cmd.by) {
    const BySpec b = ParseBy(spec);
    keys.push_back(ResolveKey(b, drawn_keys, cmd.dir));
    bins.push_back(b.bins);
  }
  // The axes of each scenario whose runs drew the keys, and each run's cell.
  Axes axes;
  Cells cells;
  for (const auto& [scenario, members] : by_scenario) {
    const bool drew = std::any_of(members.begin(), members.end(), [&](const CampaignRun* r) {
      return std::all_of(keys.begin(), keys.end(), [&](const std::string& k) { return r->drawn.count(k) > 0; });
    });
    if (!drew) continue;  // no cell of this scenario
    for (size_t i = 0; i < keys.size(); ++i) axes[scenario][keys[i]] = ScenarioAxis(keys[i], bins[i], members);
    for (const CampaignRun* r : members) {
      std::vector<size_t> index;
      for (const std::string& k : keys) {
        const auto it = r->drawn.find(k);
        if (it == r->drawn.end()) break;
        index.push_back(axes[scenario][k].Index(it->second));
      }
      if (index.size() == keys.size()) cells[{{r->scenario, r->config, r->saa}, index}].push_back(r);
    }
  }
  nlohmann::json rows = nlohmann::json::array(), bins_json = nlohmann::json::object();
  for (const auto& [scenario, by_key] : axes) {
    for (const auto& [key, axis] : by_key) {
      PrintAxis(scenario, key, axis);
      bins_json[scenario][key] = AxisJson(axis);
    }
  }
  PrintCells(keys, cells, axes);
  for (const auto& [cell, members] : cells) {
    const auto& [scenario, config, saa] = cell.first;
    nlohmann::json row = {{"scenario", scenario}, {"config", config}, {"saa", saa}};
    for (size_t i = 0; i < keys.size(); ++i) row[keys[i]] = axes[scenario][keys[i]].labels[cell.second[i]];
    const Counts c = Count(members);
    RateFields(c, &row);
    TaxonomyFields(c, saa == "on", &row);
    rows.push_back(row);
  }
  WriteFileAtomic(cmd.dir + "/stats_by.json",
                  nlohmann::json({{"by", keys}, {"cells", rows}, {"bins", bins_json}}).dump(2) + "\n");
  std::printf("stats: %zu cells -> %s/stats_by.json\n", rows.size(), cmd.dir.c_str());
  return 0;
}

}  // namespace saa::sim
