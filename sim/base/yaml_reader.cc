#include "sim/base/yaml_reader.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace saa::sim {
namespace fs = std::filesystem;

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  try {
    YAML::Node root = YAML::Load(in);
    if (!root.IsMap()) throw InputError(path + ": expected a YAML mapping at the top level");
    return root;
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
}

void ApplyOverride(YAML::Node& root, const std::string& assignment,
                   std::set<std::string>* overridden) {
  const auto eq = assignment.find('=');
  const std::string where = "--set " + assignment;
  if (eq == std::string::npos || eq == 0) {
    throw InputError(where + ": expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  static const std::regex kPath(R"([A-Za-z_][A-Za-z0-9_]*(\.([A-Za-z_][A-Za-z0-9_]*|[0-9]+))*)");
  if (!std::regex_match(path, kPath)) {
    throw InputError(where + ": bad key path '" + path + "' (expected names joined by '.')");
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError(where + ": value is not valid YAML: " + e.msg);
  }
  // An empty value would parse as null, which reads as "absent": the default, silently.
  if (!value || value.IsNull()) throw InputError(where + ": empty value (give key.path=value)");
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
  // Walk with fresh handles: yaml-cpp's operator= on a handle would alias nodes.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i < keys.size(); ++i) {
    YAML::Node cur = chain.back();
    const std::string& k = keys[i];
    const bool last = i + 1 == keys.size();
    if (cur.IsSequence()) {
      // Digits only, parsed without overflow: a 20-digit index is simply not in the list.
      size_t index = 0;
      const auto [end, ec] = std::from_chars(k.data(), k.data() + k.size(), index);
      if (ec != std::errc() || end != k.data() + k.size() || index >= cur.size()) {
        throw InputError(where + ": '" + k + "' is not an index of that list (" + std::to_string(cur.size()) +
                         " entries)");
      }
      if (last) {
        cur[index] = value;
      } else {
        chain.push_back(cur[index]);
      }
      continue;
    }
    if (!cur.IsMap() && !cur.IsNull()) {
      throw InputError(where + ": '" + keys[i - 1] + "' is a value, not a section");
    }
    if (last) {
      cur[k] = value;
    } else {
      if (!cur[k]) cur[k] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(cur[k]);
    }
  }
  overridden->insert(path);
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string prefix,
                 const std::set<std::string>* overridden)
    : node_(node), file_(std::move(file)), prefix_(std::move(prefix)), overridden_(overridden) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    Fail("", "expected a mapping of keys to values");
  }
}

std::string YamlMap::Where(const std::string& key) const {
  const std::string path = key.empty() ? prefix_ : Path(key);
  if (overridden_) {
    for (const auto& o : *overridden_) {
      if (path == o || path.rfind(o + ".", 0) == 0) return "--set " + o;
    }
  }
  // Point at the key itself where it exists, else at this mapping.
  YAML::Mark mark = node_ ? node_.Mark() : YAML::Mark::null_mark();
  if (!key.empty() && node_ && node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) mark = kv.first.Mark();
    }
  }
  std::string loc = file_;
  if (!mark.is_null()) loc += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  return loc + ": key '" + path + "'";
}

void YamlMap::Fail(const std::string& key, const std::string& what) const {
  throw InputError(Where(key) + ": " + what);
}

