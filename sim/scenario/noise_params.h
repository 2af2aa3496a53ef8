// Perception noise as a scenario declares it (`noise:`): the paper's error sources
// made explicit (sensor noise, stereo desynchronisation, matcher outliers, dropped
// frames, attitude error). sim/saa/noise.h applies them.
#pragma once

namespace saa::sim {

// Most spurious blobs per pair on average: 1000 disks of 6 px cover a 320 x 240
// image many times over, and each costs a draw and a disk every frame.
inline constexpr double kMaxBlobsPerFrame = 1000;
inline constexpr int kMaxBlobRadiusPx = 1000;  // beyond any rendered image [px]

struct NoiseParams {
  double image_sigma = 0;         // Gaussian pixel noise, std dev [gray levels]; 0 = off
  int right_offset_steps = 0;     // right cameras render this many physics steps late (desync)
  double blobs_per_frame = 0;     // mean number of spurious disparity blobs per pair (Poisson)
  int blob_radius_px = 6;         // blob radius [px]: about a grid cell at a few metres
  double blob_min_disp_px = 8;    // blob disparity range [px]: 8..40 puts them 1-4.5 m away
  double blob_max_disp_px = 40;
  double drop_prob = 0;           // probability a perception frame is lost
  double attitude_sigma_deg = 0;  // roll/pitch error of the attitude the SAA is given [deg]
  bool any() const {
    return image_sigma > 0 || right_offset_steps > 0 || blobs_per_frame > 0 || drop_prob > 0 ||
           attitude_sigma_deg > 0;
  }
};

}  // namespace saa::sim
