// JUnit XML, the test report CI servers read (Jenkins, GitLab, GitHub actions):
// one <testsuite> of <testcase> elements, each passed, with a <failure>, or
// <skipped/>. Written by `batch --junit FILE` (one testcase per run, SAA-off twins
// skipped as references) and `regress --junit FILE` (one testcase per verdict).
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace saa::sim {

struct JUnitCase {
  enum class Status { kPass, kFailure, kSkipped };
  std::string classname;  // the group: scenario, or run for regress
  std::string name;       // the case: run folder, or metric
  Status status = Status::kPass;
  std::string type;     // failure type, e.g. "fail", "crash", "REGRESSION"
  std::string message;  // one line: the reason
  double time_s = -1;   // wall time [s]; < 0: not written
};

// Text as XML character data or attribute value: & < > " ' escaped, characters
// XML 1.0 forbids (controls other than tab, LF, CR) replaced by U+FFFD.
std::string XmlEscape(const std::string& text);

// The document: <testsuites><testsuite name= tests= failures= skipped=>...
std::string JUnitXml(const std::string& suite, const std::vector<JUnitCase>& cases);

// Writes JUnitXml(...) to path atomically.
void WriteJUnit(const std::string& path, const std::string& suite, const std::vector<JUnitCase>& cases);

// Cases of a batch: one per summary row whose run is in planned (all rows if
// planned is empty); pass, failure (fail and crash, with the reason) or skipped
// (result "reference"). Wall times from DIR/<run>/metrics.json where present.
std::vector<JUnitCase> BatchJUnitCases(const std::string& dir, const nlohmann::json& rows,
                                       const std::set<std::string>& planned);

// Cases of a regress report (its "rows"): one per verdict, failed when REGRESSION.
std::vector<JUnitCase> RegressJUnitCases(const nlohmann::json& report);

}  // namespace saa::sim
