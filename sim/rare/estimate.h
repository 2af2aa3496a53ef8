// Estimation: the probability of robustness <= threshold under a space's
// distribution, with a 95 % interval, by OpenTURNS' rare-event estimators.
//
// The choices are strata (space.h's Strata): one estimate per combination of
// options, combined by the options' probabilities, p = sum w_s p_s, the variances
// adding with the squared weights, var = sum w_s^2 var_s; ci95 = p -+ 1.96 sqrt(var)
// clipped to [0, 1]. In a stratum the ranges are drawn as u = Phi(x), x standard
// normal in R^n (both estimators sample an unbounded standard space), so the
// estimate is the probability under the uniform u.
//   NAIS  non-parametric adaptive importance sampling (Morio, "Non-parametric
//         adaptive importance sampling for the probability estimation of a launcher
//         impact position", Reliability Engineering and System Safety 2011): each
//         level draws level_size runs from a Gaussian kernel mixture fitted to the
//         previous level's draws below its rho-quantile, weighted by likelihood
//         ratio, until that quantile reaches the threshold; the estimate and its
//         variance are the last level's importance-sampling ones. When the first
//         level's rho-quantile is already at or below the threshold (p of about rho
//         or more) that level is the whole estimate: plain Monte Carlo.
//   SubsetSampling  Au, Beck, "Estimation of small failure probabilities in high
//         dimensions by subset simulation", Probabilistic Engineering Mechanics
//         2001: a product of conditional probabilities rho, each level's draws by
//         Markov chains from the previous level's.
// Each level's draws are evaluated as one batch. A stratum that has not reached
// the threshold after max_levels levels (its event may be empty) stops there and
// reports plain Monte Carlo on its first level, k failures of level_size: p = k / N
// with the variance whose 1.96 sigma bound is the exact (Clopper-Pearson) 97.5 %
// upper bound of p, so its interval stays honest.
//
// OpenTURNS' random generator and log are global: one estimate at a time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/rare/space.h"

namespace saa::sim::rare {

enum class Estimator { kNais, kSubset };

struct EstimateOptions {
  double threshold = 0;                    // robustness at or below which a run fails (m)
  uint64_t seed = 0;                       // seeds every stratum's sampler and, by DrawSeed, every run
  Estimator estimator = Estimator::kNais;  // NAIS: the lower error at fewer runs (estimate_test.cc)
  int level_size = 800;                    // runs per level: 3 to 5 levels at p = 1e-4 in 7-D
  double rho = 0.2;                        // NAIS quantile level / subset conditional probability
  int max_levels = 10;                     // levels a stratum may fly before stopping unreached
};

struct StratumEstimate {
  Stratum stratum;
  double probability = 0;  // in the stratum
  double variance = 0;     // of probability
  int runs = 0;
  int levels = 0;          // batches flown, one per level
  bool reached = true;     // false: stopped at max_levels, plain Monte Carlo on the first level
};

struct Estimate {
  double probability = 0;
  double lo = 0, hi = 0;          // ci95
  double cov = 0;                 // coefficient of variation sqrt(var) / p; NaN when p = 0
  int runs = 0;                   // evaluations in all strata
  std::string estimator;          // "NAIS" or "SubsetSampling"
  double mc_equivalent_runs = 0;  // uniform Monte Carlo runs for the same cov: (1 - p) / (p cov^2); NaN when p = 0
  std::vector<StratumEstimate> strata;
};

// Throws InputError for a bad space or options (naming them).
Estimate EstimateProbability(const Space& space, const Model& model, const EstimateOptions& options);

}  // namespace saa::sim::rare
