// Perception noise, the paper's error sources made explicit: sensor noise,
// stereo desynchronisation, matcher outliers, dropped frames and attitude error.
// Every draw comes from the run's seeded generator.
#pragma once

#include <random>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim/scenario/noise_params.h"

namespace saa::sim {

// Adds zero-mean Gaussian noise to an 8-bit image, saturating.
void AddImageNoise(cv::Mat1b& img, double sigma, std::mt19937_64& rng);

// Paints spurious constant-disparity disks into a disparity image; returns how many.
// Throws std::invalid_argument beyond kMaxBlobsPerFrame or kMaxBlobRadiusPx.
int AddDisparityBlobs(cv::Mat1f& disparity, const NoiseParams& p, std::mt19937_64& rng);

// R_WB perturbed by a random roll/pitch rotation of std dev sigma_deg.
Eigen::Matrix3d PerturbAttitude(const Eigen::Matrix3d& R_WB, double sigma_deg, std::mt19937_64& rng);

}  // namespace saa::sim
