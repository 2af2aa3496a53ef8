#include "sim/perturb.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "sim/encounter.h"
#include "sim/errors.h"
#include "sim/scenario.h"
#include "sim/yaml_reader.h"

namespace saa::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

constexpr Bound kWindSpeed{0, 30, "[m/s] mean wind: past 30 m/s (a storm) no multirotor flies"};
constexpr Bound kWindVertical{-10, 10, "[m/s] up- and downdrafts near the ground stay within a few m/s"};
constexpr Bound kDirectionDeg{-360, 360, "[deg] at most one turn either way"};
constexpr Bound kGustSigma{0, 10, "[m/s] per axis; the Dryden model's severe low-altitude turbulence is about 3 m/s"};
constexpr Bound kTau{1e-2, 1e3, "[s] correlation time: from a few control steps to longer than any run"};
constexpr Bound kDensity{0, 2, "[kg/m^3] air: 1.225 at sea level (ISA), under 1.6 anywhere on Earth; 0 turns drag off"};
constexpr Bound kPosSigma{0, 10, "[m] per axis: uncorrected GNSS is 1-3 m; past 10 m no estimate flies near obstacles"};
constexpr Bound kVelSigma{0, 10, "[m/s] per axis: past 10 m/s the error exceeds the vehicle's speed"};
constexpr Bound kPosBias{-10, 10, "[m] per axis, as the sigma"};
constexpr Bound kVelBias{-10, 10, "[m/s] per axis, as the sigma"};
constexpr Bound kNoiseTau{0, 1e3, "[s] 0: white (a fresh error every control step), up to longer than any run"};

struct KeyRule {
  const char* key;
  double fallback;
  Bound bound;
};
const KeyRule kWindKeys[] = {{"speed_mps", 0, kWindSpeed},
                             {"toward_deg", 0, kDirectionDeg},
                             {"vertical_mps", 0, kWindVertical},
                             {"gust_sigma_xy_mps", 0, kGustSigma},
                             {"gust_sigma_z_mps", 0, kGustSigma},
                             {"gust_tau_s", WindValues{}.gust_tau_s, kTau},
                             {"density_kgpm3", WindValues{}.density_kgpm3, kDensity}};
const KeyRule kStateKeys[] = {{"pos_sigma_x_m", 0, kPosSigma},    {"pos_sigma_y_m", 0, kPosSigma},
                              {"pos_sigma_z_m", 0, kPosSigma},    {"vel_sigma_x_mps", 0, kVelSigma},
                              {"vel_sigma_y_mps", 0, kVelSigma},  {"vel_sigma_z_mps", 0, kVelSigma},
                              {"pos_bias_x_m", 0, kPosBias},      {"pos_bias_y_m", 0, kPosBias},
                              {"pos_bias_z_m", 0, kPosBias},      {"vel_bias_x_mps", 0, kVelBias},
                              {"vel_bias_y_mps", 0, kVelBias},    {"vel_bias_z_mps", 0, kVelBias},
                              {"tau_s", StateErrorValues{}.tau_s, kNoiseTau}};

// Salts of the two process generators, apart from the perception's and the batch's.
constexpr uint64_t kWindSalt = 0x57494E44ULL, kStateSalt = 0x53544154ULL;

// One block's keys: a number, [lo, hi] or {choices: [...]}, each value within its bound.
void LoadBlock(YamlMap m, const std::string& file, const std::string& prefix, const KeyRule* begin, const KeyRule* end,
               const std::set<std::string>* overridden, std::map<std::string, PerturbParam>* out) {
  for (const KeyRule* r = begin; r != end; ++r) {
    PerturbParam p;
    if (!m.Has(r->key)) {
      (void)m.Raw(r->key);
      p.value = r->fallback;
      (*out)[prefix + "." + r->key] = p;
      continue;
    }
    const YAML::Node n = m.Raw(r->key);
    auto number = [&](const YAML::Node& x) {
      double v = 0;
      if (!x.IsScalar() || !YAML::convert<double>::decode(x, v) || !std::isfinite(v)) {
        m.Fail(r->key, "expected a number, [lo, hi] or {choices: [...]}");
      }
      m.CheckRange(r->key, v, r->bound);
      return v;
    };
    if (n.IsScalar()) {
      p.value = number(n);
    } else if (n.IsSequence()) {
      if (n.size() != 2) m.Fail(r->key, "expected a range [lo, hi]");
      const double lo = number(n[0]), hi = number(n[1]);
      if (hi < lo) m.Fail(r->key, "expected lo <= hi in [lo, hi]");
      p.range = std::make_pair(lo, hi);
    } else if (n.IsMap()) {
      YamlMap c(n, file, "perturb." + prefix + "." + r->key, overridden);
      const YAML::Node list = c.Raw("choices");
      c.Finish();
      if (!list || !list.IsSequence() || list.size() == 0) m.Fail(r->key, "expected {choices: [a non-empty list]}");
      for (const auto& e : list) {
        (void)number(e);
        p.choices.push_back(e.Scalar());
      }
    } else {
      m.Fail(r->key, "expected a number, [lo, hi] or {choices: [...]}");
    }
    (*out)[prefix + "." + r->key] = p;
  }
  m.Finish();
}

}  // namespace

