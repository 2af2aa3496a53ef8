// Rendered stereo frames of the tree-approach world for benchmarks and scoring:
// the M100's front, left and right pairs, with the tree 2, 4 and 7 m away (turning
// the drone so the tree is in the pair's view: on its axis for the front pair, 20 deg
// to one side for the left and right pairs), and ground-truth disparity f b / Z.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/stereo/reproject.h"
#include "sim/render/renderer.h"
#include "sim/world/rig_discovery.h"
#include "sim/world/world.h"

namespace saa::bench {

struct StereoFrame {
  std::string name;        // e.g. "front_4m"
  cv::Mat1b left, right;   // rendered gray pair
  cv::Mat1f gt;            // ground-truth disparity of the left image [px]
};

inline std::vector<StereoFrame> RenderTreeFrames() {
  const std::string src = SAA_SOURCE_DIR;
  sim::ModelPtr m = sim::LoadComposedModel(src + "/models/worlds/tree.xml", src + "/models/m100.xml");
  sim::DataPtr d(mj_makeData(m.get()));
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "m100");
  const int qadr = m->jnt_qposadr[m->body_jntadr[body]];
  sim::Renderer r(m.get());
  const auto rigs = sim::DiscoverRigs(m.get(), body, r.width(), r.height());
  const Eigen::Vector2d tree(6, 0);  // trunk axis, world [m] (models/worlds/tree.xml)
  std::vector<StereoFrame> frames;
  for (const auto& rig : rigs) {
    // The yaw that points this pair's optical axis at the tree.
    const Eigen::Vector3d z_B = rig.rig.X_BL.rotation().col(2);
    const double pair_yaw = std::atan2(z_B.y(), z_B.x());
    for (const double dist : {2.0, 4.0, 7.0}) {
      // Body yaw so the pair looks along +x_W, turned 20 deg for the side pairs.
      const double off = rig.rig.name == "left" ? 0.35 : rig.rig.name == "right" ? -0.35 : 0.0;
      const double yaw = -pair_yaw + off;
      const Eigen::Vector2d p = tree - Eigen::Vector2d(dist, 0);
      double* q = d->qpos + qadr;
      q[0] = p.x();
      q[1] = p.y();
      q[2] = 2.0;
      q[3] = std::cos(yaw / 2);
      q[4] = q[5] = 0;
      q[6] = std::sin(yaw / 2);
      mj_forward(m.get(), d.get());
      r.UpdateScene(d.get());
      const sim::RenderedView l = r.RenderCamera(rig.cam_l, false, true);
      const sim::RenderedView rr = r.RenderCamera(rig.cam_r, false, false);
      StereoFrame f;
      f.name = rig.rig.name + "_" + std::to_string(static_cast<int>(dist)) + "m";
      f.left = l.gray.clone();
      f.right = rr.gray.clone();
      f.gt = stereo::DisparityFromDepth(l.depth_m, rig.rig.camera.f_px, rig.rig.baseline_m);
      frames.push_back(std::move(f));
    }
  }
  return frames;
}

}  // namespace saa::bench
