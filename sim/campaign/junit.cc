#include "sim/campaign/junit.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/base/atomic_file.h"

namespace saa::sim {

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += "\xEF\xBF\xBD";  // U+FFFD: XML 1.0 cannot carry it, even as a reference
        } else {
          out += ch;
        }
    }
  }
  return out;
}

std::string JUnitXml(const std::string& suite, const std::vector<JUnitCase>& cases) {
  size_t failures = 0, skipped = 0;
  double total_s = 0;
  for (const auto& c : cases) {
    failures += c.status == JUnitCase::Status::kFailure;
    skipped += c.status == JUnitCase::Status::kSkipped;
    if (c.time_s > 0) total_s += c.time_s;
  }
  auto seconds = [](double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", s);
    return std::string(buf);
  };
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites>\n";
  x += "  <testsuite name=\"" + XmlEscape(suite) + "\" tests=\"" + std::to_string(cases.size()) + "\" failures=\"" +
       std::to_string(failures) + "\" errors=\"0\" skipped=\"" + std::to_string(skipped) + "\" time=\"" +
       seconds(total_s) + "\">\n";
  for (const auto& c : cases) {
    x += "    <testcase classname=\"" + XmlEscape(c.classname) + "\" name=\"" + XmlEscape(c.name) + "\"";
    if (c.time_s >= 0) x += " time=\"" + seconds(c.time_s) + "\"";
    if (c.status == JUnitCase::Status::kPass) {
      x += "/>\n";
      continue;
    }
    x += ">\n";
    if (c.status == JUnitCase::Status::kFailure) {
      x += "      <failure type=\"" + XmlEscape(c.type) + "\" message=\"" + XmlEscape(c.message) + "\">" +
           XmlEscape(c.message) + "</failure>\n";
    } else {
      x += "      <skipped message=\"" + XmlEscape(c.message) + "\"/>\n";
    }
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

void WriteJUnit(const std::string& path, const std::string& suite, const std::vector<JUnitCase>& cases) {
  WriteFileAtomic(path, JUnitXml(suite, cases));
}

std::vector<JUnitCase> BatchJUnitCases(const std::string& dir, const nlohmann::json& rows,
                                       const std::set<std::string>& planned) {
  std::vector<JUnitCase> cases;
  auto str = [](const nlohmann::json& row, const char* k) {
    return row.contains(k) && row[k].is_string() ? row[k].get<std::string>() : std::string();
  };
  for (const auto& row : rows) {
    const std::string run = str(row, "run");
    if (!planned.empty() && !planned.count(run)) continue;
    JUnitCase c;
    c.name = run;
    c.classname = str(row, "scenario").empty() ? run : str(row, "scenario");
    const std::string result = str(row, "result");
    c.message = str(row, "reason");
    if (result == "reference") {
      c.status = JUnitCase::Status::kSkipped;
      c.message = "SAA-off twin: a reference, not a test" + (c.message.empty() ? "" : " (" + c.message + ")");
    } else if (result != "pass") {
      c.status = JUnitCase::Status::kFailure;
      c.type = result.empty() ? "crash" : result;
      if (c.message.empty()) c.message = c.type;
    }
    std::ifstream in(std::filesystem::path(dir) / run / "metrics.json");
    if (in) {
      const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
      if (m.is_object() && m.contains("wall_time_s") && m["wall_time_s"].is_number()) c.time_s = m["wall_time_s"];
    }
    cases.push_back(c);
  }
  return cases;
}

std::vector<JUnitCase> RegressJUnitCases(const nlohmann::json& report) {
  std::vector<JUnitCase> cases;
  if (!report.contains("rows")) return cases;
  auto text = [](const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
  for (const auto& row : report["rows"]) {
    JUnitCase c;
    c.classname = text(row.value("run", nlohmann::json("")));
    c.name = text(row.value("metric", nlohmann::json("")));
    const std::string verdict = text(row.value("verdict", nlohmann::json("")));
    const std::string detail = "baseline " + text(row.value("baseline", nlohmann::json(nullptr))) + ", current " +
                               text(row.value("current", nlohmann::json(nullptr)));
    if (verdict == "REGRESSION") {
      c.status = JUnitCase::Status::kFailure;
      c.type = verdict;
      c.message = detail + (row.contains("note") ? ": " + text(row["note"]) : "");
    }
    cases.push_back(c);
  }
  return cases;
}

}  // namespace saa::sim
