// The shape of a run's metrics.json as `summarize` and `regress` read it: the type of
// every field they use. A run written by this program always passes; a file edited
// by hand, truncated or from another tool may not, and is then a crash row in a
// summary (CheckRunMetrics) or bad input as a regress baseline (RequireRunMetrics).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace saa::sim {

// Empty when m has the shape, else what is wrong ("field 'batch': expected an
// object, got number"). Fields that are absent are fine; extra fields are ignored.
std::string CheckRunMetrics(const nlohmann::json& m);

// CheckRunMetrics, as an InputError naming the file.
void RequireRunMetrics(const nlohmann::json& m, const std::string& path);

}  // namespace saa::sim
