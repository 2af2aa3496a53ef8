#include "sim/campaign/group_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include "sim/base/errors.h"
#include "sim/base/atomic_file.h"
#include "sim/campaign/metrics_schema.h"
#include "sim/campaign/binomial.h"

namespace saa::sim {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFailureClasses[] = {"unobservable", "undetected", "late", "avoidance"};

using GroupKey = std::tuple<std::string, std::string, std::string>;  // scenario, config, saa
using Groups = std::map<GroupKey, std::vector<const CampaignRun*>>;

Groups Group(const std::vector<CampaignRun>& runs) {
  Groups g;
  for (const auto& r : runs) g[{r.scenario, r.config, r.saa}].push_back(&r);
  return g;
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json Pair(const stats::Interval& i) { return nlohmann::json::array({i.lo, i.hi}); }

// Counts of one set of runs (crashes apart).
struct Counts {
  int n = 0, crashes = 0, collisions = 0, near_misses = 0, goals = 0, observable = 0;
  std::map<std::string, int> classes;  // failure_class -> runs
  std::vector<double> clearance;  // [m], finite ones
};

Counts Count(const std::vector<const CampaignRun*>& runs) {
  Counts c;
  for (const CampaignRun* r : runs) {
    if (r->crash) {
      ++c.crashes;
      continue;
    }
    ++c.n;
    c.collisions += r->collided;
    c.near_misses += r->near_miss;
    c.goals += r->goal_reached;
    c.observable += r->observable;
    if (!r->failure_class.empty()) ++c.classes[r->failure_class];
    if (std::isfinite(r->min_clearance_m)) c.clearance.push_back(r->min_clearance_m);
  }
  return c;
}

// The rate fields of counts: n, collisions, rates and their Wilson intervals.
void RateFields(const Counts& c, nlohmann::json* g) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  (*g)["n"] = c.n;
  (*g)["crashes"] = c.crashes;
  (*g)["collisions"] = c.collisions;
  (*g)["collision_rate"] = Num(c.n ? static_cast<double>(c.collisions) / c.n : nan);
  (*g)["collision_ci95"] = c.n ? Pair(stats::Wilson(c.collisions, c.n)) : nlohmann::json(nullptr);
  (*g)["near_misses"] = c.near_misses;
  (*g)["near_miss_rate"] = Num(c.n ? static_cast<double>(c.near_misses) / c.n : nan);
  (*g)["near_miss_ci95"] = c.n ? Pair(stats::Wilson(c.near_misses, c.n)) : nlohmann::json(nullptr);
}

// The failure taxonomy of SAA-on runs (null for SAA-off ones): how many were
// observable, and what their collisions and near misses failed at first.
void TaxonomyFields(const Counts& c, bool saa_on, nlohmann::json* g) {
  (*g)["observable"] = nullptr;
  (*g)["observable_rate"] = nullptr;
  (*g)["taxonomy"] = nullptr;
  if (!saa_on) return;
  (*g)["observable"] = c.observable;
  (*g)["observable_rate"] =
      Num(c.n ? static_cast<double>(c.observable) / c.n : std::numeric_limits<double>::quiet_NaN());
  nlohmann::json& t = (*g)["taxonomy"];
  for (const char* k : kFailureClasses) t[k] = c.classes.count(k) ? c.classes.at(k) : 0;
}

std::string Cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string())
    return v.get<std::string>().find_first_of(",\"\n") == std::string::npos ? v.get<std::string>()
                                                                            : "\"" + v.get<std::string>() + "\"";
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  return v.dump();
}

std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string GroupName(const GroupKey& k) {
  return std::get<0>(k) + (std::get<1>(k).empty() ? "" : "/" + std::get<1>(k)) + " saa " + std::get<2>(k);
}

bool HasStats(const std::string& dir) { return fs::is_regular_file(fs::path(dir) / "stats.json"); }

}  // namespace

