// `saa_sim stereo` on image files: the KITTI PNG round trip, the disparity of a
// known shift, and bad inputs exiting 2.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/stereo/disparity.h"
#include "sim/base/image_files.h"

namespace saa::sim {
namespace {

namespace fs = std::filesystem;
const std::string kSim = std::string(SAA_BINARY_DIR) + "/bin/saa_sim";

int Exec(const std::string& args, std::string* err = nullptr) {
  FILE* p = popen((kSim + " " + args + " 2>&1 >/dev/null").c_str(), "r");
  std::string out;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  if (err) *err = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class StereoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("saa_stereo_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }

  // A blurred random-dot pair, the right image shifted by `shift` px.
  void WritePair(int w, int h, int shift) {
    std::mt19937 rng(7);
    cv::Mat1b base(h, w + shift);
    for (auto& v : base) v = static_cast<uchar>(rng() & 0xFF);
    cv::GaussianBlur(base, base, cv::Size(3, 3), 0.7);
    // right(x) = left(x + shift): a point at left column x is at x - shift on the right.
    cv::imwrite(P("l.png"), base(cv::Rect(0, 0, w, h)));
    cv::imwrite(P("r.png"), base(cv::Rect(shift, 0, w, h)));
  }
  fs::path dir_;
};

TEST_F(StereoCli, KittiPngRoundTripsToA256thOfAPixel) {
  cv::Mat1f d(5, 7, stereo::kInvalidDisparity);
  d(1, 2) = 12.5f;
  d(3, 4) = 63.99f;
  d(4, 6) = 0.25f;
  WriteKittiDisparity(P("d.png"), d);
  const cv::Mat raw = cv::imread(P("d.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(1, 2), 12.5 * 256);
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 0);  // invalid
  const cv::Mat1f back = ReadKittiDisparity(P("d.png"));
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      if (stereo::IsValidDisparity(d(y, x))) {
        EXPECT_NEAR(back(y, x), d(y, x), 0.5 / 256);  // quantisation step
      } else {
        EXPECT_FALSE(stereo::IsValidDisparity(back(y, x)));
      }
    }
  }
}

TEST_F(StereoCli, KnownShiftOnAnyImageSize) {
  WritePair(201, 97, 9);  // odd sizes: nothing assumes 320x240
  ASSERT_EQ(Exec("stereo --left " + P("l.png") + " --right " + P("r.png") + " --out " + P("d.png") +
                 " --color " + P("c.png") + " --focal-px 100 --baseline-m 0.1 --points " + P("p.ply")),
            0);
  const cv::Mat1f d = ReadKittiDisparity(P("d.png"));
  ASSERT_EQ(d.size(), cv::Size(201, 97));
  int good = 0, valid = 0;
  for (const float v : d) {
    if (!stereo::IsValidDisparity(v)) continue;
    ++valid;
    good += std::abs(v - 9) < 0.25;
  }
  EXPECT_GT(valid, 201 * 97 / 3);
  EXPECT_GT(good, 0.95 * valid);
  EXPECT_TRUE(fs::exists(P("c.png")));
  EXPECT_TRUE(fs::exists(P("p.ply")));
}

TEST_F(StereoCli, BadInputsExitTwo) {
  WritePair(120, 60, 4);
  cv::imwrite(P("small.png"), cv::Mat1b(60, 100, uchar(0)));
  std::ofstream(P("junk.png")) << "not an image";
  std::string err;
  const std::string lr = " --out " + P("d.png");
  EXPECT_EQ(Exec("stereo --left " + P("missing.png") + " --right " + P("r.png") + lr, &err), 2);
  EXPECT_NE(err.find("missing.png"), std::string::npos) << err;
  EXPECT_EQ(Exec("stereo --left " + P("junk.png") + " --right " + P("r.png") + lr, &err), 2);
  EXPECT_NE(err.find("junk.png"), std::string::npos) << err;
  EXPECT_EQ(Exec("stereo --left " + P("l.png") + " --right " + P("small.png") + lr, &err), 2);
  EXPECT_NE(err.find("one size"), std::string::npos) << err;
  EXPECT_EQ(Exec("stereo --left " + P("l.png") + " --right " + P("r.png") + lr + " --max-disp 50", &err), 2);
  EXPECT_EQ(Exec("stereo --left " + P("l.png") + " --right " + P("r.png") + lr + " --points " + P("p.ply"), &err), 2);
  EXPECT_NE(err.find("--focal-px"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(P("d.png")));
}

}  // namespace
}  // namespace saa::sim
