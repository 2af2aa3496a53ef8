// saa_sim: the testbed's command-line program. See README "Command line".
// Exit codes: 0 success/pass, 1 completed but failed, 2 bad input, 3 crash.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "sim/cli_run.h"
#include "sim/errors.h"

int main(int argc, char** argv) {
  CLI::App app{"saa_sim: stereo sense-and-avoid quadrotor testbed (MuJoCo + OSMesa)"};
  app.require_subcommand(1);

  saa::sim::RunCommand run;
  CLI::App* run_cmd = app.add_subcommand("run", "Fly one scenario in closed loop and write its metrics");
  run_cmd->add_option("scenario", run.scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--out", run.out_dir, "Output folder (metrics.json, trajectory.csv)")->required();
  run_cmd->add_option("--set", run.sets, "Override a scenario key: key.path=value (repeatable)");
  run_cmd->add_flag("--quiet", run.quiet, "Print nothing on success");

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
  } catch (const saa::sim::InputError& e) {
    std::fprintf(stderr, "saa_sim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saa_sim: crash: %s\n", e.what());
    return 3;
  }
  return 2;
}