std::vector<CampaignRun> LoadCampaignRuns(const std::string& dir) {
  std::vector<CampaignRun> runs;
  if (!fs::is_directory(dir)) throw InputError("stats: " + dir + " is not a folder");
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::is_regular_file(e.path() / "metrics.json")) folders.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  for (const auto& f : folders) {
    std::ifstream in(f / "metrics.json");
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
    if (!m.is_object()) continue;
    CampaignRun r;
    r.run = f.filename().string();
    if (!CheckRunMetrics(m).empty()) {  // malformed: a crash, as its summary row says
      r.saa = "on";
      r.crash = true;
      r.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
      runs.push_back(r);
      continue;
    }
    r.scenario = m.value("scenario", std::string());
    const nlohmann::json batch = m.value("batch", nlohmann::json::object());
    r.config = batch.is_object() && batch.contains("config") && batch["config"].is_string()
                   ? batch["config"].get<std::string>()
                   : "";
    const bool twin = batch.is_object() && batch.value("twin", false);
    r.saa = m.contains("saa_enabled") && m["saa_enabled"].is_boolean() ? (m["saa_enabled"].get<bool>() ? "on" : "off")
                                                                       : (twin ? "off" : "on");
    const std::string result = m.value("result", std::string());
    r.crash = result == "crash" || result == "interrupted";  // no result: counted apart, like a crash
    r.collided = m.value("collided", false) == true;
    const double near_m =
        m.contains("near_miss_m") && m["near_miss_m"].is_number() ? m["near_miss_m"].get<double>() : 0.5;
    r.min_clearance_m = r.collided ? 0.0
                        : m.contains("min_clearance_m") && m["min_clearance_m"].is_number()
                            ? std::max(0.0, m["min_clearance_m"].get<double>())
                            : std::numeric_limits<double>::quiet_NaN();
    r.near_miss = r.collided || (std::isfinite(r.min_clearance_m) && r.min_clearance_m < near_m);
    r.goal_reached = m.value("goal_reached", false) == true;
    r.observable = m.value("observable", false) == true;
    r.failure_class = m.contains("failure_class") && m["failure_class"].is_string()
                          ? m["failure_class"].get<std::string>()
                          : "";
    r.draw = m.contains("seed") ? m["seed"].dump() : "";
    if (batch.is_object() && batch.contains("drawn") && batch["drawn"].is_array()) {
      for (const auto& d : batch["drawn"]) {
        if (!d.is_string()) continue;
        const std::string s = d.get<std::string>();
        const size_t eq = s.find('=');
        if (eq == std::string::npos) continue;
        r.drawn[s.substr(0, eq)] = s.substr(eq + 1);
        r.draw += "|" + s;
      }
    }
    runs.push_back(r);
  }
  return runs;
}

nlohmann::json CampaignGroups(const std::vector<CampaignRun>& runs) {
  const Groups groups = Group(runs);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, members] : groups) {
    const auto& [scenario, config, saa] = key;
    const Counts c = Count(members);
    nlohmann::json g = {{"scenario", scenario}, {"config", config}, {"saa", saa}};
    RateFields(c, &g);
    g["clearance_p5"] = Num(stats::Percentile(c.clearance, 5));
    g["clearance_p50"] = Num(stats::Percentile(c.clearance, 50));
    g["goal_rate"] = Num(c.n ? static_cast<double>(c.goals) / c.n : std::numeric_limits<double>::quiet_NaN());
    g["risk_ratio"] = nullptr;
    g["risk_ratio_ci95"] = nullptr;
    TaxonomyFields(c, saa == "on", &g);
    const auto twins = groups.find({scenario, config, "off"});
    if (saa == "on" && twins != groups.end()) {
      const Counts t = Count(twins->second);
      g["twins_n"] = t.n;
      if (c.n > 0 && t.n > 0) {
        const stats::RiskRatio rr = stats::KatzRiskRatio(c.collisions, c.n, t.collisions, t.n);
        g["risk_ratio"] = Num(rr.point);
        g["risk_ratio_ci95"] = Pair(rr.ci);
      }
    }
    out.push_back(g);
  }
  return out;
}

