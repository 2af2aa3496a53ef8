// Off-screen render cost: one 320x240 camera view, and one
// perception frame (a scene update and the six stereo views, gray only); and the
// failure taxonomy's visibility rays (sim/saa/taxonomy.h) for the three left views of a
// frame, against that frame's rendering timed in the same loop (ratio_vs_frame).
// The world is inline for now: a ground plane with 1 m render grid spacing and
// procedurally textured trees and crates around the drone.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <chrono>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "sim/render/gl_context.h"
#include "sim/render/renderer.h"
#include "sim/world/rig_discovery.h"
#include "sim/saa/taxonomy.h"

namespace saa::sim {
namespace {

// One tree and one crate in each stereo pair's view (front +x, left +y, right -y).
std::string WorldXml() {
  std::string objects;
  char buf[256];
  for (int i = 0; i < 3; ++i) {
    const double a = M_PI / 2 * (i == 2 ? -1 : i);  // view direction [rad]
    const double c = std::cos(a);
    const double s = std::sin(a);
    // tree 7 m out and 1 m to the view's left; crate 4 m out and 1.5 m to its right
    std::snprintf(buf, sizeof(buf),
                  R"(<geom type="cylinder" size="0.25 2.5" pos="%.3f %.3f 2.5" material="bark"/>)", 7 * c - s,
                  7 * s + c);
    objects += buf;
    std::snprintf(
        buf, sizeof(buf),
        R"(<geom type="box" size="0.5 0.5 0.5" pos="%.3f %.3f 0.5" euler="0 0 %d" material="crate"/>)",
        4 * c + 1.5 * s, 4 * s - 1.5 * c, 25 * i + 10);
    objects += buf;
  }
  return R"(
<mujoco model="render_bench">
  <compiler angle="degree"/>
  <visual>
    <global offwidth="320" offheight="240"/>
    <quality offsamples="0" shadowsize="0"/>
    <map znear="0.005" zfar="60"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>
  <!-- textures as in models/worlds/: random marks that census stereo can match, and
       no skybox (the sky is the clear colour; a skybox costs 1-2 ms more per view) -->
  <asset>
    <texture name="ground" type="2d" builtin="flat" rgb1="0.42 0.38 0.3" mark="random" random="0.45"
             markrgb="0.12 0.1 0.08" width="1024" height="1024"/>
    <material name="ground" texture="ground" texrepeat="1.5 1.5" specular="0"/>
    <texture name="bark" type="cube" builtin="flat" rgb1="0.45 0.32 0.2" mark="random" random="0.5"
             markrgb="0.12 0.08 0.05" width="256" height="256"/>
    <material name="bark" texture="bark" texuniform="true" texrepeat="3 3" specular="0"/>
    <texture name="crate" type="cube" builtin="checker" rgb1="0.7 0.5 0.3" rgb2="0.3 0.2 0.1"
             mark="random" random="0.3" markrgb="0.9 0.9 0.8" width="256" height="256"/>
    <material name="crate" texture="crate" texrepeat="2 2" specular="0"/>
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 30" dir="0.3 0.2 -1" diffuse="0.5 0.5 0.5" castshadow="false"/>
    <!-- render grid spacing 1 m: 0.1 m would cost about 5 ms more per view -->
    <geom name="ground" type="plane" size="60 60 1" material="ground"/>)" +
         objects + R"(
    <body name="drone" pos="0 0 1.5">
      <freejoint/>
      <geom type="box" size="0.11 0.11 0.05" group="3"/>
      <geom type="cylinder" size="0.17 0.012" pos="0.23 0.23 0.05" group="3"/>
      <camera name="front_l" pos="0.13 0.075 0" xyaxes="0 -1 0 0 0 1" fovy="73.74"/>
      <camera name="front_r" pos="0.13 -0.075 0" xyaxes="0 -1 0 0 0 1" fovy="73.74"/>
      <camera name="left_l" pos="-0.075 0.13 0" xyaxes="1 0 0 0 0 1" fovy="73.74"/>
      <camera name="left_r" pos="0.075 0.13 0" xyaxes="1 0 0 0 0 1" fovy="73.74"/>
      <camera name="right_l" pos="0.075 -0.13 0" xyaxes="-1 0 0 0 0 1" fovy="73.74"/>
      <camera name="right_r" pos="-0.075 -0.13 0" xyaxes="-1 0 0 0 0 1" fovy="73.74"/>
    </body>
  </worldbody>
</mujoco>)";
}

