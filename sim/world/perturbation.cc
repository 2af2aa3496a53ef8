#include "sim/world/perturbation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Salts of the two process generators, apart from the perception's and the batch's.
constexpr uint64_t kWindSalt = 0x57494E44ULL, kStateSalt = 0x53544154ULL;

}  // namespace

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
    if (!p.value) throw std::logic_error("Perturbation: perturb." + k + " is still drawn: Resolve the scenario first");
    values_[k] = *p.value;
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