int YamlMap::GetWholeNumber(const std::string& key, int fallback, int lo, int hi) {
  const double v = GetDouble(key, fallback);
  if (v != std::floor(v) || v < lo || v > hi) {
    Fail(key, "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

bool YamlMap::Has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node YamlMap::Take(const std::string& key) {
  used_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node();
  return node_[key];
}

double YamlMap::Number(const std::string& key, const YAML::Node& n) const {
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    Fail(key, "expected a number, got " + (n.IsScalar() ? "'" + n.Scalar() + "'" : "a list or map"));
  }
  if (!std::isfinite(v)) Fail(key, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

double YamlMap::GetDouble(const std::string& key, double fallback) {
  YAML::Node n = Take(key);
  return n && !n.IsNull() ? Number(key, n) : fallback;
}

double YamlMap::GetPositive(const std::string& key, double fallback) {
  const double v = GetDouble(key, fallback);
  if (!(v > 0)) Fail(key, "expected a positive number, got " + std::to_string(v));
  return v;
}

double YamlMap::GetNonNegative(const std::string& key, double fallback) {
  const double v = GetDouble(key, fallback);
  if (v < 0) Fail(key, "expected a number >= 0, got " + std::to_string(v));
  return v;
}

void YamlMap::CheckRange(const std::string& key, double v, const Bound& b) const {
  if (!(v >= b.lo && v <= b.hi)) {
    Fail(key, "expected a number in [" + FormatNumber(b.lo) + ", " + FormatNumber(b.hi) + "] (" + b.why + "), got " +
                  FormatNumber(v));
  }
}

double YamlMap::GetInRange(const std::string& key, double fallback, const Bound& b) {
  const double v = GetDouble(key, fallback);
  CheckRange(key, v, b);
  return v;
}

bool YamlMap::GetBool(const std::string& key, bool fallback) {
  YAML::Node n = Take(key);
  if (!n || n.IsNull()) return fallback;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) Fail(key, "expected true or false");
  return v;
}

std::string YamlMap::GetString(const std::string& key, const std::string& fallback) {
  YAML::Node n = Take(key);
  if (!n || n.IsNull()) return fallback;
  if (!n.IsScalar()) Fail(key, "expected a string");
  return n.Scalar();
}

std::string YamlMap::RequireString(const std::string& key) {
  if (!Has(key)) Fail(key, "missing (required)");
  return GetString(key, "");
}

uint64_t YamlMap::GetUInt(const std::string& key, uint64_t fallback) {
  YAML::Node n = Take(key);
  if (!n || n.IsNull()) return fallback;
  static const std::regex kDigits("[0-9]+");
  if (!n.IsScalar() || !std::regex_match(n.Scalar(), kDigits)) {
    Fail(key, "expected a non-negative integer");
  }
  uint64_t v = 0;
  const std::string& digits = n.Scalar();
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    Fail(key, "expected an integer in [0, 18446744073709551615] (64 bits), got " + digits);
  }
  return v;
}

uint64_t YamlMap::GetUIntInRange(const std::string& key, uint64_t fallback, uint64_t lo, uint64_t hi,
                                 const char* why) {
  const uint64_t v = GetUInt(key, fallback);
  if (v < lo || v > hi) {
    Fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (" + why + "), got " +
                  std::to_string(v));
  }
  return v;
}

Eigen::Vector2d YamlMap::GetVec2(const std::string& key, const Eigen::Vector2d& fallback) {
  YAML::Node n = Take(key);
  if (!n || n.IsNull()) return fallback;
  if (!n.IsSequence() || n.size() != 2) Fail(key, "expected a list of 2 numbers [x, y]");
  return Eigen::Vector2d(Number(key, n[0]), Number(key, n[1]));
}

Eigen::Vector3d YamlMap::GetVec3(const std::string& key, const Eigen::Vector3d& fallback) {
  YAML::Node n = Take(key);
  if (!n || n.IsNull()) return fallback;
  if (!n.IsSequence() || n.size() != 3) Fail(key, "expected a list of 3 numbers [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = Number(key, n[i]);
  return v;
}

Eigen::Vector2d YamlMap::GetVec2InRange(const std::string& key, const Eigen::Vector2d& fallback, const Bound& b) {
  const Eigen::Vector2d v = GetVec2(key, fallback);
  for (int i = 0; i < 2; ++i) CheckRange(key, v(i), b);
  return v;
}

Eigen::Vector3d YamlMap::GetVec3InRange(const std::string& key, const Eigen::Vector3d& fallback, const Bound& b) {
  const Eigen::Vector3d v = GetVec3(key, fallback);
  for (int i = 0; i < 3; ++i) CheckRange(key, v(i), b);
  return v;
}

std::vector<std::string> YamlMap::GetStrings(const std::string& key) {
  YAML::Node n = Take(key);
  std::vector<std::string> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) Fail(key, "expected a list of names");
  for (const auto& e : n) {
    if (!e.IsScalar()) Fail(key, "expected a list of names");
    out.push_back(e.Scalar());
  }
  return out;
}

std::vector<std::vector<double>> YamlMap::GetRows(const std::string& key) {
  YAML::Node n = Take(key);
  std::vector<std::vector<double>> rows;
  if (!n || n.IsNull()) return rows;
  if (!n.IsSequence()) Fail(key, "expected a list of lists of numbers");
  for (const auto& r : n) {
    if (!r.IsSequence()) Fail(key, "expected a list of lists of numbers");
    std::vector<double> row;
    for (const auto& e : r) row.push_back(Number(key, e));
    rows.push_back(row);
  }
  return rows;
}

std::string YamlMap::GetExistingPath(const std::string& key) {
  const std::string rel = RequireString(key);
  const fs::path p = fs::path(file_).parent_path() / rel;
  // Error codes, not exceptions: a name too long or a folder without access is bad input.
  std::error_code ec;
  const bool regular = fs::is_regular_file(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) Fail(key, "cannot access " + rel + ": " + ec.message());
  if (!regular) {
    Fail(key, "file not found: " + rel + " (paths are relative to " + file_ + ")");
  }
  const fs::path canonical = fs::weakly_canonical(p, ec);
  if (ec) Fail(key, "cannot resolve " + rel + ": " + ec.message());
  return canonical.string();
}

YAML::Node YamlMap::Raw(const std::string& key) { return Take(key); }

YamlMap YamlMap::Sub(const std::string& key) {
  YAML::Node n = Take(key);
  if (n && !n.IsNull() && !n.IsMap()) Fail(key, "expected a section (a mapping of keys)");
  return YamlMap(n ? n : YAML::Node(), file_, Path(key), overridden_);
}

void YamlMap::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      YAML::Mark mark = kv.first.Mark();
      std::string loc = file_;
      if (!mark.is_null()) loc += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
      throw InputError(loc + ": " + (prefix_.empty() ? std::string("top level") : "key '" + prefix_ + "'") +
                       ": a key must be a name, not a list or map");
    }
    const std::string k = kv.first.Scalar();
    if (!used_.count(k)) Fail(k, "unknown key");
  }
}

}  // namespace saa::sim