void WriteCampaignStats(const std::string& dir) {
  const nlohmann::json groups = CampaignGroups(LoadCampaignRuns(dir));
  static const char* const kCols[] = {"scenario",
                                      "config",
                                      "saa",
                                      "n",
                                      "crashes",
                                      "collisions",
                                      "collision_rate",
                                      "collision_ci95_lo",
                                      "collision_ci95_hi",
                                      "near_misses",
                                      "near_miss_rate",
                                      "near_miss_ci95_lo",
                                      "near_miss_ci95_hi",
                                      "clearance_p5",
                                      "clearance_p50",
                                      "goal_rate",
                                      "risk_ratio",
                                      "risk_ratio_ci95_lo",
                                      "risk_ratio_ci95_hi",
                                      "observable",
                                      "observable_rate",
                                      "taxonomy.unobservable",
                                      "taxonomy.undetected",
                                      "taxonomy.late",
                                      "taxonomy.avoidance"};
  std::ostringstream csv;
  for (size_t i = 0; i < std::size(kCols); ++i) csv << (i ? "," : "") << kCols[i];
  csv << "\n";
  for (const auto& g : groups) {
    for (size_t i = 0; i < std::size(kCols); ++i) {
      std::string k = kCols[i];
      nlohmann::json v;
      for (const char* suffix : {"_lo", "_hi"}) {
        const std::string s = suffix;
        if (k.size() > s.size() && k.compare(k.size() - s.size(), s.size(), s) == 0) {
          const nlohmann::json& pair = g[k.substr(0, k.size() - s.size())];
          v = pair.is_array() ? pair[s == "_lo" ? 0 : 1] : nlohmann::json(nullptr);
          k.clear();
        }
      }
      const size_t dot = k.find('.');
      if (dot != std::string::npos) {  // a count inside an object (taxonomy.late)
        const nlohmann::json& o = g[k.substr(0, dot)];
        v = o.is_object() && o.contains(k.substr(dot + 1)) ? o[k.substr(dot + 1)] : nlohmann::json(nullptr);
        k.clear();
      }
      if (!k.empty()) v = g.contains(k) ? g[k] : nlohmann::json(nullptr);
      csv << (i ? "," : "") << Cell(v);
    }
    csv << "\n";
  }
  WriteFileAtomic(dir + "/stats.json", nlohmann::json({{"groups", groups}}).dump(2) + "\n");
  WriteFileAtomic(dir + "/stats.csv", csv.str());
}

