// Image files and pictures for stereo: KITTI disparity PNGs, colourised disparity,
// error maps and the diagnostic panel (left | ours | ground truth | error).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace saa::sim {

// Largest image read [px]: 2 GB at about 64 bytes a pixel (the image, census codes,
// disparities and outputs), and at most 32768 on a side.
inline constexpr double kMaxImagePixels = 33554432;  // 2^25
inline constexpr int kMaxImageSide = 32768;

// Reads an 8-bit image as gray (colour images are converted); InputError if it
// cannot be read, or if it (or a PNG's header, checked before decoding) is larger
// than kMaxImagePixels / kMaxImageSide.
cv::Mat1b ReadGray(const std::string& path, const std::string& what);

// KITTI convention: 16-bit PNG, value = disparity x 256, 0 = invalid.
void WriteKittiDisparity(const std::string& path, const cv::Mat1f& disparity);
cv::Mat1f ReadKittiDisparity(const std::string& path);

// Disparity in [0, max_disp) as a colour image (near = warm); invalid is black.
cv::Mat3b ColorizeDisparity(const cv::Mat1f& disparity, double max_disp);
// |estimate - gt| on a 0..3 px colour ramp; no estimate is black, no ground truth gray.
cv::Mat3b ErrorMap(const cv::Mat1f& estimate, const cv::Mat1f& gt);
// left | ours | ground truth | error, side by side (ours or gt may be empty); the
// disparities share a colour scale set by the ground truth's 99th percentile.
// Titled (kPanelTitleRows above) and with colour bars in pixels of disparity and of
// error below (kPanelBarRows).
inline constexpr int kPanelTitleRows = 20, kPanelBarRows = 30;
cv::Mat3b StereoPanel(const cv::Mat1b& left, const cv::Mat1f& ours, const cv::Mat1f& gt, double max_disp);

// ASCII PLY of points [m].
void WritePly(const std::string& path, const std::vector<Eigen::Vector3d>& points);

// The renderer's R, G, B channel order as OpenCV's B, G, R (for imwrite).
cv::Mat3b RgbToBgr(const cv::Mat3b& rgb);

// Writes an image atomically (encoded in memory, then WriteFileAtomic).
void WriteImage(const std::string& path, const cv::Mat& image);
// The encoded bytes of an image in the format of path's extension; throws
// std::runtime_error if OpenCV has no encoder for it.
std::string EncodeImage(const std::string& path, const cv::Mat& image);
// The KITTI 16-bit image of a disparity (see WriteKittiDisparity), and the PLY text.
cv::Mat1w KittiDisparity(const cv::Mat1f& disparity);
std::string PlyText(const std::vector<Eigen::Vector3d>& points);

}  // namespace saa::sim