// The compiled world, its state and renderer, built once for all benchmarks.
struct World {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::unique_ptr<Renderer> renderer;
  std::vector<RigBinding> rigs;

  World() {
    const std::string xml = WorldXml();
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    mj_makeEmptyFileVFS(vfs.get(), "world.xml", static_cast<int>(xml.size()));
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "world.xml")], xml.data(), xml.size());
    char error[1000] = "";
    m = mj_loadXML("world.xml", vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    if (m == nullptr) throw std::runtime_error(std::string("render_bench world: ") + error);
    d = mj_makeData(m);
    mj_forward(m, d);
    renderer = std::make_unique<Renderer>(m);
    rigs = DiscoverRigs(m, mj_name2id(m, mjOBJ_BODY, "drone"), renderer->width(), renderer->height());
  }
};

World& TheWorld() {
  static World w;
  return w;
}

void BM_View(benchmark::State& state) {
  World& w = TheWorld();
  w.renderer->UpdateScene(w.d);
  for (auto _ : state) {
    RenderedView v = w.renderer->RenderCamera(w.rigs[0].cam_l, false, false);
    benchmark::DoNotOptimize(v.gray.data);
  }
}
// Wall-clock time: llvmpipe rasterises on its own thread(s), so the calling
// thread's CPU time misses most of the work.
BENCHMARK(BM_View)->Name("render/view")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SixViews(benchmark::State& state) {
  World& w = TheWorld();
  for (auto _ : state) {
    w.renderer->UpdateScene(w.d);
    for (const RigBinding& b : w.rigs) {
      for (int cam : {b.cam_l, b.cam_r}) {
        RenderedView v = w.renderer->RenderCamera(cam, false, false);
        benchmark::DoNotOptimize(v.gray.data);
      }
    }
  }
  // Time per view: the inverse of views per second.
  state.counters["per_view"] = benchmark::Counter(
      2.0 * w.rigs.size(), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SixViews)->Name("render/six_views")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TaxonomyRays(benchmark::State& state) {
  World& w = TheWorld();
  const SaaCommon params;
  double rays_ms = 0, frame_ms = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const RigBinding& b : w.rigs) {
      const geometry::PinholeCamera& c = b.rig.camera;
      const auto px = VisiblePixels(w.m, w.d, b.cam_l, c, MatcherRegion(c, params.stereo),
                                    MatcherDepthRange(b.rig, params.stereo, params.grid), TaxonomyParams{}.ray_stride_px);
      benchmark::DoNotOptimize(px.size());
    }
    const auto t1 = std::chrono::steady_clock::now();
    w.renderer->UpdateScene(w.d);
    for (const RigBinding& b : w.rigs) {
      for (int cam : {b.cam_l, b.cam_r}) {
        RenderedView v = w.renderer->RenderCamera(cam, false, false);
        benchmark::DoNotOptimize(v.gray.data);
      }
    }
    const auto t2 = std::chrono::steady_clock::now();
    rays_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    frame_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
  }
  state.counters["rays_ms"] = rays_ms / static_cast<double>(state.iterations());
  state.counters["ratio_vs_frame"] = rays_ms / std::max(frame_ms, 1e-9);
}
BENCHMARK(BM_TaxonomyRays)->Name("taxonomy/rays_vs_six_views")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace saa::sim

int main(int argc, char** argv) {
  // llvmpipe sizes its rasteriser thread pool when the GL context is created; one
  // thread matches the tests and a batch running one scenario per core. An
  // LP_NUM_THREADS already in the environment wins, to measure other counts.
  setenv("LP_NUM_THREADS", "1", 0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("gl_renderer", saa::sim::GlRendererString());
  benchmark::AddCustomContext("LP_NUM_THREADS", std::getenv("LP_NUM_THREADS"));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
