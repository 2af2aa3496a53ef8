// Strict, located reading of YAML documents: every value is type-checked, every
// error names the file, line and key path, and keys nobody asked for are errors.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "sim/base/errors.h"

namespace saa::sim {

// Parses FILE; malformed YAML raises InputError "FILE:LINE:COL: malformed YAML: ...".
YAML::Node LoadYamlFile(const std::string& path);

// Applies one "key.path=value" override (value parsed as YAML) to root, creating
// missing mapping keys. Records the path in *overridden. Throws InputError.
void ApplyOverride(YAML::Node& root, const std::string& assignment, std::set<std::string>* overridden);

// The accepted range of a number and why (a physical limit or a resource budget),
// quoted in the error message when a value falls outside it.
struct Bound {
  double lo;
  double hi;
  const char* why;
};

// "%g" of v, for messages.
std::string FormatNumber(double v);

// A view of one mapping in a document. Get* read a key, check its type and remember
// that it was used; Finish() rejects every key not read.
class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string file, std::string prefix,
          const std::set<std::string>* overridden);

  bool Has(const std::string& key) const;
  double GetDouble(const std::string& key, double fallback);      // finite
  double GetPositive(const std::string& key, double fallback);    // finite, > 0
  double GetNonNegative(const std::string& key, double fallback); // finite, >= 0
  double GetInRange(const std::string& key, double fallback, const Bound& b);  // finite, in [lo, hi]
  bool GetBool(const std::string& key, bool fallback);
  std::string GetString(const std::string& key, const std::string& fallback);
  std::string RequireString(const std::string& key);
  uint64_t GetUInt(const std::string& key, uint64_t fallback);  // fits in 64 bits
  uint64_t GetUIntInRange(const std::string& key, uint64_t fallback, uint64_t lo, uint64_t hi, const char* why);
  Eigen::Vector2d GetVec2(const std::string& key, const Eigen::Vector2d& fallback);
  Eigen::Vector3d GetVec3(const std::string& key, const Eigen::Vector3d& fallback);
  // The same with every component in [lo, hi].
  Eigen::Vector2d GetVec2InRange(const std::string& key, const Eigen::Vector2d& fallback, const Bound& b);
  Eigen::Vector3d GetVec3InRange(const std::string& key, const Eigen::Vector3d& fallback, const Bound& b);
  // Fails at key unless v is in [lo, hi].
  void CheckRange(const std::string& key, double v, const Bound& b) const;
  std::vector<std::string> GetStrings(const std::string& key);
  std::vector<std::vector<double>> GetRows(const std::string& key);  // list of number lists
  // A path string resolved against the directory of this file; must exist.
  std::string GetExistingPath(const std::string& key);
  YamlMap Sub(const std::string& key);  // a nested mapping (empty if absent)
  YAML::Node Raw(const std::string& key);  // any node, marked as read (checked by the caller)
  void Finish() const;

  int GetWholeNumber(const std::string& key, int fallback, int lo, int hi);  // an integer in [lo, hi]
  // Where key is: "FILE:LINE:COL: key 'a.b'" (the key's own line where it exists, else
  // this mapping's), or "--set a.b" for an overridden key; key "" is the mapping itself.
  std::string Where(const std::string& key) const;
  // Where(key) + ": " + what.
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node Take(const std::string& key);
  double Number(const std::string& key, const YAML::Node& n) const;
  std::string Path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  const std::set<std::string>* overridden_;
  std::set<std::string> used_;
};

}  // namespace saa::sim
