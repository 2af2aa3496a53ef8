// Robustness functions of [0,1]^n with a known answer, for the rare-event tests.
// Defined through x = Phi^-1(u), standard normal under the uniform u, so the
// probability of robustness <= 0 is exact: for s = sum x_i / sqrt(n) ~ N(0, 1),
//   linear  r = beta - s                 P = Phi(-beta)
//   series  r = min(beta - s, beta + s)  P = 2 Phi(-beta)  (two disjoint regions)
#pragma once

#include <openturns/DistFunc.hxx>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/rare/space.h"

namespace saa::sim::rare::test {

inline bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// n ranges [0, 1] named x0, x1, ...
inline Space Cube(int n) {
  Space s;
  for (int i = 0; i < n; ++i) s.ranges.push_back({std::string("x").append(std::to_string(i)), 0, 1});
  return s;
}

// s = sum Phi^-1(u_i) / sqrt(n); u is kept off 0 and 1, where Phi^-1 is infinite.
inline double StandardSum(const std::vector<double>& u) {
  double s = 0;
  for (double v : u) s += OT::DistFunc::qNormal(std::clamp(v, 1e-300, 1 - 1e-16));
  return s / std::sqrt(static_cast<double>(u.size()));
}

// Linear at probability p.
inline Model Linear(double p) {
  const double beta = -OT::DistFunc::qNormal(p);
  return [beta](const std::vector<Draw>& batch) {
    std::vector<double> r;
    for (const Draw& d : batch) r.push_back(beta - StandardSum(d.u));
    return r;
  };
}

// Series of two opposite half-spaces at probability p in all.
inline Model Series(double p) {
  const double beta = -OT::DistFunc::qNormal(p / 2);
  return [beta](const std::vector<Draw>& batch) {
    std::vector<double> r;
    for (const Draw& d : batch) {
      const double s = StandardSum(d.u);
      r.push_back(std::min(beta - s, beta + s));
    }
    return r;
  };
}

}  // namespace saa::sim::rare::test
