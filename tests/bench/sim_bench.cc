// sim/step_rtf: the closed loop without rendering (MuJoCo physics at 1 kHz, rotor
// lag, guidance, Lee controller and mixer at 500 Hz), as a real-time factor, with
// its cost relative to bare mj_step on the same model measured in the same run.
#include <chrono>

#include <benchmark/benchmark.h>

#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"

namespace {

const std::string kScenario = std::string(SAA_SOURCE_DIR) + "/scenarios/waypoints.yaml";

// Seconds of wall time per simulated second for bare physics (no control).
double BarePhysicsCost(const saa::sim::Scenario& sc) {
  saa::sim::Simulation sim(sc);
  const mjModel* m = sim.model();
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  const int steps = static_cast<int>(sc.duration_s * sc.rates.physics_hz);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) mj_step(m, d);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mj_deleteData(d);
  return wall / sc.duration_s;
}

void StepRtf(benchmark::State& state) {
  const saa::sim::Scenario sc = saa::sim::LoadScenario(kScenario);
  saa::sim::Simulation sim(sc);
  double sim_s = 0, wall_s = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const saa::sim::RunResult r = sim.Run();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim_s += r.metrics["sim_time_s"].get<double>();
    benchmark::DoNotOptimize(r);
  }
  const double bare = BarePhysicsCost(sc);
  state.counters["real_time_factor"] = sim_s / wall_s;
  state.counters["bare_physics_rtf"] = 1.0 / bare;
  state.counters["cost_vs_bare_physics"] = (wall_s / sim_s) / bare;
}
BENCHMARK(StepRtf)->Name("sim/step_rtf")->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
