#include "sim/scenario/encounter_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "sim/base/errors.h"
#include "sim/base/yaml_reader.h"

namespace saa::sim {
namespace {

// One key of a kind: its default (absent: required) and the bound its numbers keep.
struct KeyRule {
  const char* key;
  std::optional<double> fallback;  // absent: the key is required
  enum Bound { kAny, kNonNegative, kPositive } bound = kAny;
};
const KeyRule kThrowKeys[] = {{"bearing_deg", 0.0},
                              {"elevation_deg", 0.0},
                              {"speed_mps", std::nullopt, KeyRule::kPositive},
                              {"miss_m", 0.0, KeyRule::kNonNegative},
                              {"miss_dir_deg", 0.0},
                              {"range_m", std::nullopt, KeyRule::kPositive},
                              {"t_cpa_s", std::nullopt, KeyRule::kNonNegative},
                              {"lift_s", std::nullopt, KeyRule::kPositive}};  // optional: flight + 1 s
const KeyRule kPlaceKeys[] = {{"along_m", std::nullopt, KeyRule::kNonNegative},
                              {"cross_m", 0.0},
                              {"yaw_deg", 0.0},
                              {"scale", 1.0, KeyRule::kPositive}};


[[noreturn]] void FailAt(const std::string& where, const std::string& what) { throw InputError(where + ": " + what); }

void CheckBound(const KeyRule& r, double v, const std::string& where) {
  if (r.bound == KeyRule::kPositive && !(v > 0)) FailAt(where, "expected a positive number, got " + std::to_string(v));
  if (r.bound == KeyRule::kNonNegative && v < 0) FailAt(where, "expected a number >= 0, got " + std::to_string(v));
}

}  // namespace

EncounterSpec LoadEncounter(const YAML::Node& node, const std::string& file, const std::set<std::string>* overridden) {
  EncounterSpec spec;
  if (!node || node.IsNull()) return spec;
  YamlMap m(node, file, "encounter", overridden);
  spec.where = m.Where("");
  const std::string kind = m.RequireString("kind");
  if (kind != "throw" && kind != "place") m.Fail("kind", "expected 'throw' or 'place', got '" + kind + "'");
  spec.kind = kind == "throw" ? EncounterSpec::Kind::kThrow : EncounterSpec::Kind::kPlace;
  std::vector<KeyRule> rules = {{"object", std::nullopt}};
  if (spec.kind == EncounterSpec::Kind::kThrow) {
    rules.insert(rules.end(), std::begin(kThrowKeys), std::end(kThrowKeys));
  } else {
    rules.insert(rules.end(), std::begin(kPlaceKeys), std::end(kPlaceKeys));
  }
  for (const KeyRule& r : rules) {
    const std::string key = r.key;
    EncounterParam p;
    p.where = m.Where(key);
    const bool is_object = key == "object";
    if (!m.Has(key)) {
      (void)m.Raw(key);
      if (r.fallback) {
        p.value = *r.fallback;
        spec.params[key] = p;
      } else if (key != "lift_s") {
        m.Fail(key, std::string("required for kind ") + kind);
      }
      continue;
    }
    const YAML::Node n = m.Raw(key);
    auto number = [&](const YAML::Node& x, const std::string& where) {
      double v = 0;
      if (!x.IsScalar() || !YAML::convert<double>::decode(x, v) || !std::isfinite(v)) {
        FailAt(where, "expected a number, [lo, hi] or {choices: [...]}");
      }
      CheckBound(r, v, where);
      return v;
    };
    if (n.IsScalar()) {
      if (is_object) {
        p.text = n.Scalar();
      } else {
        p.value = number(n, p.where);
      }
    } else if (n.IsSequence() && !is_object) {
      if (n.size() != 2) FailAt(p.where, "expected a range [lo, hi]");
      const double lo = number(n[0], p.where), hi = number(n[1], p.where);
      if (hi < lo) FailAt(p.where, "expected lo <= hi in [lo, hi]");
      p.range = std::make_pair(lo, hi);
    } else if (n.IsMap()) {
      YamlMap c(n, file, "encounter." + key, overridden);
      const YAML::Node list = c.Raw("choices");
      c.Finish();
      if (!list || !list.IsSequence() || list.size() == 0) FailAt(p.where, "expected {choices: [a non-empty list]}");
      for (const auto& e : list) {
        if (!e.IsScalar()) FailAt(p.where, "each choice is a single value");
        if (!is_object) (void)number(e, p.where);
        p.choices.push_back(e.Scalar());
      }
    } else {
      FailAt(p.where, is_object ? "expected a body name or {choices: [names]}"
                                : "expected a number, [lo, hi] or {choices: [...]}");
    }
    spec.params[key] = p;
  }
  m.Finish();
  return spec;
}

void DrawEncounter(const EncounterSpec& spec, std::mt19937_64* rng, std::vector<std::string>* draws) {
  DrawParams("encounter", spec.params, rng, draws);
}

}  // namespace saa::sim
