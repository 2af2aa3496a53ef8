#include "sim/scenario/draws.h"

#include <cmath>
#include <random>

#include <yaml-cpp/yaml.h>

#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace {

// "PREFIX.KEY=VALUE" for every drawn parameter of params, in key order.
void DrawParams(const std::string& prefix, const std::map<std::string, DrawnParam>& params, std::mt19937_64* rng,
                std::vector<std::string>* draws) {
  for (const auto& [k, p] : params) {
    if (p.drawn()) draws->push_back(prefix + "." + k + "=" + DrawOne(p, rng));
  }
}

}  // namespace

std::string DrawOne(const DrawnParam& p, std::mt19937_64* rng) {
  if (p.range) return FormatNumber(std::uniform_real_distribution<double>(p.range->first, p.range->second)(*rng));
  return p.choices[std::uniform_int_distribution<size_t>(0, p.choices.size() - 1)(*rng)];
}

void ReadDrawnBlock(YamlMap& m, std::span<const DrawnKey> keys, const std::string& prefix,
                    const std::string& required_what, std::map<std::string, DrawnParam>* params) {
  for (const DrawnKey& r : keys) {
    const std::string key = r.key;
    DrawnParam p;
    p.where = m.Where(key);
    const bool name = r.type == DrawnKey::kName;
    if (!m.Has(key)) {
      (void)m.Raw(key);
      if (r.fallback) {
        p.value = *r.fallback;
        (*params)[prefix + key] = p;
      } else if (!r.optional) {
        m.Fail(key, "required" + required_what);
      }
      continue;
    }
    const YAML::Node n = m.Raw(key);
    auto number = [&](const YAML::Node& x) {
      double v = 0;
      if (!x.IsScalar() || !YAML::convert<double>::decode(x, v) || !std::isfinite(v)) {
        m.Fail(key, "expected a number, [lo, hi] or {choices: [...]}");
      }
      m.CheckRange(key, v, r.bound);
      return v;
    };
    if (n.IsScalar()) {
      if (name) {
        p.text = n.Scalar();
      } else {
        p.value = number(n);
      }
    } else if (n.IsSequence() && !name) {
      if (n.size() != 2) m.Fail(key, "expected a range [lo, hi]");
      const double lo = number(n[0]), hi = number(n[1]);
      if (hi < lo) m.Fail(key, "expected lo <= hi in [lo, hi]");
      p.range = std::make_pair(lo, hi);
    } else if (n.IsMap()) {
      YamlMap c = m.Sub(key);
      const YAML::Node list = c.Raw("choices");
      c.Finish();
      if (!list || !list.IsSequence() || list.size() == 0) m.Fail(key, "expected {choices: [a non-empty list]}");
      for (const auto& e : list) {
        if (!e.IsScalar()) m.Fail(key, "each choice is a single value");
        if (!name) (void)number(e);
        p.choices.push_back(e.Scalar());
      }
    } else {
      m.Fail(key, name ? "expected a name or {choices: [names]}" : "expected a number, [lo, hi] or {choices: [...]}");
    }
    (*params)[prefix + key] = p;
  }
  m.Finish();
}

uint64_t DrawSeed(uint64_t run_seed) { return run_seed * 0x9E3779B97F4A7C15ULL + 0x5AA; }

std::vector<std::string> Draws(const Scenario& sc, uint64_t run_seed) {
  std::mt19937_64 rng(DrawSeed(run_seed));
  std::vector<std::string> draws;
  for (const VarySpec& v : sc.vary) draws.push_back(v.key + "=" + DrawOne(v.param, &rng));
  DrawParams("encounter", sc.encounter.params, &rng, &draws);
  DrawParams("perturb", sc.perturb.params, &rng, &draws);
  return draws;
}

bool HasDraws(const Scenario& sc) {
  if (!sc.vary.empty()) return true;
  for (const auto* params : {&sc.encounter.params, &sc.perturb.params}) {
    for (const auto& [k, p] : *params) {
      if (p.drawn()) return true;
    }
  }
  return false;
}

Scenario Resolve(const Scenario& sc) {
  if (!HasDraws(sc)) return sc;
  const std::vector<std::string> draws = Draws(sc, sc.seed);
  std::vector<std::string> sets = sc.overrides;
  sets.insert(sets.end(), draws.begin(), draws.end());
  Scenario out = LoadScenario(sc.path, sets);
  out.drawn = draws;
  return out;
}

}  // namespace saa::sim
