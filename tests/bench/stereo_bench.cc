// Stereo matcher benchmarks (DESIGN section 8: at 320x240, single-threaded, our
// census matcher should take at most the time of OpenCV StereoBM with window 11
// and 64 disparities). All three matchers see the same synthetic pair: textured
// fronto-parallel planes at several disparities with sensor noise
// (tests/core/stereo/synthetic_pair.h), and are scored against its exact ground
// truth (core/stereo/score.h).
//
// stereo/census_bm also reports ratio_vs_bm: its median wall time per pair over
// StereoBM's, measured alternately in the same run (and ratio_vs_bm_cpu, the
// same in thread CPU time, steadier when other jobs share the cores).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/stereo/block_matcher.h"
#include "core/stereo/score.h"
#include "tests/core/stereo/synthetic_pair.h"

namespace {

using saa::stereo::testing::Layer;
using saa::stereo::testing::StereoPair;

constexpr int kNumDisparities = 64;  // the paper's D

const StereoPair& Scene() {
  static const StereoPair pair = [] {
    saa::stereo::testing::SceneParams s;
    s.noise_sigma = 2.0;  // grey levels: a rendered image plus mild sensor noise
    s.seed = 2026;
    return saa::stereo::testing::RenderScene(
        s, {Layer{8.0},                               // far background, everywhere
            Layer{19.5, 40, 30, 140, 130},            // plane at mid range
            Layer{33.25, 170, 60, 290, 200},          // nearer plane
            Layer{50.7, 100, 150, 180, 230, true}});  // nearest plane, low in view
  }();
  return pair;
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

void SetScores(benchmark::State& state, const cv::Mat1f& disparity, double ms_per_pair) {
  const saa::stereo::DisparityScore s =
      saa::stereo::ScoreDisparity(disparity, Scene().gt_disparity, {0, kNumDisparities});
  state.counters["bad1_pct"] = s.bad1_pct;
  state.counters["density_pct"] = s.density_pct;
  state.counters["epe_px"] = s.epe_px;
  state.counters["ms_per_pair"] = ms_per_pair;
}

// The timed loop runs our matcher alone. For ratio_vs_bm, an untimed second
// phase then alternates one of our pairs with one StereoBM pair, as many times
// as the loop ran, so both medians see the same load on the shared machine.
void CensusBm(benchmark::State& state) {
  cv::setNumThreads(1);
  saa::stereo::CensusMatcher matcher;
  cv::Mat1f disparity;
  std::vector<double> t, census, match;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    matcher.Compute(Scene().left, Scene().right, disparity);
    t.push_back(MsSince(t0));
    census.push_back(matcher.last_times().census_ms);
    match.push_back(matcher.last_times().match_ms);
    benchmark::DoNotOptimize(disparity.data);
  }
  auto bm = MakeBm();
  cv::Mat bm_disparity;
  std::vector<double> ours, theirs, ours_cpu, theirs_cpu;
  for (size_t i = 0; i < t.size(); ++i) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = ThreadCpuMs();
    matcher.Compute(Scene().left, Scene().right, disparity);
    ours_cpu.push_back(ThreadCpuMs() - c0);
    ours.push_back(MsSince(t0));
    t0 = std::chrono::steady_clock::now();
    c0 = ThreadCpuMs();
    bm->compute(Scene().left, Scene().right, bm_disparity);
    theirs_cpu.push_back(ThreadCpuMs() - c0);
    theirs.push_back(MsSince(t0));
  }
  SetScores(state, disparity, Median(t));
  state.counters["census_ms"] = Median(census);
  state.counters["match_ms"] = Median(match);
  state.counters["bm_ms"] = Median(theirs);
  state.counters["ratio_vs_bm"] = Median(ours) / Median(theirs);              // wall time
  state.counters["ratio_vs_bm_cpu"] = Median(ours_cpu) / Median(theirs_cpu);  // thread CPU time
  state.SetLabel(std::string(matcher.kernel_name()));
}

void OpenCvBm(benchmark::State& state) {
  cv::setNumThreads(1);
  auto bm = MakeBm();
  cv::Mat disp16;
  std::vector<double> t;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    bm->compute(Scene().left, Scene().right, disp16);
    t.push_back(MsSince(t0));
    benchmark::DoNotOptimize(disp16.data);
  }
  SetScores(state, saa::stereo::DisparityFromFixedPoint16(disp16), Median(t));
}

void OpenCvSgbm(benchmark::State& state) {
  cv::setNumThreads(1);
  auto sgbm = MakeSgbm();
  cv::Mat disp16;
  std::vector<double> t;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    sgbm->compute(Scene().left, Scene().right, disp16);
    t.push_back(MsSince(t0));
    benchmark::DoNotOptimize(disp16.data);
  }
  SetScores(state, saa::stereo::DisparityFromFixedPoint16(disp16), Median(t));
}

BENCHMARK(CensusBm)->Name("stereo/census_bm")->Unit(benchmark::kMillisecond);
BENCHMARK(OpenCvBm)->Name("stereo/opencv_bm")->Unit(benchmark::kMillisecond);
BENCHMARK(OpenCvSgbm)->Name("stereo/opencv_sgbm")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
