// Near-miss regression: compares the runs of a current batch against a baseline,
// metric by metric, with tolerances from a YAML file (results/tolerances.yaml).
#pragma once

#include <string>

namespace saa::sim {

struct RegressCommand {
  std::string baseline;    // --baseline DIR
  std::string current;     // --current DIR
  std::string tolerances;  // --tolerances FILE
  std::string junit;       // --junit FILE: JUnit XML, one testcase per verdict
};

// Prints the table and the provenance of both sides, writes CURRENT/regress.json.
// Returns 1 on any regression (including a baseline run missing from current), else 0.
int RunRegressCommand(const RegressCommand& cmd);

}  // namespace saa::sim
