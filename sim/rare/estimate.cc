#include "sim/rare/estimate.h"

#include <openturns/CompositeRandomVector.hxx>
#include <openturns/DistFunc.hxx>
#include <openturns/EvaluationImplementation.hxx>
#include <openturns/Function.hxx>
#include <openturns/LessOrEqual.hxx>
#include <openturns/Log.hxx>
#include <openturns/NAIS.hxx>
#include <openturns/Normal.hxx>
#include <openturns/RandomGenerator.hxx>
#include <openturns/SubsetSampling.hxx>
#include <openturns/ThresholdEvent.hxx>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "sim/base/errors.h"

namespace saa::sim::rare {
namespace {

constexpr double kZ95 = 1.96;  // two-sided 95 % normal quantile

// Thrown by the evaluation when a stratum would fly a level past max_levels.
struct LevelCap {};

// A stratum's run state, shared by the evaluation's copies (OpenTURNS clones
// functions it keeps).
struct StratumRun {
  const Model* model = nullptr;
  std::vector<int> k;         // the stratum's options
  double threshold = 0;       // m
  uint64_t seed = 0;          // the estimate's
  uint64_t* index = nullptr;  // the estimate's next run index, across strata
  int max_levels = 0;
  int levels = 0, runs = 0;
  int first_failures = 0, first_runs = 0;  // the first level's, for the unreached fallback
};

// g(x) = robustness(u = Phi(x)) - threshold, a whole sample as one batch.
class BatchEvaluation : public OT::EvaluationImplementation {
 public:
  BatchEvaluation(std::shared_ptr<StratumRun> run, int dim) : run_(std::move(run)), dim_(dim) {}
  BatchEvaluation* clone() const override { return new BatchEvaluation(*this); }
  OT::UnsignedInteger getInputDimension() const override { return dim_; }
  OT::UnsignedInteger getOutputDimension() const override { return 1; }
  OT::Point operator()(const OT::Point& x) const override { return OT::Point((*this)(OT::Sample(1, x))[0]); }
  OT::Sample operator()(const OT::Sample& x) const override {
    StratumRun& s = *run_;
    if (s.levels == s.max_levels) throw LevelCap{};
    std::vector<Draw> batch(x.getSize());
    for (OT::UnsignedInteger j = 0; j < x.getSize(); ++j) {
      for (int i = 0; i < dim_; ++i) batch[j].u.push_back(OT::DistFunc::pNormal(x(j, i)));
      batch[j].k = s.k;
      batch[j].seed = DrawSeed(s.seed, (*s.index)++);
    }
    const std::vector<double> r = Evaluate(*s.model, batch);
    OT::Sample g(x.getSize(), 1);
    for (OT::UnsignedInteger j = 0; j < x.getSize(); ++j) g(j, 0) = r[j] - s.threshold;
    if (s.levels == 0) {
      for (double v : r) s.first_failures += v <= s.threshold;
      s.first_runs = static_cast<int>(r.size());
    }
    ++s.levels;
    s.runs += static_cast<int>(r.size());
    return g;
  }

 private:
  std::shared_ptr<StratumRun> run_;
  int dim_ = 0;
};

// Silences OpenTURNS' log (NAIS warns of every mixture component it drops) for
// the estimate's lifetime.
class QuietLog {
 public:
  QuietLog() : flags_(OT::Log::Flags()) { OT::Log::Show(OT::Log::NONE); }
  ~QuietLog() { OT::Log::Show(flags_); }
  QuietLog(const QuietLog&) = delete;
  QuietLog& operator=(const QuietLog&) = delete;

 private:
  OT::Log::Severity flags_;
};

// Plain Monte Carlo on the first level: p = k / N and the variance whose 1.96
// sigma bound is the Clopper-Pearson 97.5 % upper bound.
void FirstLevelBound(const StratumRun& run, StratumEstimate* e) {
  const int k = run.first_failures, n = run.first_runs;
  e->probability = static_cast<double>(k) / n;
  const double hi = k == n ? 1.0 : OT::DistFunc::qBeta(k + 1, n - k, 0.975);
  e->variance = std::pow((hi - e->probability) / kZ95, 2);
  e->reached = false;
}

StratumEstimate EstimateStratum(const Space& space, const Model& model, const EstimateOptions& options,
                                const Stratum& stratum, uint64_t sampler_seed, uint64_t* index) {
  auto run = std::make_shared<StratumRun>();
  *run = {&model, stratum.k, options.threshold, options.seed, index, options.max_levels};
  const int dim = static_cast<int>(space.ranges.size());
  const OT::Function g(new BatchEvaluation(run, dim));
  const OT::ThresholdEvent event(OT::CompositeRandomVector(g, OT::RandomVector(OT::Normal(dim))), OT::LessOrEqual(),
                                 0.0);
  OT::RandomGenerator::SetSeed(static_cast<uint32_t>(sampler_seed));
  StratumEstimate e;
  e.stratum = stratum;
  try {
    if (options.estimator == Estimator::kNais) {
      OT::NAIS nais(event, options.rho);
      nais.setMaximumOuterSampling(1);
      nais.setBlockSize(options.level_size);
      nais.run();
      e.probability = nais.getResult().getProbabilityEstimate();
      e.variance = nais.getResult().getVarianceEstimate();
    } else {
      OT::SubsetSampling subset(event);
      subset.setConditionalProbability(options.rho);
      subset.setMaximumOuterSampling(1);
      subset.setBlockSize(options.level_size);
      subset.run();
      e.probability = subset.getResult().getProbabilityEstimate();
      e.variance = subset.getResult().getVarianceEstimate();
    }
  } catch (const LevelCap&) {
    FirstLevelBound(*run, &e);
  }
  e.runs = run->runs;
  e.levels = run->levels;
  return e;
}

void CheckOptions(const EstimateOptions& o) {
  if (!std::isfinite(o.threshold)) throw InputError("threshold is not finite");
  if (o.level_size < 2) throw InputError("level size " + std::to_string(o.level_size) + " is below 2 runs");
  if (!(o.rho > 0 && o.rho < 1)) throw InputError("rho " + std::to_string(o.rho) + " is not in (0, 1)");
  if (o.max_levels < 1) throw InputError("max levels " + std::to_string(o.max_levels) + " is below 1");
}

}  // namespace

Estimate EstimateProbability(const Space& space, const Model& model, const EstimateOptions& options) {
  CheckSpace(space);
  CheckOptions(options);
  const QuietLog quiet;
  Estimate est;
  est.estimator = options.estimator == Estimator::kNais ? "NAIS" : "SubsetSampling";
  uint64_t index = 0;
  double var = 0;
  const std::vector<Stratum> strata = Strata(space);
  for (size_t s = 0; s < strata.size(); ++s) {
    est.strata.push_back(EstimateStratum(space, model, options, strata[s], DrawSeed(~options.seed, s), &index));
    const StratumEstimate& e = est.strata.back();
    est.probability += e.stratum.weight * e.probability;
    var += e.stratum.weight * e.stratum.weight * e.variance;
    est.runs += e.runs;
  }
  const double sd = std::sqrt(var);
  est.lo = std::max(0.0, est.probability - kZ95 * sd);
  est.hi = std::min(1.0, est.probability + kZ95 * sd);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  est.cov = est.probability > 0 ? sd / est.probability : nan;
  est.mc_equivalent_runs = est.probability > 0 && sd > 0 ? (1 - est.probability) / (est.probability * est.cov * est.cov)
                                                         : nan;
  return est;
}

}  // namespace saa::sim::rare
