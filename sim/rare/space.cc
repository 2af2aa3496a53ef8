#include "sim/rare/space.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/base/errors.h"

namespace saa::sim::rare {

void CheckSpace(const Space& space) {
  if (space.ranges.empty()) throw InputError("no range to draw: the space needs at least one continuous dimension");
  for (const Range& r : space.ranges) {
    std::ostringstream what;
    what << "range " << r.key << " [" << r.lo << ", " << r.hi << "]";
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) throw InputError(what.str() + " is not finite");
    if (r.lo == r.hi) throw InputError(what.str() + " has zero width");
    if (r.lo > r.hi) throw InputError(what.str() + " is reversed (lo > hi)");
  }
  for (const Choice& c : space.choices) {
    if (c.p.empty()) throw InputError("choice " + c.key + " has no option");
    double sum = 0;
    for (double p : c.p) {
      if (!(p >= 0)) throw InputError("choice " + c.key + " has a negative probability");
      sum += p;
    }
    if (std::abs(sum - 1) > 1e-9) {
      std::ostringstream what;
      what << "choice " << c.key << ": the probabilities sum to " << sum << ", not 1";
      throw InputError(what.str());
    }
  }
}

uint64_t DrawSeed(uint64_t seed, uint64_t index) {
  uint64_t z = seed + (index + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<double> Values(const Space& space, const Draw& draw) {
  std::vector<double> x(space.ranges.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const Range& r = space.ranges[i];
    x[i] = r.lo + draw.u[i] * (r.hi - r.lo);
  }
  return x;
}

std::vector<double> Evaluate(const Model& model, const std::vector<Draw>& batch) {
  std::vector<double> r = model(batch);
  if (r.size() != batch.size()) {
    throw std::runtime_error("the model returned " + std::to_string(r.size()) + " robustness values for " +
                             std::to_string(batch.size()) + " draws");
  }
  for (size_t i = 0; i < r.size(); ++i) {
    if (std::isnan(r[i])) throw std::runtime_error("the model returned NaN for draw " + std::to_string(i));
  }
  return r;
}

std::vector<Stratum> Strata(const Space& space) {
  std::vector<Stratum> strata{Stratum{}};
  for (const Choice& c : space.choices) {
    std::vector<Stratum> next;
    for (const Stratum& s : strata) {
      for (size_t i = 0; i < c.p.size(); ++i) {
        if (c.p[i] <= 0) continue;  // an option never drawn is no stratum
        Stratum t = s;
        t.k.push_back(static_cast<int>(i));
        t.weight *= c.p[i];
        next.push_back(t);
      }
    }
    strata = std::move(next);
  }
  return strata;
}

}  // namespace saa::sim::rare
