// Stereo matcher benchmarks: at 320x240, single-threaded, our census matcher
// (Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision
// for Drones") against OpenCV StereoBM with window 11 and 64 disparities, on each
// kernel path (AVX-512, AVX2, scalar, and auto = the best this CPU runs; a path
// the CPU lacks is skipped with the reason). All matchers see the same rendered pairs: the tree-
// approach world through the M100's front, left and right pairs with the tree 2, 4
// and 7 m away (tests/bench/tree_frames.h), and are scored against ground-truth
// disparity f b / Z from the depth buffer (core/stereo/score.h). Times are per pair.
// Before the benchmarks, the program prints the scores of each frame side by side.
//
// Every benchmark reports ratio_vs_bm: its median wall time per pair over
// StereoBM's, measured alternately in the same run (and ratio_vs_bm_cpu, the
// same in thread CPU time, steadier when other jobs share the cores).
//
// Before the timings the program prints, per frame, how many matchable pixels
// each post-processing check rejects, and how many of those the raw winner had
// right; then the scores of today's defaults beside the former ones (FormerParams).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "core/stereo/block_matcher.h"
#include "core/stereo/score.h"
#include "sim/saa/noise.h"
#include "tests/bench/tree_frames.h"

namespace {

constexpr int kNumDisparities = 64;  // the paper's D

const std::vector<saa::bench::StereoFrame>& Frames() {
  static const std::vector<saa::bench::StereoFrame> frames = saa::bench::RenderTreeFrames();
  return frames;
}

// The same frames under the noisy_tree scenario's sensor noise (Gaussian, 2 grey
// levels, seeded), for the accuracy tables only: a density option must not make
// noise match.
const std::vector<saa::bench::StereoFrame>& NoisyFrames() {
  static const std::vector<saa::bench::StereoFrame> frames = [] {
    std::vector<saa::bench::StereoFrame> out = Frames();
    std::mt19937_64 rng(7);
    for (auto& f : out) {
      f.left = f.left.clone();
      f.right = f.right.clone();
      saa::sim::AddImageNoise(f.left, 2.0, rng);
      saa::sim::AddImageNoise(f.right, 2.0, rng);
    }
    return out;
  }();
  return frames;
}

// The former defaults, for comparison: texture threshold 2.0 and no mean-cost test.
saa::stereo::MatcherParams FormerParams() {
  saa::stereo::MatcherParams p;
  p.texture_min_grad = 2.0;
  p.mean_cost_check = false;
  return p;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

cv::Ptr<cv::StereoBM> MakeBm() { return cv::StereoBM::create(kNumDisparities, 11); }

cv::Ptr<cv::StereoSGBM> MakeSgbm() {
  const int block = 5;  // small window: the smoothness terms do the aggregation
  // OpenCV's documented choice: P1 = 8 * channels * block^2, P2 = 32 * channels * block^2.
  return cv::StereoSGBM::create(0, kNumDisparities, block, 8 * block * block, 32 * block * block,
                                /*disp12MaxDiff=*/1, /*preFilterCap=*/63, /*uniquenessRatio=*/10);
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// This thread's CPU time [ms]: unlike wall time, it leaves out the time other
// processes on the shared machine hold the core.
double ThreadCpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// Mean scores over the frames of one disparity image per frame.
saa::stereo::DisparityScore MeanScore(const std::vector<cv::Mat1f>& disparities) {
  saa::stereo::DisparityScore mean;
  for (size_t i = 0; i < disparities.size(); ++i) {
    const auto s = saa::stereo::ScoreDisparity(disparities[i], Frames()[i].gt, {0, kNumDisparities});
    mean.bad1_pct += s.bad1_pct / disparities.size();
    mean.bad2_pct += s.bad2_pct / disparities.size();
    mean.density_pct += s.density_pct / disparities.size();
    mean.epe_px += s.epe_px / disparities.size();
  }
  return mean;
}

void SetScores(benchmark::State& state, const std::vector<cv::Mat1f>& disparities, double ms_per_pair) {
  const saa::stereo::DisparityScore s = MeanScore(disparities);
  state.counters["bad1_pct"] = s.bad1_pct;
  state.counters["density_pct"] = s.density_pct;
  state.counters["epe_px"] = s.epe_px;
  state.counters["ms_per_pair"] = ms_per_pair;
}

cv::Mat1f Bm(cv::StereoMatcher& m, const saa::bench::StereoFrame& f) {
  cv::Mat disp16;
  m.compute(f.left, f.right, disp16);
  return saa::stereo::DisparityFromFixedPoint16(disp16);
}

// Medians of `ours` over StereoBM per pair, alternating one pair each `n` times
// so both see the same load on the shared machine: {wall ratio, CPU ratio, BM ms}.
template <typename F>
std::array<double, 3> RatioVsBm(F&& ours, size_t n) {
  const auto& frames = Frames();
  auto bm = MakeBm();
  cv::Mat bm_disparity;
  std::vector<double> o, t, oc, tc;
  for (size_t i = 0; i < n; ++i) {
    const auto& f = frames[i % frames.size()];
    auto t0 = std::chrono::steady_clock::now();
    double c0 = ThreadCpuMs();
    ours(f);
    oc.push_back(ThreadCpuMs() - c0);
    o.push_back(MsSince(t0));
    t0 = std::chrono::steady_clock::now();
    c0 = ThreadCpuMs();
    bm->compute(f.left, f.right, bm_disparity);
    tc.push_back(ThreadCpuMs() - c0);
    t.push_back(MsSince(t0));
  }
  return {Median(o) / Median(t), Median(oc) / Median(tc), Median(t)};
}

void SetRatio(benchmark::State& state, const std::array<double, 3>& r) {
  state.counters["ratio_vs_bm"] = r[0];      // wall time
  state.counters["ratio_vs_bm_cpu"] = r[1];  // thread CPU time
  state.counters["bm_ms"] = r[2];
}

// The timed loop runs our matcher alone; an untimed second phase then gives
// ratio_vs_bm, with as many pairs as the loop ran.
void CensusBm(benchmark::State& state, saa::stereo::SimdPath path, saa::stereo::MatcherParams params = {}) {
  if (!saa::stereo::SimdPathSupported(path)) {
    state.SkipWithError(("this CPU lacks " + saa::stereo::SimdPathRequirement(path)).c_str());
    return;
  }
  cv::setNumThreads(1);
  params.simd = path;
  saa::stereo::CensusMatcher matcher(params);
  const auto& frames = Frames();
  std::vector<cv::Mat1f> disparities(frames.size());
  cv::Mat1f disparity;
  std::vector<double> t, census, match;
  size_t k = 0;
  for (auto _ : state) {
    const auto& f = frames[k++ % frames.size()];
    const auto t0 = std::chrono::steady_clock::now();
    matcher.Compute(f.left, f.right, disparity);
    t.push_back(MsSince(t0));
    census.push_back(matcher.last_times().census_ms);
    match.push_back(matcher.last_times().match_ms);
    benchmark::DoNotOptimize(disparity.data);
  }
  for (size_t i = 0; i < frames.size(); ++i) disparities[i] = matcher.Compute(frames[i].left, frames[i].right);
  SetScores(state, disparities, Median(t));
  state.counters["census_ms"] = Median(census);
  state.counters["match_ms"] = Median(match);
  SetRatio(state,
           RatioVsBm([&](const saa::bench::StereoFrame& f) { matcher.Compute(f.left, f.right, disparity); }, t.size()));
  state.SetLabel(std::string(matcher.kernel_name()));
}

// An OpenCV matcher on the frames, timed per pair and scored like ours.
void OpenCv(benchmark::State& state, cv::Ptr<cv::StereoMatcher> matcher) {
  cv::setNumThreads(1);
  cv::Mat disp16;
  std::vector<double> t;
  size_t k = 0;
  for (auto _ : state) {
    const auto& f = Frames()[k++ % Frames().size()];
    const auto t0 = std::chrono::steady_clock::now();
    matcher->compute(f.left, f.right, disp16);
    t.push_back(MsSince(t0));
    benchmark::DoNotOptimize(disp16.data);
  }
  std::vector<cv::Mat1f> d;
  for (const auto& f : Frames()) d.push_back(Bm(*matcher, f));
  SetScores(state, d, Median(t));
  SetRatio(state,
           RatioVsBm([&](const saa::bench::StereoFrame& f) { matcher->compute(f.left, f.right, disp16); }, t.size()));
}
void OpenCvBm(benchmark::State& state) { OpenCv(state, MakeBm()); }
void OpenCvSgbm(benchmark::State& state) { OpenCv(state, MakeSgbm()); }

using saa::stereo::SimdPath;
BENCHMARK_CAPTURE(CensusBm, avx512, SimdPath::kAvx512)->Name("stereo/census_bm_avx512")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(CensusBm, avx2, SimdPath::kAvx2)->Name("stereo/census_bm_avx2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(CensusBm, scalar, SimdPath::kScalar)->Name("stereo/census_bm_scalar")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(CensusBm, auto, SimdPath::kAuto) -> Name("stereo/census_bm") -> Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(CensusBm, former, SimdPath::kAuto, FormerParams())
    ->Name("stereo/census_bm_former")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(OpenCvBm)->Name("stereo/opencv_bm")->Unit(benchmark::kMillisecond);
BENCHMARK(OpenCvSgbm)->Name("stereo/opencv_sgbm")->Unit(benchmark::kMillisecond);

// The per-frame accuracy table: ours (today's defaults and the former ones: texture
// 2.0, no mean-cost test), StereoBM and StereoSGBM side by side, then the means.
void PrintScoreTable(const std::vector<saa::bench::StereoFrame>& frames, const char* title) {
  cv::setNumThreads(1);
  saa::stereo::CensusMatcher ours, former(FormerParams());
  auto bm = MakeBm();
  auto sgbm = MakeSgbm();
  std::printf("%s\n%-10s | %26s | %26s | %26s | %26s\n", title, "frame", "census bad1/bad2/dens/epe", "census former defaults",
              "StereoBM", "StereoSGBM");
  std::vector<cv::Mat1f> all[4];
  for (const auto& f : frames) {
    std::printf("%-10s", f.name.c_str());
    const cv::Mat1f d[4] = {ours.Compute(f.left, f.right), former.Compute(f.left, f.right), Bm(*bm, f), Bm(*sgbm, f)};
    for (int i = 0; i < 4; ++i) {
      all[i].push_back(d[i]);
      const auto s = saa::stereo::ScoreDisparity(d[i], f.gt, {0, kNumDisparities});
      std::printf(" | %5.2f %5.2f %5.1f%% %5.2f   ", s.bad1_pct, s.bad2_pct, s.density_pct, s.epe_px);
    }
    std::printf("\n");
  }
  std::printf("%-10s", "mean");
  for (int i = 0; i < 4; ++i) {
    const auto s = MeanScore(all[i]);
    std::printf(" | %5.2f %5.2f %5.1f%% %5.2f   ", s.bad1_pct, s.bad2_pct, s.density_pct, s.epe_px);
  }
  std::printf("\n\n");
  std::fflush(stdout);
}

// Which post-processing step rejects what: over the frames' matchable pixels
// (ground truth in [0, D)) that the raw winner (every check off) estimates, the
// share each check rejects on its own, the share of those the raw winner had
// right (|d - d_gt| <= 1: good pixels lost), and the share only that check
// rejects with the others on (the density dropping it would give back).
void PrintRejectionTable() {
  cv::setNumThreads(1);
  using saa::stereo::MatcherParams;
  constexpr int kChecks = 4;
  MatcherParams raw_p;
  raw_p.lr_check = raw_p.texture_check = raw_p.uniqueness_check = raw_p.mean_cost_check = false;
  auto with = [](MatcherParams p, int check, bool on) {
    (check == 0   ? p.lr_check
     : check == 1 ? p.texture_check
     : check == 2 ? p.uniqueness_check
                  : p.mean_cost_check) = on;
    return p;
  };
  const char* names[kChecks] = {"left-right", "texture", "uniqueness", "mean cost"};
  long matchable = 0, raw_valid = 0, raw_good = 0, rejected[kChecks] = {}, rejected_good[kChecks] = {},
       only[kChecks] = {}, only_good[kChecks] = {};
  saa::stereo::CensusMatcher raw(raw_p), full;
  for (const auto& f : Frames()) {
    const cv::Mat1f r = raw.Compute(f.left, f.right), a = full.Compute(f.left, f.right);
    cv::Mat1f alone[kChecks], others[kChecks];
    for (int c = 0; c < kChecks; ++c) {
      alone[c] = saa::stereo::CensusMatcher(with(raw_p, c, true)).Compute(f.left, f.right);
      others[c] = saa::stereo::CensusMatcher(with(MatcherParams{}, c, false)).Compute(f.left, f.right);
    }
    for (int y = 0; y < r.rows; ++y)
      for (int x = 0; x < r.cols; ++x) {
        const float gt = f.gt(y, x);
        if (!(gt > 0 && gt < kNumDisparities)) continue;
        ++matchable;
        if (!saa::stereo::IsValidDisparity(r(y, x))) continue;
        ++raw_valid;
        const bool good = std::abs(r(y, x) - gt) <= 1;
        raw_good += good;
        for (int c = 0; c < kChecks; ++c) {
          const bool rej = !saa::stereo::IsValidDisparity(alone[c](y, x));
          rejected[c] += rej;
          rejected_good[c] += rej && good;
          const bool rej_only =
              saa::stereo::IsValidDisparity(others[c](y, x)) && !saa::stereo::IsValidDisparity(a(y, x));
          only[c] += rej_only;
          only_good[c] += rej_only && good;
        }
      }
  }
  auto pct = [](long a, long b) { return b ? 100.0 * a / b : 0.0; };
  std::printf(
      "rejections over %ld matchable pixels; the raw winner estimates %.1f%% of them, %.1f%% of "
      "those within 1 px\n",
      matchable, pct(raw_valid, matchable), pct(raw_good, raw_valid));
  std::printf("%-11s | %18s | %18s | %24s\n", "check", "rejects (% of M)", "of those good (%)",
              "only it, others on (% M)");
  for (int c = 0; c < kChecks; ++c)
    std::printf("%-11s | %17.1f%% | %17.1f%% | %14.1f%% (%.0f%% good)\n", names[c], pct(rejected[c], matchable),
                pct(rejected_good[c], rejected[c]), pct(only[c], matchable), pct(only_good[c], only[c]));
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  PrintRejectionTable();
  PrintScoreTable(Frames(), "rendered frames");
  PrintScoreTable(NoisyFrames(), "the same with sensor noise (sigma 2 grey levels)");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
