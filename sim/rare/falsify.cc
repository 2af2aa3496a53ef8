#include "sim/rare/falsify.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "sim/base/errors.h"
#include "sim/rare/cluster.h"

namespace saa::sim::rare {
namespace {

// The CE sampling distribution: normals clipped to [0, 1] and categoricals.
struct Sampler {
  std::vector<double> mu, sigma;       // per range, in u
  std::vector<std::vector<double>> q;  // per choice, per option
};

// The uniform's moments (mean 1/2, standard deviation 1/sqrt(12)) and every
// option with positive probability alike.
Sampler Uniform(const Space& space) {
  Sampler s;
  s.mu.assign(space.ranges.size(), 0.5);
  s.sigma.assign(space.ranges.size(), 1 / std::sqrt(12.0));
  for (const Choice& c : space.choices) {
    std::vector<double> q(c.p.size());
    for (size_t i = 0; i < q.size(); ++i) q[i] = c.p[i] > 0 ? 1 : 0;
    const double n = std::accumulate(q.begin(), q.end(), 0.0);
    for (double& x : q) x /= n;
    s.q.push_back(q);
  }
  return s;
}

// One generation of n draws; the first is uniform itself, not its normal fit.
std::vector<Draw> Generate(const Sampler& s, bool first, int n, uint64_t seed, uint64_t index0,
                           std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  std::vector<Draw> batch(n);
  for (int j = 0; j < n; ++j) {
    Draw& d = batch[j];
    for (size_t i = 0; i < s.mu.size(); ++i) {
      d.u.push_back(first ? uniform(*rng) : std::clamp(s.mu[i] + s.sigma[i] * normal(*rng), 0.0, 1.0));
    }
    for (const std::vector<double>& q : s.q) {
      std::discrete_distribution<int> option(q.begin(), q.end());
      d.k.push_back(option(*rng));
    }
    d.seed = DrawSeed(seed, index0 + j);
  }
  return batch;
}

// The elite's maximum-likelihood fit, smoothed into s after generation t (1, 2, ...):
// mu and q by alpha, sigma by the dynamic beta_t = beta - beta (1 - 1/t)^q_power,
// which slows the shrinking of sigma as the search goes on (Kroese, Porotsky,
// Rubinstein 2006), against its collapse before the minimum is reached.
void Refit(const std::vector<const Draw*>& elite, const FalsifyOptions& o, int t, Sampler* s) {
  const double m = static_cast<double>(elite.size());
  const double alpha = o.smoothing;
  const double beta = o.sigma_smoothing - o.sigma_smoothing * std::pow(1 - 1.0 / t, o.sigma_power);
  for (size_t i = 0; i < s->mu.size(); ++i) {
    double mean = 0, var = 0;
    for (const Draw* d : elite) mean += d->u[i] / m;
    for (const Draw* d : elite) var += (d->u[i] - mean) * (d->u[i] - mean) / m;
    s->mu[i] = alpha * mean + (1 - alpha) * s->mu[i];
    s->sigma[i] = beta * std::sqrt(var) + (1 - beta) * s->sigma[i];
  }
  for (size_t c = 0; c < s->q.size(); ++c) {
    for (size_t k = 0; k < s->q[c].size(); ++k) {
      double f = 0;
      for (const Draw* d : elite) f += (d->k[c] == static_cast<int>(k)) / m;
      s->q[c][k] = alpha * f + (1 - alpha) * s->q[c][k];
    }
  }
}

}  // namespace

int DefaultGenerationSize(const Space& space) {
  return 5 * static_cast<int>(space.ranges.size() + space.choices.size());
}

FalsifyPlan PlanFalsify(const Space& space, const FalsifyOptions& options) {
  CheckSpace(space);
  if (options.generation_size < 0) throw InputError("generation size " + std::to_string(options.generation_size) +
                                                    " is negative");
  if (!(options.elite > 0 && options.elite <= 1)) throw InputError("elite fraction is not in (0, 1]");
  if (!(options.smoothing > 0 && options.smoothing <= 1)) throw InputError("smoothing is not in (0, 1]");
  if (!(options.sigma_smoothing > 0 && options.sigma_smoothing <= 1)) {
    throw InputError("sigma smoothing is not in (0, 1]");
  }
  if (!(options.link >= 0)) throw InputError("link distance is negative");
  if (!std::isfinite(options.threshold)) throw InputError("threshold is not finite");
  FalsifyPlan plan;
  plan.generation_size = options.generation_size > 0 ? options.generation_size : DefaultGenerationSize(space);
  if (options.budget < 2 * plan.generation_size) {
    throw InputError("budget " + std::to_string(options.budget) + " runs is below two generations of " +
                     std::to_string(plan.generation_size) + " runs (" + std::to_string(2 * plan.generation_size) +
                     ")");
  }
  plan.generations = options.budget / plan.generation_size;
  return plan;
}

Falsification Falsify(const Space& space, const Model& model, const FalsifyOptions& options) {
  Falsification f;
  f.plan = PlanFalsify(space, options);
  const int n = f.plan.generation_size;
  const int n_elite = static_cast<int>(std::ceil(options.elite * n));
  std::mt19937_64 rng(options.seed);
  Sampler s = Uniform(space);
  for (int g = 0; g < f.plan.generations; ++g) {
    std::vector<Draw> batch = Generate(s, g == 0, n, options.seed, f.points.size(), &rng);
    const std::vector<double> r = Evaluate(model, batch);
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return r[a] < r[b]; });
    std::vector<const Draw*> elite;
    for (int j = 0; j < n_elite; ++j) elite.push_back(&batch[order[j]]);
    Refit(elite, options, g + 1, &s);
    f.best.push_back(r[order[0]]);
    for (int j = 0; j < n; ++j) f.points.push_back({std::move(batch[j]), r[j], g});
  }
  f.runs = static_cast<int>(f.points.size());
  std::vector<Draw> failed;
  for (int i = 0; i < f.runs; ++i) {
    if (f.points[i].robustness < f.points[f.least].robustness) f.least = i;
    if (f.points[i].robustness <= options.threshold) {
      f.failures.push_back(i);
      failed.push_back(f.points[i].draw);
    }
  }
  f.mode = Modes(failed, options.link);
  f.modes = f.mode.empty() ? 0 : *std::max_element(f.mode.begin(), f.mode.end()) + 1;
  return f;
}

}  // namespace saa::sim::rare
