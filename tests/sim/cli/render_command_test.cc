// `saa_sim render`: six camera images, depth and a panel per pair; bad input exits 2.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "sim/base/image_files.h"

namespace {

namespace fs = std::filesystem;
const std::string kSim = std::string(SAA_BINARY_DIR) + "/bin/saa_sim";
const std::string kHover = std::string(SAA_SOURCE_DIR) + "/scenarios/hover.yaml";

int Exec(const std::string& args) {
  const int status = std::system((kSim + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RenderCli, WritesImagesDepthAndPanels) {
  const fs::path out = fs::temp_directory_path() / ("saa_render_" + std::to_string(::getpid()));
  ASSERT_EQ(Exec("render " + kHover + " --time 0.5 --out " + out.string()), 0);
  for (const char* pair : {"front", "left", "right"}) {
    for (const char* side : {"_l", "_r"}) {
      const cv::Mat img = cv::imread((out / (std::string(pair) + side + ".png")).string(), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(img.size(), cv::Size(320, 240)) << pair << side;
      const cv::Mat depth = cv::imread((out / (std::string(pair) + side + "_depth.png")).string(), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(depth.type(), CV_16UC1) << pair << side;
    }
    const cv::Mat panel = cv::imread((out / (std::string(pair) + "_panel.png")).string());
    EXPECT_EQ(panel.size(), cv::Size(4 * 320, saa::sim::kPanelTitleRows + 240 + saa::sim::kPanelBarRows)) << pair;
  }
  EXPECT_TRUE(fs::exists(out / "stereo_scores.json"));
  fs::remove_all(out);
}

TEST(RenderCli, BadTimeExitsTwoAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / ("saa_render_bad_" + std::to_string(::getpid()));
  EXPECT_EQ(Exec("render " + kHover + " --time 99 --out " + out.string()), 2);
  EXPECT_EQ(Exec("render " + kHover + " --time -1 --out " + out.string()), 2);
  EXPECT_EQ(Exec("render " + kHover + " --time 0.5 --out " + out.string() + " --set vehicle=../models/mini.yaml"), 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
