#include "core/saa/pipeline.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/geometry/frames.h"
#include "core/stereo/reproject.h"
#include "core/util/stopwatch.h"

namespace saa {

// Stereo threads 1 .. n-1, started with the pipeline: each waits for a Match, does its
// share and reports back. One condition variable each way; no allocation per Match.
struct Pipeline::Workers {
  std::mutex mutex;
  std::condition_variable start, done;
  const std::vector<StereoImages>* pairs = nullptr;  // the Match being worked on
  long generation = 0;                               // Matches handed out so far
  int running = 0;                                   // workers still on the current one
  bool stop = false;
  std::vector<std::exception_ptr> errors;            // by thread, from the current Match
  std::vector<std::thread> threads;

  Workers(Pipeline& pipe, size_t n) : errors(n) {
    try {
      for (size_t k = 1; k < n; ++k) threads.emplace_back([this, &pipe, k] { Loop(pipe, k); });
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
  void Loop(Pipeline& pipe, size_t k) {
    long seen = 0;
    while (true) {
      const std::vector<StereoImages>* job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        start.wait(lock, [&] { return stop || generation != seen; });
        if (stop) return;
        seen = generation;
        job = pairs;
      }
      std::exception_ptr error;
      try {
        pipe.MatchShare(k, *job);
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      errors[k] = error;
      if (--running == 0) done.notify_one();
    }
  }
  // Runs share 0 in the calling thread beside the workers' shares; rethrows the
  // first error by thread.
  void Run(Pipeline& pipe, const std::vector<StereoImages>& job) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      pairs = &job;
      running = static_cast<int>(threads.size());
      ++generation;
    }
    start.notify_all();
    try {
      pipe.MatchShare(0, job);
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

Pipeline::~Pipeline() = default;

Pipeline::Pipeline(std::vector<geometry::StereoRig> rigs, const SaaParams& params, const MatcherFactory& make_matcher)
    : rigs_(std::move(rigs)), params_(params), temporal_(params.temporal) {
  if (params_.threads < 1) throw std::invalid_argument("SaaParams.threads must be >= 1");
  // More threads than pairs would idle.
  const int n = std::max(1, std::min<int>(params_.threads, static_cast<int>(rigs_.size())));
  for (int i = 0; i < n; ++i) {
    matchers_.push_back(make_matcher ? make_matcher() : std::make_unique<stereo::CensusMatcher>(params_.stereo));
  }
  thread_times_.resize(matchers_.size());
  (void)grid::MakeGridLayout(params_.grid);  // validates
  if (params_.mode == SaaMode::kPredictive) {
    predict::PredictiveParams p = params_.predict;
    p.min_altitude_m = params_.min_altitude_m;
    predictive_.emplace(rigs_, p);
  }
  if (matchers_.size() > 1) workers_ = std::make_unique<Workers>(*this, matchers_.size());
}

Eigen::Isometry3d Pipeline::GridFrame(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(geometry::YawOf(R_WB), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WG.translation() = p_WB;
  return X_WG;
}

std::vector<cv::Mat1f>& Pipeline::Match(const std::vector<StereoImages>& pairs, StageTimes* times) {
  if (pairs.size() != rigs_.size()) {
    throw std::invalid_argument("Pipeline: " + std::to_string(pairs.size()) + " image pairs for " +
                                std::to_string(rigs_.size()) + " rigs");
  }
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

void Pipeline::MatchShare(size_t k, const std::vector<StereoImages>& pairs) {
  thread_times_[k] = {};
  for (size_t i = k; i < pairs.size(); i += matchers_.size()) {
    matchers_[k]->Compute(pairs[i].left, pairs[i].right, disparities_[i]);
    thread_times_[k].census_ms += matchers_[k]->last_times().census_ms;
    thread_times_[k].match_ms += matchers_[k]->last_times().match_ms;
  }
}

const std::vector<Eigen::Vector3d>& Pipeline::PointsInGrid(const std::vector<cv::Mat1f>& disparities,
                                                           const Eigen::Matrix3d& R_WB) {
  const Eigen::Matrix3d R_GB = GridFrame(R_WB, Eigen::Vector3d::Zero()).linear().transpose() * R_WB;
  std::vector<Eigen::Vector3d>& pts = points_;
  pts.clear();  // keeps the capacity
  for (size_t i = 0; i < rigs_.size(); ++i) {
    // p_G = R_GB (p_BC + R_BC p_C): the rig's left camera pose in B, rotated into G.
    Eigen::Isometry3d X_GC = rigs_[i].X_BL;
    X_GC.linear() = R_GB * rigs_[i].X_BL.linear();
    X_GC.translation() = R_GB * rigs_[i].X_BL.translation();
    stereo::AppendPoints(disparities[i], rigs_[i].camera, rigs_[i].baseline_m, X_GC, pts,
                         params_.grid.outer_range_m);
  }
  return pts;
}

const Decision& Pipeline::Process(const FrameInput& in) {
  StageTimes times;
  const std::vector<cv::Mat1f>& disparities = Match(in.pairs, &times);
  return Decide(disparities, in, times);
}

const Decision& Pipeline::Decide(const std::vector<cv::Mat1f>& disparities, const FrameInput& in,
                                 StageTimes times) {
  Decision& out = decision_;
  out.X_WG = GridFrame(in.R_WB, in.p_WB);

  Stopwatch clock;
  const std::vector<Eigen::Vector3d>& points = PointsInGrid(disparities, in.R_WB);
  out.num_points = static_cast<int>(points.size());
  // Step 2: the OG of this frame and its connected-component filter.
  const double points_ms = clock.Lap();
  grid::GridFrameTimes grid_times;
  grid::BuildGridFrame(points, -in.altitude_m, params_.grid, params_.cc, out.grid, cc_work_, &grid_times);
  times.og_ms = points_ms + grid_times.og_ms;
  times.cc_ms = grid_times.cc_ms;
  clock.Restart();

  // Frame n-1's G seen from frame n's G (for the ego-motion option).
  const Eigen::Isometry3d X_GnGp = out.X_WG.inverse() * previous_X_WG_;
  temporal_.Update(out.grid.objects_G, X_GnGp, out.temporal);
  previous_X_WG_ = out.X_WG;
  times.temporal_ms = clock.Lap();

  if (predictive_) {
    // The probable cells (cc.kept and the temporal filter's verdicts share one order).
    probable_cells_.clear();
    for (size_t i = 0; i < out.temporal.probable.size(); ++i) {
      if (out.temporal.probable[i]) probable_cells_.push_back(out.grid.cc.kept[i]);
    }
    predict::PredictiveInput pin;
    pin.t_s = in.t_s;
    pin.probable_cells = probable_cells_;
    pin.layout = &out.grid.grid.layout;
    pin.X_WG = out.X_WG;
    pin.R_WB = in.R_WB;
    pin.p_WB = in.p_WB;
    pin.v_WB_W = in.v_WB_W;
    pin.waypoint_W = in.waypoint_W;
    pin.altitude_m = in.altitude_m;
    pin.flown_reference = in.flown_reference;
    pin.resume_speed_mps = in.cruise_speed_mps;
    if (!out.predictive) out.predictive.emplace();
    predictive_->Step(pin, *out.predictive);
    out.avoid.kind = out.predictive->kind;
    out.avoid.search_case = 0;
    out.avoid.threats.clear();
    out.avoid.radius_m = params_.predict.threat.bubble_radius_m;
    out.setpoint_W = out.predictive->setpoint_W;
    out.avoid.setpoint_G = out.X_WG.inverse() * out.setpoint_W;
    times.avoid_ms = clock.Lap();
    out.times = times;
    return out;
  }
  const Eigen::Vector3d waypoint_G = out.X_WG.inverse() * in.waypoint_W;
  avoid::AvoidParams avoid_params = params_.avoid;
  avoid_params.floor_z_G = params_.min_altitude_m - in.altitude_m;
  avoid::DecideAvoid(out.temporal.probable_objects_G, waypoint_G, avoid_params, out.avoid, avoid_work_);
  out.setpoint_W = out.X_WG * out.avoid.setpoint_G;
  times.avoid_ms = clock.Lap();
  out.times = times;
  return out;
}

}  // namespace saa