PerturbSpec LoadPerturb(const YAML::Node& node, const std::string& file, const std::set<std::string>* overridden) {
  PerturbSpec spec;
  if (!node || node.IsNull()) return spec;
  YamlMap m(node, file, "perturb", overridden);
  if (!node.IsMap()) m.Fail("", "expected a mapping with wind: {...} and/or state_noise: {...}");
  for (const char* block : {"wind", "state_noise"}) {
    const YAML::Node n = node[block];
    if (n && !n.IsNull() && !n.IsMap()) m.Fail(block, "expected a mapping of its keys (README: Scenario files)");
  }
  spec.wind = node["wind"] && !node["wind"].IsNull();
  spec.state_noise = node["state_noise"] && !node["state_noise"].IsNull();
  if (spec.wind) {
    LoadBlock(m.Sub("wind"), file, "wind", std::begin(kWindKeys), std::end(kWindKeys), overridden, &spec.params);
  }
  if (spec.state_noise) {
    LoadBlock(m.Sub("state_noise"), file, "state_noise", std::begin(kStateKeys), std::end(kStateKeys), overridden,
              &spec.params);
  }
  (void)m.Raw("wind");
  (void)m.Raw("state_noise");
  m.Finish();  // any other key
  return spec;
}

void DrawPerturb(const PerturbSpec& spec, std::mt19937_64* rng, std::vector<std::string>* draws) {
  DrawParams("perturb", spec.params, rng, draws);
}

GaussMarkov3::GaussMarkov3(const Eigen::Vector3d& sigma, double tau_s, std::mt19937_64* rng)
    : sigma_(sigma), tau_s_(tau_s) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 3; ++i) x_(i) = sigma_(i) > 0 ? sigma_(i) * n(*rng) : 0.0;
}

const Eigen::Vector3d& GaussMarkov3::Step(double dt, std::mt19937_64* rng) {
  const double a = tau_s_ > 0 ? std::exp(-dt / tau_s_) : 0.0;
  const double b = std::sqrt(1 - a * a);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    if (sigma_(i) > 0) x_(i) = a * x_(i) + sigma_(i) * b * n(*rng);
  }
  return x_;
}

