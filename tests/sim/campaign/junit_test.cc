// JUnit XML: escaped text survives a real XML parser (Python's xml.etree), and
// `batch --junit` / `regress --junit` write well-formed files with one testcase per
// run (failures carrying their reason) and one per verdict.
#include "sim/campaign/junit.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/sim/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using saa::sim::JUnitCase;
const std::string kSrc = SAA_SOURCE_DIR;
const std::string kSim = std::string(SAA_BINARY_DIR) + "/bin/saa_sim";

int Exec(const std::string& args) {
  const int status = std::system((kSim + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The file parsed by xml.etree: {"ok": bool, "suite": {attrs}, "cases": [{classname, name,
// failure, skipped}]}, or {"ok": false, "error": ...} when it is not well-formed XML.
nlohmann::json Parse(const fs::path& file) {
  const std::string py =
      "import sys, json, xml.etree.ElementTree as E\n"
      "try:\n"
      "  root = E.parse(sys.argv[1]).getroot()\n"
      "except Exception as e:\n"
      "  print(json.dumps({'ok': False, 'error': str(e)})); sys.exit(0)\n"
      "s = root.find('testsuite')\n"
      "cases = [{'classname': c.get('classname'), 'name': c.get('name'),\n"
      "          'failure': c.find('failure').get('message') if c.find('failure') is not None else None,\n"
      "          'skipped': c.find('skipped') is not None} for c in s.findall('testcase')]\n"
      "print(json.dumps({'ok': root.tag == 'testsuites', 'suite': dict(s.attrib), 'cases': cases}))\n";
  const fs::path script = file.string() + ".py";
  std::ofstream(script) << py;
  FILE* p = popen(("/usr/bin/python3 " + script.string() + " " + file.string()).c_str(), "r");
  std::string text;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) text += buf;
  if (p) pclose(p);
  return nlohmann::json::parse(text);
}

class JUnit : public saa::testing::TempDirTest {
 protected:
  std::string Scenario(const std::string& name, const std::string& extra) {
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << "name: " << name << "\nworld: " << kSrc << "/models/worlds/empty.xml\nvehicle: " << kSrc
                     << "/models/m100.yaml\nstart: {position: [0, 0, 2]}\nseed: 5\nduration_s: 1\n"
                     << extra;
    return p.string();
  }
};

TEST_F(JUnit, EscapedTextParsesBackUnchanged) {
  const std::string nasty = "a<b>&c\"d'e";
  std::vector<JUnitCase> cases(3);
  cases[0].classname = nasty;
  cases[0].name = "plain";
  cases[1].classname = "s";
  cases[1].name = "fails";
  cases[1].status = JUnitCase::Status::kFailure;
  cases[1].type = "fail";
  cases[1].message = "collision with <box> & \"more\"";
  cases[2].classname = "s";
  cases[2].name = std::string("ctl\x01") + "char";
  cases[2].status = JUnitCase::Status::kSkipped;
  const fs::path f = dir_ / "j.xml";
  saa::sim::WriteJUnit(f.string(), "suite & <x>", cases);
  const nlohmann::json j = Parse(f);
  ASSERT_TRUE(j["ok"]) << j.dump();
  EXPECT_EQ(j["suite"]["name"], "suite & <x>");
  EXPECT_EQ(j["suite"]["tests"], "3");
  EXPECT_EQ(j["suite"]["failures"], "1");
  EXPECT_EQ(j["suite"]["skipped"], "1");
  EXPECT_EQ(j["cases"][0]["classname"], nasty);
  EXPECT_EQ(j["cases"][1]["failure"], "collision with <box> & \"more\"");
  EXPECT_TRUE(j["cases"][2]["skipped"]);
  EXPECT_EQ(j["cases"][2]["name"],
            "ctl\xEF\xBF\xBD"
            "char");  // the control character replaced
}

TEST_F(JUnit, BatchHasOneTestcasePerRunAndRegressOnePerVerdict) {
  const std::string ok = Scenario("still", "");
  const std::string bad = Scenario("far", "mission: {waypoints: [[30, 0, 2]]}\n");
  const fs::path out = dir_ / "out", xml = dir_ / "batch.xml";
  ASSERT_EQ(Exec("batch " + ok + " " + bad + " --repeat 2 -j 2 --images none --out " + out.string() + " --junit " +
                 xml.string()),
            1);
  const nlohmann::json j = Parse(xml);
  ASSERT_TRUE(j["ok"]) << j.dump();
  ASSERT_EQ(j["cases"].size(), 4u);
  EXPECT_EQ(j["suite"]["failures"], "2");
  std::set<std::string> names;
  for (const auto& c : j["cases"]) {
    names.insert(c["name"]);
    if (c["classname"] == "far") {
      ASSERT_TRUE(c["failure"].is_string());
      EXPECT_NE(c["failure"].get<std::string>().find("goal not reached"), std::string::npos);
    } else {
      EXPECT_TRUE(c["failure"].is_null());
    }
  }
  EXPECT_EQ(names, (std::set<std::string>{"still_r00", "still_r01", "far_r00", "far_r01"}));

  const fs::path rxml = dir_ / "regress.xml";
  ASSERT_EQ(Exec("regress --baseline " + out.string() + " --current " + out.string() + " --junit " + rxml.string()), 0);
  const nlohmann::json r = Parse(rxml);
  ASSERT_TRUE(r["ok"]) << r.dump();
  std::ifstream in(out / "regress.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(r["cases"].size(), report["rows"].size());
  EXPECT_EQ(r["suite"]["failures"], "0");
}

}  // namespace
