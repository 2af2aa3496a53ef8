// The space a rare-event search draws from, and the model it evaluates there.
//
// An encounter's drawn parameters are a distribution: each range uniform on
// [lo, hi], each choice one of its options with the option's probability. The
// engine works in the normalised space: a draw's continuous part u lies in [0,1]^n
// (u_i = 0 at lo, 1 at hi), its discrete part k holds one option index per choice.
// A run's robustness is a continuous number: its minimum clearance (m), 0 at
// collision and below at penetration; the event of interest is robustness <=
// threshold.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace saa::sim::rare {

struct Range {
  std::string key;      // names the parameter in messages
  double lo = 0, hi = 1;  // drawn uniformly on [lo, hi]; lo < hi
};

struct Choice {
  std::string key;        // names the parameter in messages
  std::vector<double> p;  // option i drawn with probability p[i]; p >= 0, sum 1
};

struct Space {
  std::vector<Range> ranges;    // the continuous draws: at least one
  std::vector<Choice> choices;  // the discrete draws: may be none
};

struct Draw {
  std::vector<double> u;  // one per range, in [0, 1]
  std::vector<int> k;     // one option index per choice
  uint64_t seed = 0;      // DrawSeed(the search's seed, this draw's index): seeds the run
};

// Evaluates a whole batch at once (a generation or a level flies as one parallel
// batch) and returns one robustness per draw, in order; NaN is refused.
using Model = std::function<std::vector<double>(const std::vector<Draw>& batch)>;

// Throws InputError naming what is wrong: no range, a range of zero width or
// reversed or not finite, a choice without options or whose probabilities are
// negative or do not sum to 1.
void CheckSpace(const Space& space);

// The seed of the index-th draw of a search or estimate seeded with seed: the
// SplitMix64 finaliser (Steele, Lea, Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014) of seed and index, so neighbouring draws are unrelated.
uint64_t DrawSeed(uint64_t seed, uint64_t index);

// A draw's values in the ranges' units: lo + u (hi - lo).
std::vector<double> Values(const Space& space, const Draw& draw);

// The model's robustness of batch; throws std::runtime_error when it returns the
// wrong count or a NaN (naming the draw).
std::vector<double> Evaluate(const Model& model, const std::vector<Draw>& batch);

// The strata of the choices: every combination of options with positive
// probability, in lexicographic order, with its probability (the product).
struct Stratum {
  std::vector<int> k;  // one option per choice
  double weight = 1;   // its probability
};
std::vector<Stratum> Strata(const Space& space);

}  // namespace saa::sim::rare
