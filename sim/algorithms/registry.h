// SAA algorithms by name: what `saa.algorithm` chooses. Each entry reads its own block
// of the scenario's `saa:` mapping when the scenario loads (so its bad input is exit 2
// before anything runs) and makes the algorithm for a run. The built-in ones register
// themselves in this folder (paper.cc, predictive.cc); an algorithm of your own is one
// more file here (README "Bring your own SAA"). This folder and the algorithms' own
// code in core/ are the only places that know an algorithm's name.
#pragma once

#include <any>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/geometry/camera.h"
#include "core/grid/occupancy_grid.h"
#include "core/saa/algorithm.h"
#include "core/stereo/block_matcher.h"
#include "sim/base/yaml_reader.h"

namespace saa::sim {

// The `saa:` settings every algorithm may read beside its own block: the loop's frame
// rate and latency, the controller's tilt limit, the loop's stereo matcher and the
// occupancy grid the scores use.
struct SaaCommon {
  double perception_hz = 10;      // [Hz]
  double latency_s = 0.05;        // a decision acts this long after its images [s]
  double max_tilt_deg = 45;       // the controller's tilt limit (control.max_tilt_deg) [deg]
  stereo::MatcherParams stereo;   // saa.stereo
  grid::GridParams grid;          // saa.grid
  int threads = 1;                // saa.threads: stereo threads
};

// What an algorithm is made from, for one run.
struct AlgorithmSetup {
  std::vector<geometry::StereoRig> rigs;  // the vehicle's stereo pairs
  SaaCommon common;
  std::any params;           // what the entry's load returned
  std::string scenario_dir;  // the scenario file's folder
  std::string run_dir;       // the run's output folder ("" when it writes none)
  uint64_t seed = 0;         // the run's seed
};

struct AlgorithmEntry {
  std::string name;  // the value of saa.algorithm
  // The keys of `saa:` it reads beside the common ones (so a file may configure several
  // algorithms: the others' keys are ignored, any other unknown key is an error).
  std::vector<std::string> keys;
  // metrics.json's block written from its Record, and what it means ("": none).
  std::string record_name, record_meaning;
  // Reads its keys from saa (YamlMap::Fail on bad input, naming file, line and key);
  // returns its parameters. Null: the block saa.<name> is handed over as YAML.
  std::function<std::any(YamlMap& saa, const SaaCommon& common)> load;
  // The safety bubble it keeps, from its parameters [m]: what metrics.json's
  // bubble_violation_time_s and the diagnostic images use, for its runs and their
  // SAA-off twins alike. Null: the paper's 1.5 m.
  std::function<double(const std::any& params)> bubble_radius_m;
  // Makes it for a run; may throw InputError (bad input found only now) or
  // std::invalid_argument.
  std::function<std::unique_ptr<Algorithm>(const AlgorithmSetup& setup)> make;
};

// Adds an entry (from a static initialiser: `const bool kRegistered = RegisterAlgorithm({...});`).
// Throws std::logic_error for a name registered twice.
bool RegisterAlgorithm(AlgorithmEntry entry);
const AlgorithmEntry* FindAlgorithm(const std::string& name);
std::vector<std::string> AlgorithmNames();  // sorted
const std::vector<AlgorithmEntry>& Algorithms();  // in name order

}  // namespace saa::sim
