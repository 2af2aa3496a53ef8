// Hostile input to saa_sim, one test per class of case: parameter values that used to
// crash with a signal or undefined behaviour (bounded now, derived sizes checked
// against the memory budget), input paths that reported bad input as a crash (YAML
// keys, integers, file names, --set, command-line ranges, images, metrics.json read
// by summarize and regress), and outputs that were written partially. Every bad
// input exits 2 with one line naming the key and its bound, and writes nothing.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/sim/temp_dir.h"
#include "tests/sim/saa_sim_cli.h"

namespace {

namespace fs = std::filesystem;
const std::string kSrc = SAA_SOURCE_DIR;

struct Outcome {
  int code;
  std::string err;  // stderr
};

Outcome Exec(const std::string& args) {
  auto [code, err] = saa::testing::RunSaaSim(args);
  return {code, err};
}

class Hostile : public saa::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    out_ = (dir_ / "out").string();
  }
  std::string Scenario(const std::string& body, const std::string& name = "s.yaml") {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << body;
    return path;
  }
  static std::string Valid() {
    return "name: t\nworld: " + kSrc + "/models/worlds/empty.xml\nvehicle: " + kSrc +
           "/models/m100.yaml\nstart: {position: [0, 0, 2]}\nduration_s: 0.1\n";
  }
  // Exit 2, one line holding every needle, nothing at --out.
  void ExpectRejected(const std::string& args, const std::vector<std::string>& needles) {
    const Outcome o = Exec(args + " --out " + out_);
    EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "expected one line: " << o.err;
    for (const auto& n : needles) EXPECT_NE(o.err.find(n), std::string::npos) << "'" << n << "' not in: " << o.err;
    EXPECT_FALSE(fs::exists(out_)) << "output left behind by " << args;
  }
  std::string out_;
};

// Values that crashed with SIGFPE or SIGSEGV, overflowed or never finished: each is
// outside its key's bound, and the message gives the bound and its reason.
TEST_F(Hostile, ParametersOutsideTheirBoundsAreBadInput) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"saa: {perception_hz: 1e-300}\n", "saa.perception_hz"},
      {"explore: {depth_hz: 1e-300}\n", "explore.depth_hz"},
      {"saa: {grid: {roi_cell_m: 0.001}}\n", "saa.grid.roi_cell_m"},
      {"saa: {grid: {outer_range_m: 1e9}}\n", "saa.grid.outer_range_m"},
      {"saa: {avoid: {bubble_radius_m: 1e308}}\n", "saa.avoid.bubble_radius_m"},
      {"noise: {blob_radius_px: 1e300}\n", "noise.blob_radius_px"},
      {"noise: {blobs_per_frame: 1e9}\n", "noise.blobs_per_frame"},
      {"rates: {physics_hz: 1e-300}\n", "rates.physics_hz"},
      {"mission: {cruise_speed_mps: 1e-300}\n", "mission.cruise_speed_mps"},
      {"noise: {attitude_sigma_deg: 1e308}\n", "noise.attitude_sigma_deg"},
      {"mission: {waypoints: [[1e308, 0, 2]]}\n", "mission.waypoints"},
      {"explore: {map_max: [4294967296, 21]}\n", "explore.map_max"},
      {"rates: {log_hz: 1e-300}\n", "rates.log_hz"},
      {"controller: {kx: [1e300, 16, 16]}\n", "controller.kx"},
  };
  for (const auto& [body, key] : cases) {
    ExpectRejected("run " + Scenario(Valid() + body), {"'" + key + "'", "expected a number in ["});
  }
}

// A rate above the physics rate is zero steps a tick even where it is unused.
TEST_F(Hostile, RateAboveThePhysicsRateIsBadInputWhenOff) {
  ExpectRejected("run " + Scenario(Valid() + "saa: {enabled: false, perception_hz: 5000}\n"),
                 {"'saa.perception_hz'", "divide"});
}

