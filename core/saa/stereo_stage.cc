#include "core/saa/stereo_stage.h"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace saa {

// Threads 1 .. n-1, started with the stage: each waits for a Match, does its share and
// reports back. One condition variable each way; no allocation per Match.
struct StereoStage::Workers {
  std::mutex mutex;
  std::condition_variable start, done;
  std::span<const StereoImages> pairs;  // the Match being worked on
  long generation = 0;                  // Matches handed out so far
  int running = 0;                      // workers still on the current one
  bool stop = false;
  std::vector<std::exception_ptr> errors;  // by thread, from the current Match
  std::vector<std::thread> threads;

  Workers(StereoStage& stage, size_t n) : errors(n) {
    try {
      for (size_t k = 1; k < n; ++k) threads.emplace_back([this, &stage, k] { Loop(stage, k); });
    } catch (...) {
      Stop();  // the threads already started, before the error leaves the constructor
      throw;
    }
  }
  ~Workers() { Stop(); }
  void Stop() {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    start.notify_all();
    for (std::thread& t : threads) t.join();
  }
  void Loop(StereoStage& stage, size_t k) {
    long seen = 0;
    while (true) {
      std::span<const StereoImages> job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        start.wait(lock, [&] { return stop || generation != seen; });
        if (stop) return;
        seen = generation;
        job = pairs;
      }
      std::exception_ptr error;
      try {
        stage.MatchShare(k, job);
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      errors[k] = error;
      if (--running == 0) done.notify_one();
    }
  }
  // Runs share 0 in the calling thread beside the workers' shares; rethrows the first
  // error by thread.
  void Run(StereoStage& stage, std::span<const StereoImages> job) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      pairs = job;
      running = static_cast<int>(threads.size());
      ++generation;
    }
    start.notify_all();
    try {
      stage.MatchShare(0, job);
      errors[0] = nullptr;
    } catch (...) {
      errors[0] = std::current_exception();
    }
    std::unique_lock<std::mutex> lock(mutex);
    done.wait(lock, [&] { return running == 0; });
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  }
};

StereoStage::StereoStage(const MatcherFactory& make_matcher, int threads, int num_pairs) {
  if (threads < 1) throw std::invalid_argument("stereo threads must be >= 1, got " + std::to_string(threads));
  const int n = std::max(1, std::min(threads, num_pairs));
  for (int i = 0; i < n; ++i) matchers_.push_back(make_matcher());
  thread_times_.resize(matchers_.size());
  if (matchers_.size() > 1) workers_ = std::make_unique<Workers>(*this, matchers_.size());
}

StereoStage::~StereoStage() = default;

std::vector<cv::Mat1f>& StereoStage::Match(std::span<const StereoImages> pairs, stereo::StageTimes* times) {
  disparities_.resize(pairs.size());  // each keeps its storage: Compute reuses a right-sized image
  if (workers_) {
    workers_->Run(*this, pairs);
  } else {
    MatchShare(0, pairs);
  }
  if (times) {
    for (const stereo::StageTimes& t : thread_times_) {
      times->census_ms += t.census_ms;
      times->match_ms += t.match_ms;
    }
  }
  return disparities_;
}

void StereoStage::MatchShare(size_t k, std::span<const StereoImages> pairs) {
  thread_times_[k] = {};
  for (size_t i = k; i < pairs.size(); i += matchers_.size()) {
    matchers_[k]->Compute(pairs[i].left, pairs[i].right, disparities_[i]);
    thread_times_[k].census_ms += matchers_[k]->last_times().census_ms;
    thread_times_[k].match_ms += matchers_[k]->last_times().match_ms;
  }
}

std::span<const cv::Mat1f> OwnStereo::Disparities(const Frame& frame) {
  if (!frame.disparities.empty()) return frame.disparities;
  if (!stage_) {
    const stereo::MatcherParams p = params_;
    stage_ = std::make_unique<StereoStage>([p] { return std::make_unique<stereo::CensusMatcher>(p); }, threads_,
                                           static_cast<int>(frame.pairs.size()));
  }
  return stage_->Match(frame.pairs, nullptr);
}

}  // namespace saa
