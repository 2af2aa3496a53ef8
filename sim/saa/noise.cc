#include "sim/saa/noise.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace saa::sim {

void AddImageNoise(cv::Mat1b& img, double sigma, std::mt19937_64& rng) {
  if (sigma <= 0) return;
  std::normal_distribution<double> n(0.0, sigma);
  for (auto& v : img) v = cv::saturate_cast<uchar>(v + n(rng));
}

int AddDisparityBlobs(cv::Mat1f& disparity, const NoiseParams& p, std::mt19937_64& rng) {
  if (p.blobs_per_frame <= 0) return 0;
  if (!(p.blobs_per_frame <= kMaxBlobsPerFrame) || p.blob_radius_px < 0 || p.blob_radius_px > kMaxBlobRadiusPx) {
    throw std::invalid_argument("noise: blobs_per_frame or blob_radius_px beyond its bound");
  }
  std::poisson_distribution<int> count(p.blobs_per_frame);
  std::uniform_int_distribution<int> ux(0, disparity.cols - 1), uy(0, disparity.rows - 1);
  std::uniform_real_distribution<float> ud(static_cast<float>(p.blob_min_disp_px), static_cast<float>(p.blob_max_disp_px));
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    const cv::Point c(ux(rng), uy(rng));
    cv::circle(disparity, c, p.blob_radius_px, cv::Scalar(ud(rng)), cv::FILLED);
  }
  return n;
}

Eigen::Matrix3d PerturbAttitude(const Eigen::Matrix3d& R_WB, double sigma_deg, std::mt19937_64& rng) {
  if (sigma_deg <= 0) return R_WB;
  std::normal_distribution<double> n(0.0, sigma_deg * M_PI / 180.0);
  const double roll = n(rng), pitch = n(rng);
  return R_WB * (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
}

}  // namespace saa::sim
