// Step 1's stereo for every pair of a frame: one matcher per stereo thread, the pairs
// spread over the threads (each with its own matcher), one disparity image per pair.
// The threads are started once with the stage and kept until it is destroyed.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "core/saa/algorithm.h"
#include "core/stereo/block_matcher.h"
#include "core/stereo/matcher.h"

namespace saa {

// Makes one stereo matcher: the stage makes one per stereo thread.
using MatcherFactory = std::function<std::unique_ptr<stereo::StereoMatcher>()>;

// Not copyable or movable: its threads work on its own members.
class StereoStage {
 public:
  // threads: pairs matched at once (1: all in the calling thread, as a batch of one
  // process per core wants; up to one per pair cuts a single run's latency; more than
  // num_pairs would idle). Throws std::invalid_argument for threads < 1.
  StereoStage(const MatcherFactory& make_matcher, int threads, int num_pairs);
  ~StereoStage();  // joins the threads
  StereoStage(const StereoStage&) = delete;
  StereoStage& operator=(const StereoStage&) = delete;

  // One disparity image per pair (kInvalidDisparity where none). The images are the
  // stage's own, reused from frame to frame: the next Match overwrites them. Callers may
  // edit them in place; clone what is to be kept. times: the stages summed over the pairs.
  std::vector<cv::Mat1f>& Match(std::span<const StereoImages> pairs, stereo::StageTimes* times);

 private:
  struct Workers;  // threads 1 .. n-1
  // Thread k's share: pairs k, k + n, ... with matcher k, its times summed.
  void MatchShare(size_t k, std::span<const StereoImages> pairs);

  std::vector<std::unique_ptr<stereo::StereoMatcher>> matchers_;  // one per thread
  std::vector<stereo::StageTimes> thread_times_;  // each thread's stage times in the last Match
  std::unique_ptr<Workers> workers_;              // null with one thread
  std::vector<cv::Mat1f> disparities_;            // Match's output, one per pair
};

// The disparities an algorithm decides on: the loop's when the frame has them, else its
// own census matcher's on the frame's images (made at the first such frame), as on a
// real drone whose frames carry images alone.
class OwnStereo {
 public:
  OwnStereo(const stereo::MatcherParams& params, int threads) : params_(params), threads_(threads) {}
  std::span<const cv::Mat1f> Disparities(const Frame& frame);

 private:
  stereo::MatcherParams params_;
  int threads_;
  std::unique_ptr<StereoStage> stage_;
};

}  // namespace saa
