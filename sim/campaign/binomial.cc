#include "sim/campaign/binomial.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saa::sim::stats {
namespace {

// ln C(n, k).
double LogChoose(int n, int k) { return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0); }

}  // namespace

Interval Wilson(int k, int n, double z) {
  if (n <= 0) return {0, 1};
  const double z2 = z * z;
  const double centre = (k + z2 / 2) / (n + z2);
  const double half = z * std::sqrt(static_cast<double>(k) * (n - k) / n + z2 / 4) / (n + z2);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

RiskRatio KatzRiskRatio(int k1, int n1, int k0, int n0, double z) {
  RiskRatio r;
  r.point = n1 > 0 && n0 > 0 && k0 > 0 ? (static_cast<double>(k1) / n1) / (static_cast<double>(k0) / n0)
                                       : std::numeric_limits<double>::quiet_NaN();
  double a = k1, m1 = n1, b = k0, m0 = n0;
  r.corrected = k1 == 0 || k0 == 0 || k1 == n1 || k0 == n0;
  if (r.corrected) {  // 0.5 in each of the four cells: each n grows by 1
    a += 0.5, b += 0.5, m1 += 1, m0 += 1;
  }
  const double ln_rr = std::log((a / m1) / (b / m0));
  const double se = std::sqrt(1 / a - 1 / m1 + 1 / b - 1 / m0);
  r.ci = {std::exp(ln_rr - z * se), std::exp(ln_rr + z * se)};
  return r;
}

double FisherGreater(int k0, int n0, int k1, int n1) {
  const int K = k0 + k1, N = n0 + n1;
  const double log_total = LogChoose(N, n1);
  double p = 0;
  for (int x = k1; x <= std::min(K, n1); ++x) {
    if (n1 - x > N - K) continue;  // impossible draw
    p += std::exp(LogChoose(K, x) + LogChoose(N - K, n1 - x) - log_total);
  }
  return std::min(1.0, p);
}

double McNemarGreater(int b, int c) {
  const int n = b + c;
  if (n == 0) return 1;
  double p = 0;
  for (int x = b; x <= n; ++x) p += std::exp(LogChoose(n, x) - n * std::log(2.0));
  return std::min(1.0, p);
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = (values.size() - 1) * std::clamp(p, 0.0, 100.0) / 100;
  const size_t i = static_cast<size_t>(std::floor(h));
  const size_t j = std::min(i + 1, values.size() - 1);
  return values[i] + (h - i) * (values[j] - values[i]);
}

}  // namespace saa::sim::stats