Perturbation::Perturbation(mjModel* m, int vehicle_body_id, const Scenario& sc)
    : spec_enabled_(sc.perturb.enabled()), wind_rng_(sc.seed ^ kWindSalt), state_rng_(sc.seed ^ kStateSalt) {
  if (!spec_enabled_) return;
  const PerturbSpec& spec = sc.perturb;
  for (const auto& [k, p] : spec.params) {
    if (p.value) values_[k] = *p.value;
  }
  std::vector<std::string> draws;
  std::mt19937_64 rng(sc.seed * 0x9E3779B97F4A7C15ULL + 0x5AA);  // as a batch's generator for this seed
  std::vector<std::string> encounter_draws;
  DrawEncounter(sc.encounter, &rng, &encounter_draws);  // a batch draws the encounter first
  DrawPerturb(spec, &rng, &draws);
  for (const auto& d : draws) {  // "perturb.KEY=VALUE"
    const std::string kv = d.substr(std::string("perturb.").size());
    values_[kv.substr(0, kv.find('='))] = std::stod(kv.substr(kv.find('=') + 1));
  }
  auto v = [this](const std::string& k) { return values_.at(k); };
  if (spec.wind) {
    wind_on_ = true;
    const double dir = v("wind.toward_deg") * kDeg;
    wind_.mean_W = Eigen::Vector3d(v("wind.speed_mps") * std::cos(dir), v("wind.speed_mps") * std::sin(dir),
                                   v("wind.vertical_mps"));
    wind_.gust_sigma_xy_mps = v("wind.gust_sigma_xy_mps");
    wind_.gust_sigma_z_mps = v("wind.gust_sigma_z_mps");
    wind_.gust_tau_s = v("wind.gust_tau_s");
    wind_.density_kgpm3 = v("wind.density_kgpm3");
    gust_ = GaussMarkov3(Eigen::Vector3d(wind_.gust_sigma_xy_mps, wind_.gust_sigma_xy_mps, wind_.gust_sigma_z_mps),
                         wind_.gust_tau_s, &wind_rng_);
    m->opt.density = wind_.density_kgpm3;
    const Eigen::Vector3d w = wind_.mean_W + gust_.value();
    for (int i = 0; i < 3; ++i) m->opt.wind[i] = w(i);
    max_wind_mps_ = w.norm();
    // Shield every body outside the vehicle's subtree: its geoms take the ellipsoid
    // model (which replaces the body's inertia box) with every coefficient zero.
    for (int g = 0; g < m->ngeom; ++g) {
      int b = m->geom_bodyid[g];
      while (b > 0 && b != vehicle_body_id) b = m->body_parentid[b];
      if (b == vehicle_body_id) continue;
      mjtNum* f = m->geom_fluid + mjNFLUID * g;
      f[0] = 1;
      for (int i = 1; i < mjNFLUID; ++i) f[i] = 0;
    }
  }
  if (spec.state_noise) {
    state_on_ = true;
    for (int i = 0; i < 3; ++i) {
      const std::string axis(1, "xyz"[i]);
      state_.pos_sigma_m(i) = v("state_noise.pos_sigma_" + axis + "_m");
      state_.vel_sigma_mps(i) = v("state_noise.vel_sigma_" + axis + "_mps");
      state_.pos_bias_m(i) = v("state_noise.pos_bias_" + axis + "_m");
      state_.vel_bias_mps(i) = v("state_noise.vel_bias_" + axis + "_mps");
    }
    state_.tau_s = v("state_noise.tau_s");
    pos_noise_ = GaussMarkov3(state_.pos_sigma_m, state_.tau_s, &state_rng_);
    vel_noise_ = GaussMarkov3(state_.vel_sigma_mps, state_.tau_s, &state_rng_);
  }
}

void Perturbation::Wind(mjModel* m, double dt) {
  if (!wind_on_) return;
  const Eigen::Vector3d g = gust_.Step(dt, &wind_rng_);
  const Eigen::Vector3d w = wind_.mean_W + g;
  for (int i = 0; i < 3; ++i) m->opt.wind[i] = w(i);
  gust_sq_ += g.cwiseAbs2();
  max_wind_mps_ = std::max(max_wind_mps_, w.norm());
  ++wind_samples_;
}

control::BodyState Perturbation::Sense(const control::BodyState& truth, double dt) {
  if (!state_on_) return truth;
  control::BodyState s = truth;
  const Eigen::Vector3d e_p = state_.pos_bias_m + pos_noise_.Step(dt, &state_rng_);
  const Eigen::Vector3d e_v = state_.vel_bias_mps + vel_noise_.Step(dt, &state_rng_);
  s.p_WB += e_p;
  s.v_WB_W += e_v;
  pos_err_sq_ += e_p.cwiseAbs2();
  vel_err_sq_ += e_v.cwiseAbs2();
  ++state_samples_;
  return s;
}

nlohmann::json Perturbation::Record() const {
  nlohmann::json j = nlohmann::json::object();
  auto rms = [](const Eigen::Vector3d& sq, long n) {
    return n > 0 ? std::vector<double>{std::sqrt(sq.x() / n), std::sqrt(sq.y() / n), std::sqrt(sq.z() / n)}
                 : std::vector<double>{0, 0, 0};
  };
  for (const auto& [k, x] : values_) {
    const size_t dot = k.find('.');
    j[k.substr(0, dot)][k.substr(dot + 1)] = x;
  }
  if (wind_on_) {
    j["wind"]["mean_W"] = {wind_.mean_W.x(), wind_.mean_W.y(), wind_.mean_W.z()};
    j["wind"]["gust_rms_mps"] = rms(gust_sq_, wind_samples_);
    j["wind"]["max_speed_mps"] = max_wind_mps_;
  }
  if (state_on_) {
    j["state_noise"]["pos_error_rms_m"] = rms(pos_err_sq_, state_samples_);
    j["state_noise"]["vel_error_rms_mps"] = rms(vel_err_sq_, state_samples_);
  }
  return j;
}

}  // namespace saa::sim
