// saa_sim: the testbed's command-line program. See README "Command line".
// Exit codes: 0 success/pass, 1 completed but failed, 2 bad input, 3 crash.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "sim/campaign/batch.h"
#include "sim/campaign/summarize.h"
#include "sim/campaign/envelope.h"
#include "sim/cli/render_command.h"
#include "sim/cli/run_command.h"
#include "sim/cli/stereo_command.h"
#include "sim/campaign/regress.h"
#include "sim/base/errors.h"
#include "sim/campaign/metric_registry.h"

namespace {

// A numeric option's range and why, in a short message (CLI11's own ranges print
// the largest double in full).
CLI::Validator Within(double lo, double hi, const std::string& why) {
  char desc[96];
  std::snprintf(desc, sizeof desc, "in [%g, %g]", lo, hi);
  return CLI::Validator(
      [lo, hi, why](std::string& input) -> std::string {
        double v = 0;
        try {
          size_t used = 0;
          v = std::stod(input, &used);
          if (used != input.size()) return "expected a number, got '" + input + "'";
        } catch (const std::exception&) {
          return "expected a number, got '" + input + "'";
        }
        if (!(v >= lo && v <= hi)) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "%s is not in [%g, %g] (", input.substr(0, 40).c_str(), lo, hi);
          return buf + why + ")";
        }
        return std::string();
      },
      desc);
}

}  // namespace

