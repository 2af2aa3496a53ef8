// The SAA pipeline and the closed loop:
//   saa/frame         Algorithm 1 for one frame of three rendered pairs, stereo included;
//   saa/after_stereo  the same from disparities to decision (reprojection, OG, CC,
//                     temporal filter, avoid);
//   sim/closed_loop_rtf  tree_approach in closed loop on one core (10 Hz, six views);
//   sim/closed_loop_rtf_predictive, sim/throw_rtf_predictive  the same with the predictive
//                     SAA, and thrown_box with it (20 Hz).
// Goals (reported, not asserted): after_stereo <= 1 ms; frame <= 3 x census_bm + 1 ms,
// with census_bm measured here on the same pairs (target_ms, ratio_vs_target);
// closed-loop real-time factor >= 3.
#include <chrono>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/saa/paper.h"
#include "core/saa/stereo_stage.h"
#include "sim/render/renderer.h"
#include "sim/world/rig_discovery.h"
#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace {

const std::string kSrc = SAA_SOURCE_DIR;

struct Frame {
  std::vector<saa::geometry::StereoRig> rigs;
  std::vector<saa::StereoImages> pairs;
  saa::Frame input;  // its rigs and pairs: the two above
};

// The M100 3 m before the tree (models/worlds/tree.xml), heading for a waypoint beyond it.
const Frame& TreeFrame() {
  static Frame f = [] {
    Frame out;
    saa::sim::ModelPtr m = saa::sim::LoadComposedModel(kSrc + "/models/worlds/tree.xml", kSrc + "/models/m100.xml");
    saa::sim::DataPtr d(mj_makeData(m.get()));
    const int body = mj_name2id(m.get(), mjOBJ_BODY, "m100");
    double* q = d->qpos + m->jnt_qposadr[m->body_jntadr[body]];
    q[0] = 3.0;
    q[2] = 2.0;
    mj_forward(m.get(), d.get());
    saa::sim::Renderer r(m.get());
    r.UpdateScene(d.get());
    for (const auto& b : saa::sim::DiscoverRigs(m.get(), body, r.width(), r.height())) {
      out.rigs.push_back(b.rig);
      out.pairs.push_back({r.RenderCamera(b.cam_l, false, false).gray.clone(),
                           r.RenderCamera(b.cam_r, false, false).gray.clone()});
    }
    out.input.p_WB = Eigen::Vector3d(3, 0, 2);
    out.input.flown.p = out.input.p_WB;
    out.input.waypoint_W = Eigen::Vector3d(10, 0, 2);
    out.input.altitude_m = 2.0;
    return out;
  }();
  f.input.rigs = f.rigs;
  f.input.pairs = f.pairs;
  return f;
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void SaaFrame(benchmark::State& state) {
  const Frame& f = TreeFrame();
  saa::StereoStage stereo([] { return std::make_unique<saa::stereo::CensusMatcher>(); }, 1, 3);
  saa::PaperAlgorithm paper(f.rigs, saa::PaperParams{});
  saa::Frame in = f.input;
  for (auto _ : state) {
    in.disparities = stereo.Match(f.pairs, nullptr);
    benchmark::DoNotOptimize(paper.Step(in));
  }
  // Baseline in the same run: census_bm on the same three pairs.
  saa::stereo::CensusMatcher matcher;
  cv::Mat1f d;
  const int n = 50;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    for (const auto& p : f.pairs) matcher.Compute(p.left, p.right, d);
  }
  const double census_bm_ms = MsSince(t0) / (n * f.pairs.size());
  const saa::FrontEndFrame& fe = paper.last_front_frame();
  state.counters["census_bm_ms"] = census_bm_ms;
  state.counters["target_ms"] = 3 * census_bm_ms + 1;
  state.counters["objects"] = static_cast<double>(fe.grid.objects_G.size());
  state.counters["points"] = fe.num_points;
  state.counters["og_ms"] = fe.times.og_ms;
}
BENCHMARK(SaaFrame)->Name("saa/frame")->Unit(benchmark::kMillisecond);

void SaaAfterStereo(benchmark::State& state) {
  const Frame& f = TreeFrame();
  saa::StereoStage stereo([] { return std::make_unique<saa::stereo::CensusMatcher>(); }, 1, 3);
  saa::PaperAlgorithm paper(f.rigs, saa::PaperParams{});
  saa::Frame in = f.input;
  const std::vector<cv::Mat1f> disparities = stereo.Match(f.pairs, nullptr);
  in.disparities = disparities;
  for (auto _ : state) benchmark::DoNotOptimize(paper.Step(in));
  const saa::FrontEndFrame& fe = paper.last_front_frame();
  const std::vector<saa::Column> columns = paper.columns();
  const std::vector<double> values = paper.Step(in).values;
  state.counters["points"] = fe.num_points;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].kind == saa::Column::Kind::kMs) state.counters[columns[i].name] = values[i];
  }
}
BENCHMARK(SaaAfterStereo)->Name("saa/after_stereo")->Unit(benchmark::kMillisecond);

// One scenario in closed loop, with overrides (`--set` form), on the calling core.
void ClosedLoopRtf(benchmark::State& state, const std::string& scenario,
                   const std::vector<std::string>& sets) {
  const saa::sim::Scenario sc = saa::sim::LoadScenario(kSrc + "/scenarios/" + scenario, sets);
  double sim_s = 0, wall_s = 0;
  nlohmann::json last;
  for (auto _ : state) {
    saa::sim::Simulation sim(sc);
    const auto t0 = std::chrono::steady_clock::now();
    const saa::sim::RunResult r = sim.Run();
    wall_s += MsSince(t0) / 1e3;
    sim_s += r.metrics["sim_time_s"].get<double>();
    last = r.metrics;
  }
  state.counters["real_time_factor"] = sim_s / wall_s;
  for (const char* stage : {"render", "census", "match", "og", "avoid"}) {
    state.counters[std::string(stage) + "_p50_ms"] = last["timing_ms"][stage]["p50"].get<double>();
  }
  state.counters["avoid_p95_ms"] = last["timing_ms"]["avoid"]["p95"].get<double>();
}
// The paper's SAA at 10 Hz, and the predictive one at 10 Hz (tree) and 20 Hz (throw):
// what the predictive stages cost in real-time factor ("avoid" is all of them).
BENCHMARK_CAPTURE(ClosedLoopRtf, paper, "tree_approach.yaml", {})
    ->Name("sim/closed_loop_rtf")->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(ClosedLoopRtf, predictive, "tree_approach.yaml", {"saa.algorithm=predictive"})
    ->Name("sim/closed_loop_rtf_predictive")->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(ClosedLoopRtf, throw_predictive, "thrown_box.yaml", {"saa.algorithm=predictive"})
    ->Name("sim/throw_rtf_predictive")->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