// Values within each key's bound whose derived size is beyond the memory budget: the
// message says which budget.
TEST_F(Hostile, DerivedSizesBeyondTheMemoryBudgetAreBadInput) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"saa: {grid: {roi_cell_m: 0.01}}\n", "saa.grid"},  // 1200 x 1200 x 600 ROI cells
      {"saa: {grid: {outer_range_m: 9000, shell_cell_m: 0.02, roi_cell_m: 0.02}}\n", "saa.grid"},
      {"saa: {avoid: {bubble_radius_m: 100, lattice_spacing_m: 0.01}}\n", "saa.avoid.lattice_spacing_m"},
      {"explore: {map_min: [-1e3, -1e3], map_max: [1e3, 1e3]}\n", "explore.map_max"},  // 4000 x 4000
  };
  for (const auto& [body, key] : cases) {
    ExpectRejected("run " + Scenario(Valid() + body), {"'" + key, " budget of "});
  }
}

TEST_F(Hostile, NonScalarKeyIsBadInput) {
  ExpectRejected("run " + Scenario(Valid() + "? [a, b]\n: 1\n"), {"s.yaml:", "a key must be a name"});
  ExpectRejected("run " + Scenario(Valid() + "mission:\n  ? {a: 1}\n  : 2\n"), {"'mission'", "a key must be a name"});
}

TEST_F(Hostile, IntegerBeyond64BitsIsBadInput) {
  ExpectRejected("run " + Scenario(Valid() + "seed: 18446744073709551616\n"), {"'seed'", "64 bits"});
  // The largest one is still a seed.
  const Outcome o = Exec("run " + Scenario(Valid() + "seed: 18446744073709551615\n") + " --quiet --out " + out_);
  EXPECT_EQ(o.code, 0) << o.err;
}

TEST_F(Hostile, FileNameTooLongIsBadInput) {
  const std::string name(300, 'w');
  ExpectRejected("run " + Scenario("name: t\nworld: " + name + ".xml\nvehicle: " + kSrc + "/models/m100.yaml\n"),
                 {"'world'"});
  ExpectRejected("run " + (dir_ / (name + ".yaml")).string(), {name.substr(0, 50)});
}

TEST_F(Hostile, BadSetIsBadInput) {
  const std::string v = "mission: {waypoints: [[1, 0, 2]]}\n";
  ExpectRejected("run " + Scenario(Valid() + v) + " --set 'mission.waypoints.99999999999999999999=[1,2,3]'",
                 {"--set mission.waypoints.99999999999999999999", "not an index"});
  ExpectRejected("run " + Scenario(Valid()) + " --set duration_s=", {"--set duration_s=", "empty value"});
  ExpectRejected("run " + Scenario(Valid()) + " --set 'duration_s=~'", {"empty value"});
}

TEST_F(Hostile, CommandLineRangesAreShortMessages) {
  for (const std::string flag : {"-j 0", "--repeat 0", "--timeout-s inf", "-j 99999999999999999999"}) {
    const Outcome o = Exec("batch " + Scenario(Valid()) + " " + flag + " --out " + out_);
    EXPECT_EQ(o.code, 2) << flag << ": " << o.err;
    EXPECT_LT(o.err.size(), 300u) << flag << ": " << o.err;
    EXPECT_EQ(o.err.find("0000000000"), std::string::npos) << flag << ": " << o.err;
    EXPECT_FALSE(fs::exists(out_));
  }
  ExpectRejected("render " + Scenario(Valid()) + " --time nan", {"--time"});
}

TEST_F(Hostile, BatchOutputThatCannotBeMadeIsBadInput) {
  std::ofstream(dir_ / "file") << "x";
  const Outcome o = Exec("batch " + Scenario(Valid()) + " --out " + (dir_ / "file" / "sub").string());
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("cannot create"), std::string::npos) << o.err;
}

