// The safety envelope: `saa_sim stats DIR --by KEY[:BINS] ...` breaks each group of
// a results folder down by drawn keys. A number's BINS [5] equal bins divide the range
// the scenario declares for the key (speed_mps: [1, 6] in 5 bins: [1, 2), [2, 3), ...,
// [5, 6]), read from the scenario file each run records (scenario_file, with its --set
// overrides but not its draws), so every campaign of that scenario has the same cells;
// a key drawn from choices has a cell per choice, in the declared order. A recorded
// file that is gone (the checkout flown elsewhere) is looked for at the same path's
// tail below the working directory (scenarios/campaigns/x.yaml); when no file can be
// read, the bins span the drawn values instead. The printout and stats_by.json say
// which.
#pragma once

#include <string>
#include <vector>

namespace saa::sim {

struct StatsCommand {
  std::string dir;
  std::vector<std::string> by;  // KEY or KEY:BINS; KEY as drawn (encounter.speed_mps) or its last part (speed_mps)
};

// Prints the table and writes DIR/stats_by.json: {"by": [keys], "cells": [one per
// group and cell: the group, a label per key, the rates and, SAA on, the taxonomy],
// "bins": {scenario: {key: {"labels": [in order], "range": [lo, hi] or null, "from":
// "declared" or "drawn", "note": why the drawn values}}}}. A key no run drew is bad input.
int RunStatsCommand(const StatsCommand& cmd);

}  // namespace saa::sim