int RunStatsCommand(const StatsCommand& cmd) {
  const std::vector<CampaignRun> runs = LoadCampaignRuns(cmd.dir);
  if (runs.empty()) throw InputError("stats: " + cmd.dir + " has no run folders with metrics.json");
  if (cmd.by.empty()) throw InputError("stats: give at least one --by KEY[:BINS]");
  std::set<std::string> drawn_keys;
  for (const auto& r : runs) {
    for (const auto& [k, v] : r.drawn) drawn_keys.insert(k);
  }
  struct By {
    std::string key;  // as drawn
    int bins = 5;
    bool numeric = true;
    double lo = 0, hi = 0;
  };
  std::vector<By> bys;
  for (const auto& spec : cmd.by) {
    By b;
    std::string name = spec;
    const size_t colon = spec.rfind(':');
    if (colon != std::string::npos) {
      name = spec.substr(0, colon);
      char* end = nullptr;
      const long n = std::strtol(spec.c_str() + colon + 1, &end, 10);
      if (!end || *end != '\0' || colon + 1 == spec.size() || n < 1 || n > 100) {
        throw InputError("stats: --by " + spec + ": expected KEY or KEY:BINS with BINS a whole number in [1, 100]");
      }
      b.bins = static_cast<int>(n);
    }
    std::vector<std::string> matches;
    for (const auto& k : drawn_keys) {
      if (k == name ||
          (k.size() > name.size() && k.compare(k.size() - name.size() - 1, name.size() + 1, "." + name) == 0)) {
        matches.push_back(k);
      }
    }
    if (matches.empty()) {
      std::string known;
      for (const auto& k : drawn_keys) known += (known.empty() ? "" : ", ") + k;
      throw InputError("stats: --by " + spec + ": no run in " + cmd.dir + " drew '" + name +
                       "' (drawn: " + (known.empty() ? "nothing" : known) + ")");
    }
    if (matches.size() > 1)
      throw InputError("stats: --by " + spec + ": '" + name + "' is ambiguous: " + matches[0] + ", " + matches[1]);
    b.key = matches[0];
    bool first = true;
    for (const auto& r : runs) {
      const auto it = r.drawn.find(b.key);
      if (it == r.drawn.end()) continue;
      char* end = nullptr;
      const double x = std::strtod(it->second.c_str(), &end);
      if (!end || *end != '\0' || !std::isfinite(x)) {
        b.numeric = false;
        continue;
      }
      b.lo = first ? x : std::min(b.lo, x);
      b.hi = first ? x : std::max(b.hi, x);
      first = false;
    }
    bys.push_back(b);
  }
  // Each run's cell: its group and one label per key.
  auto label = [](const By& b, const std::string& value) {
    if (!b.numeric) return value;
    const double x = std::strtod(value.c_str(), nullptr);
    const double w = (b.hi - b.lo) / b.bins;
    const int i = w > 0 ? std::min(b.bins - 1, static_cast<int>(std::floor((x - b.lo) / w))) : 0;
    const double lo = b.lo + i * w, hi = w > 0 ? lo + w : b.hi;
    return "[" + Short(lo) + ", " + Short(hi) + (i == b.bins - 1 ? "]" : ")");
  };
  std::map<std::pair<GroupKey, std::vector<std::string>>, std::vector<const CampaignRun*>> cells;
  for (const auto& r : runs) {
    std::vector<std::string> labels;
    for (const By& b : bys) {
      const auto it = r.drawn.find(b.key);
      if (it == r.drawn.end()) break;
      labels.push_back(label(b, it->second));
    }
    if (labels.size() != bys.size()) continue;  // a run that did not draw every key
    cells[{{r.scenario, r.config, r.saa}, labels}].push_back(&r);
  }
  nlohmann::json keys = nlohmann::json::array(), rows = nlohmann::json::array();
  for (const By& b : bys) keys.push_back(b.key);
  std::printf("%-28s", "group");
  for (const By& b : bys) std::printf(" %-22s", b.key.c_str());
  std::printf(" %5s %5s %7s %17s %6s\n", "n", "coll", "rate", "ci95", "near");
  for (const auto& [cell, members] : cells) {
    const Counts c = Count(members);
    nlohmann::json row = {
        {"scenario", std::get<0>(cell.first)}, {"config", std::get<1>(cell.first)}, {"saa", std::get<2>(cell.first)}};
    for (size_t i = 0; i < bys.size(); ++i) row[bys[i].key] = cell.second[i];
    RateFields(c, &row);
    TaxonomyFields(c, std::get<2>(cell.first) == "on", &row);
    rows.push_back(row);
    std::printf("%-28s", GroupName(cell.first).c_str());
    for (const auto& l : cell.second) std::printf(" %-22s", l.c_str());
    const stats::Interval ci = stats::Wilson(c.collisions, c.n);
    std::printf(" %5d %5d %7s %17s %6d\n", c.n, c.collisions,
                c.n ? Short(static_cast<double>(c.collisions) / c.n).c_str() : "-",
                ("[" + Short(ci.lo) + ", " + Short(ci.hi) + "]").c_str(), c.near_misses);
  }
  WriteFileAtomic(cmd.dir + "/stats_by.json", nlohmann::json({{"by", keys}, {"cells", rows}}).dump(2) + "\n");
  std::printf("stats: %zu cells -> %s/stats_by.json\n", rows.size(), cmd.dir.c_str());
  return 0;
}

