// Falsification: the least robust draws of a space within a budget of runs, by the
// cross-entropy method (Rubinstein, Kroese, "The Cross-Entropy Method", Springer
// 2004; for continuous variables Kroese, Porotsky, Rubinstein, "The
// cross-entropy method for continuous multi-extremal optimization", Methodology and
// Computing in Applied Probability 2006, with normal sampling densities).
//
// Each generation draws generation_size points from a sampling distribution and
// evaluates them as one batch: every range an independent normal N(mu_i, sigma_i^2)
// clipped to [0, 1], every choice an independent categorical q_c. The first
// generation's is the uniform (the ranges' own distribution, every option with
// positive probability alike: the search looks at rare options too). The elite
// (the ceil(elite N) least robust draws of the generation) refit it, smoothed:
// theta <- a theta_elite + (1 - a) theta, with a = smoothing for mu and q and a
// dynamic, shrinking one for sigma (falsify.cc's Refit).
// Discrete choices are thus searched jointly with the ranges, by a categorical CE
// distribution, in one batch per generation. Not CMA-ES: OpenTURNS 1.20's Pagmo
// "cmaes" asks for one point per call (pagmo 2.18's cmaes has no batch
// evaluator), so a generation could not fly as one parallel batch.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/rare/space.h"

namespace saa::sim::rare {

struct FalsifyOptions {
  int budget = 0;                // runs in all; at least two generations
  int generation_size = 0;       // runs per generation; 0: DefaultGenerationSize
  double threshold = 0;          // robustness at or below which a run fails (m)
  uint64_t seed = 0;             // seeds the sampler and, by DrawSeed, every run
  double elite = 0.2;            // fraction of a generation that refits the distribution
  double smoothing = 0.9;        // alpha: the elite's weight in mu and q
  double sigma_smoothing = 0.8;  // beta: the elite's weight in sigma at generation 1, shrinking
  double sigma_power = 7;        // q_power: how fast that weight shrinks
  double link = 0.15;            // failure modes' single-linkage distance (cluster.h), [0,1] units
};

struct FalsifyPlan {
  int generation_size = 0;  // runs per generation
  int generations = 0;      // floor(budget / generation_size)
};

// The generation size when the options leave it 0: 5 per range and per choice,
// so the elite (a fifth) holds one draw per dimension.
int DefaultGenerationSize(const Space& space);

// The plan for space and options, as the search will fly it; throws InputError
// for a bad space or a budget below two generations (naming the budget).
FalsifyPlan PlanFalsify(const Space& space, const FalsifyOptions& options);

struct Evaluated {
  Draw draw;
  double robustness = 0;  // m
  int generation = 0;
};

struct Falsification {
  FalsifyPlan plan;
  int runs = 0;                   // evaluations: generations x generation_size
  std::vector<double> best;       // least robustness of each generation (m)
  std::vector<Evaluated> points;  // every evaluated draw, in evaluation order
  int least = 0;                  // index in points of the least robust draw (the first of equals)
  std::vector<int> failures;      // indices in points of the draws with robustness <= threshold
  std::vector<int> mode;          // failure mode of each failure (cluster.h)
  int modes = 0;                  // number of failure modes
};

// Searches space for the least robust draws. The same options repeat it exactly.
Falsification Falsify(const Space& space, const Model& model, const FalsifyOptions& options);

}  // namespace saa::sim::rare