int main(int argc, char** argv) {
  // One llvmpipe thread unless the caller says otherwise: the 320x240 views gain
  // nothing from more (measured), and two runs on two cores must not oversubscribe.
  setenv("LP_NUM_THREADS", "1", /*overwrite=*/0);
  // Bad input is one line of ours: OpenCV's own warnings (imread on a file it cannot
  // decode) would make it two.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"saa_sim: stereo sense-and-avoid quadrotor testbed (MuJoCo + OSMesa)"};
  app.require_subcommand(1);

  saa::sim::RunCommand run;
  CLI::App* run_cmd = app.add_subcommand("run", "Fly one scenario in closed loop and write its metrics");
  run_cmd->add_option("scenario", run.scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--out", run.out_dir, "Output folder (metrics.json, trajectory.csv)")->required();
  run_cmd->add_option("--set", run.sets, "Override a scenario key: key.path=value (repeatable)");
  run_cmd->add_flag("--quiet", run.quiet, "Print nothing on success");
  run_cmd->add_option("--images", run.images, "Diagnostic images: none, events (frames that avoid) or every")
      ->check(CLI::IsMember({"none", "events", "every"}));
  run_cmd->add_option("--batch-repeat", run.batch_repeat, "Repeat index within a batch, recorded as batch.repeat")
      ->check(Within(0, 1e6, "a batch's repeat index"));
  run_cmd->add_option("--draw", run.draws, "A value drawn by a batch from vary: key.path=value, applied like --set "
                                           "and recorded under batch.drawn (repeatable)");
  run_cmd->add_option("--batch-config", run.batch_config, "The batch configuration's name, recorded as batch.config");
  run_cmd->add_flag("--batch-twin", run.batch_twin, "An SAA-off twin of a batch: result 'reference', exit 0");

  saa::sim::StereoCommand st;
  CLI::App* stereo_cmd = app.add_subcommand("stereo", "Census stereo on any rectified pair of images");
  stereo_cmd->add_option("--left", st.left, "Left (base) image")->required();
  stereo_cmd->add_option("--right", st.right, "Right image")->required();
  stereo_cmd->add_option("--out", st.out, "Disparity PNG, 16-bit, value = disparity x 256, 0 = invalid")->required();
  stereo_cmd->add_option("--max-disp", st.max_disp, "Disparities searched, D (64, 128, 192 or 256)");
  stereo_cmd->add_option("--focal-px", st.focal_px, "Focal length [px], for --points")
      ->check(Within(1e-3, 1e6, "[px] a finite, positive focal length"));
  stereo_cmd->add_option("--baseline-m", st.baseline_m, "Baseline [m], for --points")
      ->check(Within(1e-6, 1e3, "[m] a finite, positive baseline"));
  stereo_cmd->add_option("--cx", st.cx, "Principal point x [px] (default (W-1)/2)")
      ->check(Within(-1e6, 1e6, "[px] a finite principal point"));
  stereo_cmd->add_option("--cy", st.cy, "Principal point y [px] (default (H-1)/2)")
      ->check(Within(-1e6, 1e6, "[px] a finite principal point"));
  stereo_cmd->add_option("--points", st.points, "PLY point cloud in the left camera frame [m]");
  stereo_cmd->add_option("--color", st.color, "Colourised disparity PNG");

  saa::sim::RenderCommand rc;
  CLI::App* render_cmd = app.add_subcommand("render", "Camera images, depth and stereo panels at one moment");
  render_cmd->add_option("scenario", rc.scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  render_cmd->add_option("--time", rc.time_s, "Sim time [s]")->required()
      ->check(Within(0, 1e9, "[s] a time within the longest run"));
  render_cmd->add_option("--out", rc.out_dir, "Output folder")->required();
  render_cmd->add_option("--set", rc.sets, "Override a scenario key: key.path=value (repeatable)");

  saa::sim::BatchCommand bc;
  CLI::App* batch_cmd = app.add_subcommand("batch", "Run scenarios as parallel child processes, with a summary");
  batch_cmd->add_option("inputs", bc.inputs, "Scenario files, folders of them, or a suite file")->required();
  batch_cmd->add_option("-j,--jobs", bc.jobs, "Parallel runs (default: one per core)")
      ->check(Within(1, 1024, "parallel child processes"));
  batch_cmd->add_option("--repeat", bc.repeat, "Runs per scenario (default: the suite's, else 1)")
      ->check(Within(1, 100000, "runs per scenario, each a simulation"));
  batch_cmd->add_option("--seed", bc.seed, "Base seed; repeat r uses base + r (default: each scenario's seed)")
      ->check(Within(0, 9.2e18, "a seed of 63 bits"));
  batch_cmd->add_option("--out", bc.out_dir, "Output folder (default: results/runs/<timestamp>)");
  CLI::Option* resume_opt = batch_cmd->add_flag(
      "--resume", bc.resume, "Skip runs whose results are complete (re-run interrupted ones; never one still running)");
  batch_cmd->add_option("--retry", bc.retry, "With --resume, also re-run runs with this result: crash or fail (repeatable)")
      ->check(CLI::IsMember({"crash", "fail"}))
      ->needs(resume_opt);
  batch_cmd->add_option("--timeout-s", bc.timeout_s, "Kill a run after this long [s]")
      ->check(Within(1e-3, 1e9, "[s] up to about 30 years"));
  batch_cmd->add_option("--set", bc.sets, "Override a key in every scenario: key.path=value (repeatable)");
  batch_cmd->add_flag("--manifest", bc.manifest, "Print one self-contained `saa_sim run` command per run, run nothing");
  batch_cmd->add_option("--images", bc.images, "Diagnostic images of every run: none, events or every")
      ->check(CLI::IsMember({"none", "events", "every"}));
  batch_cmd->add_option("--junit", bc.junit, "Also write JUnit XML there: one testcase per run");
  batch_cmd->add_flag("--twins", bc.twins, "Fly every draw also with saa.enabled=false, as <run>_off (a reference)");
  batch_cmd->add_option("--config", bc.configs,
                        "NAME:KEY=VALUE[,KEY=VALUE...]: fly every draw also under this configuration, as "
                        "<run>_<NAME> (repeatable)");

  std::string summarize_dir;
  CLI::App* summarize_cmd = app.add_subcommand("summarize", "Write summary.csv, summary.json and timing.csv of a results folder");
  summarize_cmd->add_option("dir", summarize_dir, "Folder of run folders")->required();

  saa::sim::StatsCommand stc;
  CLI::App* stats_cmd = app.add_subcommand("stats", "Break a results folder's rates down by drawn keys (the envelope)");
  stats_cmd->add_option("dir", stc.dir, "Folder of run folders")->required();
  stats_cmd->add_option("--by", stc.by, "KEY[:BINS]: a drawn key (e.g. speed_mps:5), repeatable")->required();

  saa::sim::RegressCommand rg;
  CLI::App* regress_cmd = app.add_subcommand("regress", "Compare a batch against a baseline; exit 1 on regression");
  regress_cmd->add_option("--baseline", rg.baseline, "Baseline results folder")->required();
  regress_cmd->add_option("--current", rg.current, "Current results folder")->required();
  regress_cmd->add_option("--tolerances", rg.tolerances, "Tolerance overrides YAML (default: the registry's, `saa_sim registry`)");
  regress_cmd->add_option("--junit", rg.junit, "Also write JUnit XML there: one testcase per verdict");

  CLI::App* registry_cmd = app.add_subcommand(
      "registry", "Print the metric registry as JSON: every metrics.json field, its unit, worse direction and tolerance");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "saa_sim: error: %s\n", e.what());
    return 2;
  }
  try {
    if (*run_cmd) return saa::sim::RunScenarioCommand(run);
    if (*stereo_cmd) return saa::sim::RunStereoCommand(st);
    if (*render_cmd) return saa::sim::RunRenderCommand(rc);
    if (*batch_cmd) {
      if (bc.out_dir.empty()) {
        char stamp[32];
        const std::time_t now = std::time(nullptr);
        std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
        bc.out_dir = std::string("results/runs/") + stamp;
      }
      return saa::sim::RunBatchCommand(bc, std::filesystem::read_symlink("/proc/self/exe").string());
    }
    if (*regress_cmd) return saa::sim::RunRegressCommand(rg);
    if (*registry_cmd) {
      std::printf("%s\n", saa::sim::MetricRegistryJson().dump(2).c_str());
      return 0;
    }
    if (*stats_cmd) return saa::sim::RunStatsCommand(stc);
    if (*summarize_cmd) {
      // Exit codes as batch's: 0 every run passed, 1 any failed, crashed or is
      // missing (or there are no runs at all).
      const auto rows = saa::sim::Summarize(summarize_dir);
      size_t not_passed = 0;
      for (const auto& row : rows) not_passed += row["result"] != "pass" && row["result"] != "reference";
      std::printf("summarize: %zu runs, %zu not passed -> %s/summary.csv\n", rows.size(), not_passed,
                  summarize_dir.c_str());
      if (rows.empty()) std::fprintf(stderr, "summarize: no runs in %s\n", summarize_dir.c_str());
      return rows.empty() || not_passed ? 1 : 0;
    }
  } catch (const saa::sim::InputError& e) {
    std::fprintf(stderr, "saa_sim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saa_sim: crash: %s\n", e.what());
    return 3;
  }
  return 2;
}