// A gray 8-bit PNG, written by the test (OpenCV's encoder).
void WritePng(const fs::path& p, int w, int h, int shift) {
  std::vector<unsigned char> raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    for (int x = 0; x < w; ++x) raw.push_back(static_cast<unsigned char>((x + shift) * 37 ^ y * 11));
  }
  // Stored zlib blocks: no compression library needed.
  std::vector<unsigned char> z = {0x78, 0x01};
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  for (size_t i = 0; i < raw.size(); i += 65535) {
    const size_t n = std::min<size_t>(65535, raw.size() - i);
    z.push_back(i + n == raw.size());
    z.push_back(n & 0xff), z.push_back(n >> 8), z.push_back(~n & 0xff), z.push_back((~n >> 8) & 0xff);
    z.insert(z.end(), raw.begin() + i, raw.begin() + i + n);
  }
  const uint32_t adler = (b << 16) | a;
  for (int s = 24; s >= 0; s -= 8) z.push_back((adler >> s) & 0xff);
  auto crc = [](const std::vector<unsigned char>& d) {
    uint32_t c = 0xffffffff;
    for (unsigned char x : d) {
      c ^= x;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320 ^ (c >> 1) : c >> 1;
    }
    return ~c;
  };
  std::ofstream f(p, std::ios::binary);
  f.write("\x89PNG\r\n\x1a\n", 8);
  auto chunk = [&](const char* tag, const std::vector<unsigned char>& data) {
    auto be = [&](uint32_t v) {
      const unsigned char c[4] = {static_cast<unsigned char>(v >> 24), static_cast<unsigned char>(v >> 16),
                                  static_cast<unsigned char>(v >> 8), static_cast<unsigned char>(v)};
      f.write(reinterpret_cast<const char*>(c), 4);
    };
    be(static_cast<uint32_t>(data.size()));
    std::vector<unsigned char> td(tag, tag + 4);
    td.insert(td.end(), data.begin(), data.end());
    f.write(reinterpret_cast<const char*>(td.data()), static_cast<std::streamsize>(td.size()));
    be(crc(td));
  };
  std::vector<unsigned char> ihdr;
  for (uint32_t v : {static_cast<uint32_t>(w), static_cast<uint32_t>(h)}) {
    for (int s = 24; s >= 0; s -= 8) ihdr.push_back((v >> s) & 0xff);
  }
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", {});
}

class HostileStereo : public Hostile {
 protected:
  void SetUp() override {
    Hostile::SetUp();
    WritePng(dir_ / "l.png", 200, 100, 0);
    WritePng(dir_ / "r.png", 200, 100, 3);
    pair_ = "stereo --left " + (dir_ / "l.png").string() + " --right " + (dir_ / "r.png").string();
  }
  Outcome Stereo(const std::string& args) { return Exec(pair_ + " " + args); }
  std::string pair_;
};

TEST_F(HostileStereo, ValidPairWritesEveryOutput) {
  const Outcome o = Stereo("--out " + (dir_ / "d.png").string() + " --color " + (dir_ / "c.png").string() +
                           " --points " + (dir_ / "p.ply").string() + " --focal-px 100 --baseline-m 0.1");
  EXPECT_EQ(o.code, 0) << o.err;
  for (const char* f : {"d.png", "c.png", "p.ply"}) EXPECT_TRUE(fs::is_regular_file(dir_ / f)) << f;
}

TEST_F(HostileStereo, NonFiniteCameraIsBadInput) {
  for (const std::string opt : {"--focal-px inf", "--focal-px nan", "--baseline-m inf", "--cx inf"}) {
    const Outcome o = Stereo("--out " + (dir_ / "d.png").string() + " --points " + (dir_ / "p.ply").string() +
                             " --focal-px 100 --baseline-m 0.1 " + opt);
    EXPECT_EQ(o.code, 2) << opt << ": " << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "p.ply")) << opt;
    EXPECT_FALSE(fs::exists(dir_ / "d.png")) << opt;
  }
}

// Each output is checked before anything is written: none of them appears.
TEST_F(HostileStereo, UnwritableOutputWritesNothing) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--out " + (dir_ / "missing" / "d.png").string(), "does not exist"},
      {"--out " + (dir_ / "d.txt").string(), ".png"},
      {"--out " + (dir_ / "d.png").string() + " --color " + (dir_ / "missing" / "c.png").string(), "--color"},
      {"--out " + (dir_ / "d.png").string() + " --color " + (dir_ / "c.xyz").string(), "no image format"},
      {"--out " + (dir_ / (std::string(300, 'n') + ".png")).string(), "longer than"},
  };
  for (const auto& [args, needle] : cases) {
    const Outcome o = Stereo(args);
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_NE(o.err.find(needle), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "d.png")) << "partial output for " << args;
  }
}

