// Statistics of encounter campaigns: binomial rates with Wilson score intervals,
// the risk ratio with Katz's log interval, and one-sided exact tests for a rise in
// a failure count (Fisher's exact test for independent samples, the exact McNemar
// test for paired ones), plus linearly interpolated percentiles.
//
// Wilson, "Probable inference, the law of succession, and statistical inference",
// JASA 1927 (score interval); Katz, Baptista, Azen, Pike, "Obtaining confidence
// intervals for the risk ratio in cohort studies", Biometrics 1978 (log interval,
// eq. 2); Fisher, "Statistical Methods for Research Workers" (exact test of a 2x2
// table, hypergeometric tail); McNemar, "Note on the sampling error of the
// difference between correlated proportions", Psychometrika 1947 (exact form: a
// binomial tail on the discordant pairs).
#pragma once

#include <vector>

namespace saa::sim::stats {

constexpr double kZ95 = 1.96;  // two-sided 95 % normal quantile

struct Interval {
  double lo = 0, hi = 0;
};

// Wilson score interval of a proportion k/n: centre (k + z^2/2)/(n + z^2),
// half-width z sqrt(k(n-k)/n + z^2/4)/(n + z^2). n = 0 gives [0, 1].
Interval Wilson(int k, int n, double z = kZ95);

struct RiskRatio {
  double point = 0;        // (k1/n1)/(k0/n0); NaN when k0 = 0 (no risk to reduce) or an n is 0
  Interval ci;             // Katz: ln RR +- z sqrt(1/k1 - 1/n1 + 1/k0 - 1/n0), with 0.5 added
                           // to every cell of the 2x2 table when any cell is 0
  bool corrected = false;  // whether the 0.5 correction was applied
};
// k1 of n1 with the system (SAA on) against k0 of n0 without it. n1, n0 > 0.
RiskRatio KatzRiskRatio(int k1, int n1, int k0, int n0, double z = kZ95);

// One-sided Fisher exact test that k1/n1 is higher than k0/n0: with the margins
// fixed, P(X >= k1) for X hypergeometric (K = k0 + k1 successes among
// N = n0 + n1, n1 drawn).
double FisherGreater(int k0, int n0, int k1, int n1);

// One-sided exact McNemar test on paired runs: b pairs newly failing, c newly
// passing; P(X >= b) for X ~ Binomial(b + c, 1/2). 1 when b + c = 0.
double McNemarGreater(int b, int c);

// The p-th percentile (p in [0, 100]) of values, interpolating linearly between
// order statistics at rank (n - 1) p / 100. NaN when values is empty.
double Percentile(std::vector<double> values, double p);

}  // namespace saa::sim::stats
