// Stereo matcher benchmarks (DESIGN section 8: at 320x240, single-threaded, our
// census matcher should take at most the time of OpenCV StereoBM with window 11
// and 64 disparities). All three matchers see the same rendered pairs: the tree-
// approach world through the M100's front, left and right pairs with the tree 2, 4
// and 7 m away (tests/bench/tree_frames.h), and are scored against ground-truth
// disparity f b / Z from the depth buffer (core/stereo/score.h). Times are per pair.
// Before the benchmarks, the program prints the scores of each frame side by side.
//
// stereo/census_bm also reports ratio_vs_bm: its median wall time per pair over
// StereoBM's, measured alternately in the same run (and ratio_vs_bm_cpu, the
// same in thread CPU time, steadier when other jobs share the cores).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/stereo/block_matcher.h"
#include "core/stereo/score.h"
#include "tests/bench/tree_frames.h"

namespace {

constexpr int kNumDisparities = 64;  // the paper's D

const std::vector<saa::bench::StereoFrame>& Frames() {
  static const std::vector<saa::bench::StereoFrame> frames = saa::bench::RenderTreeFrames();
  return frames;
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

// The timed loop runs our matcher alone. For ratio_vs_bm, an untimed second
// phase then alternates one of our pairs with one StereoBM pair, as many times
// as the loop ran, so both medians see the same load on the shared machine.
void CensusBm(benchmark::State& state) {
  cv::setNumThreads(1);
  saa::stereo::CensusMatcher matcher;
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
  auto bm = MakeBm();
  cv::Mat bm_disparity;
  std::vector<double> ours, theirs, ours_cpu, theirs_cpu;
  for (size_t i = 0; i < t.size(); ++i) {
    const auto& f = frames[i % frames.size()];
    auto t0 = std::chrono::steady_clock::now();
    double c0 = ThreadCpuMs();
    matcher.Compute(f.left, f.right, disparity);
    ours_cpu.push_back(ThreadCpuMs() - c0);
    ours.push_back(MsSince(t0));
    t0 = std::chrono::steady_clock::now();
    c0 = ThreadCpuMs();
    bm->compute(f.left, f.right, bm_disparity);
    theirs_cpu.push_back(ThreadCpuMs() - c0);
    theirs.push_back(MsSince(t0));
  }
  SetScores(state, disparities, Median(t));
  state.counters["census_ms"] = Median(census);
  state.counters["match_ms"] = Median(match);
  state.counters["bm_ms"] = Median(theirs);
  state.counters["ratio_vs_bm"] = Median(ours) / Median(theirs);              // wall time
  state.counters["ratio_vs_bm_cpu"] = Median(ours_cpu) / Median(theirs_cpu);  // thread CPU time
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
}
void OpenCvBm(benchmark::State& state) { OpenCv(state, MakeBm()); }
void OpenCvSgbm(benchmark::State& state) { OpenCv(state, MakeSgbm()); }

BENCHMARK(CensusBm)->Name("stereo/census_bm")->Unit(benchmark::kMillisecond);
BENCHMARK(OpenCvBm)->Name("stereo/opencv_bm")->Unit(benchmark::kMillisecond);
BENCHMARK(OpenCvSgbm)->Name("stereo/opencv_sgbm")->Unit(benchmark::kMillisecond);

// The per-frame accuracy table: ours, StereoBM and StereoSGBM side by side.
void PrintScoreTable() {
  cv::setNumThreads(1);
  saa::stereo::CensusMatcher ours;
  auto bm = MakeBm();
  auto sgbm = MakeSgbm();
  std::printf("%-10s | %26s | %26s | %26s\n", "frame", "census bad1/bad2/dens/epe", "StereoBM", "StereoSGBM");
  for (const auto& f : Frames()) {
    std::printf("%-10s", f.name.c_str());
    for (const cv::Mat1f& d : {ours.Compute(f.left, f.right), Bm(*bm, f), Bm(*sgbm, f)}) {
      const auto s = saa::stereo::ScoreDisparity(d, f.gt, {0, kNumDisparities});
      std::printf(" | %5.2f %5.2f %5.1f%% %5.2f   ", s.bad1_pct, s.bad2_pct, s.density_pct, s.epe_px);
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  PrintScoreTable();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