// A missing file, a folder, or bytes no decoder knows: one line of ours (OpenCV's own
// warnings about them would be a second).
TEST_F(HostileStereo, UnreadableImageIsOneLineOfBadInput) {
  std::ofstream(dir_ / "not.png") << "not an image";
  for (const fs::path& left : {dir_ / "absent.png", dir_ / "not.png", dir_}) {
    const Outcome o = Exec("stereo --left " + left.string() + " --right " + (dir_ / "r.png").string() + " --out " +
                           (dir_ / "d.png").string());
    EXPECT_EQ(o.code, 2) << left << ": " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_NE(o.err.find("--left"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "d.png"));
  }
}

TEST_F(HostileStereo, HugePngHeaderIsBadInputBeforeDecoding) {
  // Only the header: decoding would have to allocate 10 GB first.
  {
    std::ofstream f(dir_ / "huge.png", std::ios::binary);
    const unsigned char png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                 0, 1, 0x86, 0xa0, 0, 1, 0x86, 0xa0, 8, 0, 0, 0, 0, 0, 0, 0, 0};
    f.write(reinterpret_cast<const char*>(png), sizeof png);
  }
  const Outcome o = Exec("stereo --left " + (dir_ / "huge.png").string() + " --right " + (dir_ / "r.png").string() +
                         " --out " + (dir_ / "d.png").string());
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("100000x100000"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("image budget"), std::string::npos) << o.err;
}

// metrics.json as summarize and regress read it.
class HostileMetrics : public Hostile {
 protected:
  void Run(const fs::path& results, const std::string& run, const std::string& text) {
    fs::create_directories(results / run);
    std::ofstream(results / run / "metrics.json") << text;
  }
  static std::string Good() {
    return R"({"scenario": "s", "seed": 1, "result": "pass", "reason": "", "collided": false,
               "goal_reached": true, "min_clearance_m": 1.5, "batch": {"repeat": 0, "drawn": []}})";
  }
};

TEST_F(HostileMetrics, MalformedRunIsACrashRowInSummarize) {
  const fs::path r = dir_ / "results";
  Run(r, "a_good", Good());
  Run(r, "b_batch", R"({"result": "pass", "batch": 5})");
  Run(r, "c_list", "[1, 2]");
  Run(r, "d_result", R"({"result": 3})");
  const Outcome o = Exec("summarize " + r.string());
  EXPECT_EQ(o.code, 1) << o.err;
  std::ifstream in(r / "summary.json");
  const nlohmann::json rows = nlohmann::json::parse(in);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["result"], "pass");
  for (int i = 1; i < 4; ++i) {
    EXPECT_EQ(rows[i]["result"], "crash") << rows[i];
    EXPECT_NE(rows[i]["reason"].get<std::string>().find("malformed metrics.json"), std::string::npos) << rows[i];
  }
}

TEST_F(HostileMetrics, MalformedBaselineIsBadInputForRegress) {
  const fs::path cur = dir_ / "cur";
  Run(cur, "a", Good());
  for (const std::string bad : {"[1, 2]", R"({"result": "pass", "collided": "no"})", R"({"batch": 5})",
                                R"({"min_clearance_m": [1]})"}) {
    const fs::path base = dir_ / "base";
    fs::remove_all(base);
    Run(base, "a", bad);
    fs::remove(cur / "regress.json");
    const Outcome o = Exec("regress --baseline " + base.string() + " --current " + cur.string());
    EXPECT_EQ(o.code, 2) << bad << ": " << o.err;
    EXPECT_NE(o.err.find("malformed metrics.json"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(cur / "regress.json")) << bad;
  }
  // The same run as a baseline of itself: no regression.
  const Outcome o = Exec("regress --baseline " + cur.string() + " --current " + cur.string());
  EXPECT_EQ(o.code, 0) << o.err;
}

}  // namespace