std::set<std::string> CampaignGroupRuns(const std::string& baseline, const std::string& current, int min_runs) {
  std::set<std::string> out;
  if (!HasStats(baseline) || !HasStats(current)) return out;
  const std::vector<CampaignRun> b = LoadCampaignRuns(baseline), c = LoadCampaignRuns(current);
  const Groups gb = Group(b), gc = Group(c);
  for (const Groups* side : {&gb, &gc}) {
    for (const auto& [key, members] : *side) {
      const auto ib = gb.find(key), ic = gc.find(key);
      const size_t nb = ib == gb.end() ? 0 : ib->second.size(), nc = ic == gc.end() ? 0 : ic->second.size();
      if (static_cast<int>(std::max(nb, nc)) < min_runs) continue;
      for (const CampaignRun* r : members) out.insert(r->run);
    }
  }
  return out;
}

int CompareCampaignStats(const std::string& baseline, const std::string& current, double clearance_tol_m,
                         nlohmann::json* report) {
  if (!HasStats(baseline) || !HasStats(current)) return 0;
  const std::vector<CampaignRun> b = LoadCampaignRuns(baseline), c = LoadCampaignRuns(current);
  const Groups gb = Group(b), gc = Group(c);
  int regressions = 0;
  auto row = [&](const GroupKey& key, const std::string& metric, const nlohmann::json& bv, const nlohmann::json& cv,
                 bool regression, const std::string& note) {
    const std::string verdict = regression ? "REGRESSION" : "ok";
    auto text = [](const nlohmann::json& v) {
      return v.is_string() ? v.get<std::string>() : v.is_null() ? "-" : Cell(v);
    };
    std::printf("%-24s %-24s %10s %10s %10s  %s  %s\n", ("group " + GroupName(key)).c_str(), metric.c_str(),
                text(bv).c_str(), text(cv).c_str(), "-", verdict.c_str(), note.c_str());
    (*report)["rows"].push_back({{"run", "group " + GroupName(key)},
                                 {"metric", metric},
                                 {"baseline", bv},
                                 {"current", cv},
                                 {"verdict", verdict},
                                 {"note", note}});
    regressions += regression;
  };
  for (const auto& [key, base_runs] : gb) {
    const auto it = gc.find(key);
    if (it == gc.end()) {
      row(key, "(group)", "present", "missing", true, "");
      continue;
    }
    const Counts cb = Count(base_runs), cc = Count(it->second);
    // Paired when both sides flew the same runs on the same draws.
    std::map<std::string, const CampaignRun*> by_name;
    for (const CampaignRun* r : base_runs) {
      if (!r->crash) by_name[r->run] = r;
    }
    bool paired = cb.n == cc.n && cb.n > 0;
    for (const CampaignRun* r : it->second) {
      if (r->crash) continue;
      const auto m = by_name.find(r->run);
      paired = paired && m != by_name.end() && m->second->draw == r->draw;
    }
    for (const bool near : {false, true}) {
      const int kb = near ? cb.near_misses : cb.collisions, kc = near ? cc.near_misses : cc.collisions;
      double p = 1;
      std::string note;
      if (paired) {
        int newly = 0, fixed = 0;
        for (const CampaignRun* r : it->second) {
          if (r->crash) continue;
          const CampaignRun* o = by_name.at(r->run);
          const bool now = near ? r->near_miss : r->collided, before = near ? o->near_miss : o->collided;
          newly += now && !before;
          fixed += before && !now;
        }
        p = stats::McNemarGreater(newly, fixed);
        note = "McNemar, " + std::to_string(newly) + " new, " + std::to_string(fixed) + " fixed: p=" + Short(p);
      } else {
        p = stats::FisherGreater(kb, cb.n, kc, cc.n);
        note = "Fisher: p=" + Short(p);
      }
      row(key, near ? "near_misses" : "collisions", std::to_string(kb) + "/" + std::to_string(cb.n),
          std::to_string(kc) + "/" + std::to_string(cc.n), p < 0.05, note);
    }
    const double pb = stats::Percentile(cb.clearance, 5), pc = stats::Percentile(cc.clearance, 5);
    const bool lower = std::isfinite(pb) && (!std::isfinite(pc) || pb - pc > clearance_tol_m + 1e-12);
    row(key, "clearance_p5", Num(pb), Num(pc), lower, "tolerance " + Short(clearance_tol_m) + " m");
  }
  return regressions;
}

}  // namespace saa::sim
