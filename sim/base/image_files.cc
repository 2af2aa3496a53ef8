#include "sim/base/image_files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/stereo/disparity.h"
#include "sim/base/errors.h"
#include "sim/base/atomic_file.h"

namespace saa::sim {

namespace {

// Throws InputError unless w x h is within the image budget.
void CheckImageSize(double w, double h, const std::string& where) {
  if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImagePixels) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  ": %.0fx%.0f pixels is beyond the image budget (at most %d on a side and %.0f pixels: 2 GB at "
                  "about 64 bytes a pixel)",
                  w, h, kMaxImageSide, kMaxImagePixels);
    throw InputError(where + buf);
  }
}

// The size a PNG's IHDR chunk claims, read before decoding: a 1 kB file may claim
// 100000 x 100000 pixels. Nothing for files that are not PNG.
void CheckPngHeader(const std::string& path, const std::string& where) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof h)) return;
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(kSignature, kSignature + 8, h) || !std::equal(h + 12, h + 16, "IHDR")) return;
  auto be32 = [&](int o) { return (uint32_t{h[o]} << 24) | (uint32_t{h[o + 1]} << 16) | (uint32_t{h[o + 2]} << 8) | h[o + 3]; };
  CheckImageSize(be32(16), be32(20), where);
}

// imread, with OpenCV's own errors (a decoder's limits, a corrupt file) as bad input.
cv::Mat ReadImage(const std::string& path, const std::string& where) {
  CheckPngHeader(path, where);
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(where + ": cannot read an image from this file (" + e.msg + ")");
  }
  if (!img.empty()) CheckImageSize(img.cols, img.rows, where);
  return img;
}

}  // namespace

cv::Mat1b ReadGray(const std::string& path, const std::string& what) {
  cv::Mat img = ReadImage(path, what + " " + path);
  if (img.empty()) throw InputError(what + " " + path + ": cannot read an image from this file");
  if (img.depth() != CV_8U) throw InputError(what + " " + path + ": expected an 8-bit image");
  if (img.channels() == 3) cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
  if (img.channels() != 1) throw InputError(what + " " + path + ": expected a gray or colour image");
  return img;
}

cv::Mat3b RgbToBgr(const cv::Mat3b& rgb) {
  cv::Mat3b bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

std::string EncodeImage(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> buf;
  const auto dot = path.rfind('.');
  bool ok = false;
  try {
    ok = dot != std::string::npos && cv::imencode(path.substr(dot), image, buf);
  } catch (const cv::Exception&) {  // no encoder for this extension
  }
  if (!ok) throw std::runtime_error("cannot encode image " + path);
  return std::string(buf.begin(), buf.end());
}

void WriteImage(const std::string& path, const cv::Mat& image) { WriteFileAtomic(path, EncodeImage(path, image)); }

void WriteKittiDisparity(const std::string& path, const cv::Mat1f& disparity) {
  WriteImage(path, KittiDisparity(disparity));
}

cv::Mat1w KittiDisparity(const cv::Mat1f& disparity) {
  cv::Mat1w out(disparity.size(), 0);
  for (int y = 0; y < disparity.rows; ++y) {
    for (int x = 0; x < disparity.cols; ++x) {
      const float d = disparity(y, x);
      // 0 means invalid, so a valid d = 0 (infinitely far) is stored as the smallest step.
      if (stereo::IsValidDisparity(d)) out(y, x) = static_cast<uint16_t>(std::clamp(std::lround(d * 256.0), 1L, 65535L));
    }
  }
  return out;
}

cv::Mat1f ReadKittiDisparity(const std::string& path) {
  const cv::Mat img = ReadImage(path, path);
  if (img.empty() || img.type() != CV_16UC1) throw InputError(path + ": expected a 16-bit gray PNG (KITTI disparity)");
  cv::Mat1f d(img.size(), stereo::kInvalidDisparity);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const uint16_t v = img.at<uint16_t>(y, x);
      if (v) d(y, x) = v / 256.0f;
    }
  }
  return d;
}

cv::Mat3b ColorizeDisparity(const cv::Mat1f& disparity, double max_disp) {
  cv::Mat1b scaled(disparity.size(), 0);
  cv::Mat1b valid(disparity.size(), 0);
  for (int y = 0; y < disparity.rows; ++y) {
    for (int x = 0; x < disparity.cols; ++x) {
      const float d = disparity(y, x);
      if (!stereo::IsValidDisparity(d)) continue;
      scaled(y, x) = static_cast<uchar>(std::clamp(255.0 * d / max_disp, 0.0, 255.0));
      valid(y, x) = 255;
    }
  }
  cv::Mat3b color;
  cv::applyColorMap(scaled, color, cv::COLORMAP_JET);
  color.setTo(cv::Scalar::all(0), ~valid);
  return color;
}

