// The summary of a results folder: one row per run, the headline metrics.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace saa::sim {

// Writes DIR/summary.json and DIR/summary.csv (the headline metrics) and
// DIR/timing.csv (wall time, real-time factor), atomically, one row per run sorted
// by run folder. The runs are the subfolders holding metrics.json or log.txt, and
// those named by DIR/manifest.txt (one `saa_sim run` line each, as --manifest
// prints) if it exists; a run without metrics.json is a crash row saying so. Each
// row ends with the run's classification (sim/campaign/campaign_run.h: config, saa,
// twin, crash, clearance_m, near_miss), and stats.json and stats.csv are written from
// it. The summary depends only on the metrics.json files. Returns its rows.
nlohmann::json Summarize(const std::string& dir);

}  // namespace saa::sim