cv::Mat3b ErrorMap(const cv::Mat1f& estimate, const cv::Mat1f& gt) {
  cv::Mat1b scaled(estimate.size(), 0);
  cv::Mat3b out(estimate.size(), cv::Vec3b(0, 0, 0));
  cv::Mat1b has(estimate.size(), 0);
  for (int y = 0; y < estimate.rows; ++y) {
    for (int x = 0; x < estimate.cols; ++x) {
      const float d = estimate(y, x), g = gt(y, x);
      if (!stereo::IsValidDisparity(d)) continue;
      if (!stereo::IsValidDisparity(g)) {
        out(y, x) = cv::Vec3b(128, 128, 128);
        continue;
      }
      scaled(y, x) = static_cast<uchar>(std::clamp(255.0 * std::abs(d - g) / 3.0, 0.0, 255.0));
      has(y, x) = 255;
    }
  }
  cv::Mat3b ramp;
  cv::applyColorMap(scaled, ramp, cv::COLORMAP_HOT);
  ramp.copyTo(out, has);
  return out;
}

namespace {

void Text(cv::Mat3b& img, const std::string& text, cv::Point at, double scale = 0.42) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

// A horizontal colour bar of `map` over [0, top] in `unit`, labelled at both ends and the middle.
void ColourBar(cv::Mat3b& strip, int x0, int width, int map, double top, const std::string& unit) {
  cv::Mat1b ramp(1, width);
  for (int x = 0; x < width; ++x) ramp(0, x) = static_cast<uchar>(255.0 * x / std::max(1, width - 1));
  cv::Mat3b bar;
  cv::applyColorMap(ramp, bar, map);
  cv::resize(bar, bar, {width, 8}, 0, 0, cv::INTER_NEAREST);
  bar.copyTo(strip(cv::Rect(x0, 4, width, 8)));
  char a[32], b[32];
  std::snprintf(a, sizeof a, "%.3g", 0.5 * top);
  std::snprintf(b, sizeof b, "%.3g %s", top, unit.c_str());
  Text(strip, "0", {x0, 26}, 0.38);
  Text(strip, a, {x0 + width / 2 - 8, 26}, 0.38);
  Text(strip, b, {x0 + width - 7 * static_cast<int>(std::strlen(b)), 26}, 0.38);
}

}  // namespace

cv::Mat3b StereoPanel(const cv::Mat1b& left, const cv::Mat1f& ours, const cv::Mat1f& gt, double max_disp) {
  // One colour scale for ours and the ground truth: the nearest 1 % of the truth (of
  // ours on a frame without truth) sets it, so far scenes do not all come out one colour.
  double scale = max_disp;
  if (const cv::Mat1f& ref = gt.empty() ? ours : gt; !ref.empty()) {
    std::vector<float> v;
    for (const float d : ref) {
      if (stereo::IsValidDisparity(d)) v.push_back(d);
    }
    if (!v.empty()) {
      std::nth_element(v.begin(), v.begin() + v.size() * 99 / 100, v.end());
      scale = std::clamp<double>(v[v.size() * 99 / 100], 4.0, max_disp);
    }
  }
  std::vector<cv::Mat> tiles;
  cv::Mat3b l;
  cv::cvtColor(left, l, cv::COLOR_GRAY2BGR);
  tiles.push_back(l);
  // A tile without its data says why instead of staying black.
  auto blank = [&left](const char* why) {
    cv::Mat3b b(left.size(), cv::Vec3b(60, 60, 60));
    Text(b, why, {10, b.rows / 2}, 0.45);
    return b;
  };
  tiles.push_back(ours.empty() ? blank("no disparity") : ColorizeDisparity(ours, scale));
  tiles.push_back(gt.empty() ? blank("frame not scored: no truth") : ColorizeDisparity(gt, scale));
  tiles.push_back(ours.empty() || gt.empty() ? blank("frame not scored: no truth") : ErrorMap(ours, gt));
  cv::Mat3b images;
  cv::hconcat(tiles, images);

  // Titles above each tile, colour bars with units below: the panel reads on its own.
  const int w = left.cols;
  cv::Mat3b head(kPanelTitleRows, images.cols, cv::Vec3b(40, 40, 40));
  const char* titles[] = {"left image", "our disparity (black: none)", "truth disparity",
                          "error |ours - truth| (grey: no truth)"};
  for (int i = 0; i < 4; ++i) Text(head, titles[i], {i * w + 6, 14});
  cv::Mat3b foot(kPanelBarRows, images.cols, cv::Vec3b(40, 40, 40));
  ColourBar(foot, w + 10, 2 * w - 20, cv::COLORMAP_JET, scale, "px disparity");
  ColourBar(foot, 3 * w + 10, w - 20, cv::COLORMAP_HOT, 3.0, "px error");
  cv::Mat3b panel;
  cv::vconcat(std::vector<cv::Mat>{head, images, foot}, panel);
  return panel;
}

void WritePly(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  WriteFileAtomic(path, PlyText(points));
}

std::string PlyText(const std::vector<Eigen::Vector3d>& points) {
  std::ostringstream os;
  os << "ply\nformat ascii 1.0\nelement vertex " << points.size()
     << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : points) os << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  return os.str();
}

}  // namespace saa::sim
