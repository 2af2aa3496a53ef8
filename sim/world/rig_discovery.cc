#include "sim/world/rig_discovery.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "sim/base/errors.h"

namespace saa::sim {
namespace {

// Largest angle between L's and R's orientations [rad]: at f = 200 px it shifts
// the image by 0.02 px, far below what block matching resolves, while it still
// catches a wrongly typed axis.
constexpr double kMaxRotationMismatch_rad = 1e-4;
// Largest offset of R from L's +x_C axis [m]: a 0.1 mm vertical offset is a
// vertical disparity of 0.04 px at 0.5 m with f = 200 px, so rows stay rectified.
constexpr double kMaxOffAxis_m = 1e-4;
// Largest fovy difference between L and R [deg]: the rig has one set of intrinsics.
constexpr double kMaxFovyMismatch_deg = 1e-6;

// Where the usual pairs go in the output; others follow by name.
int PairRank(const std::string& name) {
  if (name == "front") return 0;
  if (name == "left") return 1;
  if (name == "right") return 2;
  return 3;
}

std::string CameraName(const mjModel* m, int cam) {
  const char* n = mj_id2name(m, mjOBJ_CAMERA, cam);
  return n != nullptr ? std::string(n) : std::string("#").append(std::to_string(cam));
}

std::string BodyName(const mjModel* m, int body) {
  const char* n = mj_id2name(m, mjOBJ_BODY, body);
  return n != nullptr ? std::string(n) : std::string("#").append(std::to_string(body));
}

// The camera's MuJoCo frame relative to its body, turned to the OpenCV frame C.
Eigen::Isometry3d CameraPoseInBody(const mjModel* m, int cam) {
  const mjtNum* q = m->cam_quat + 4 * cam;  // w, x, y, z
  const Eigen::Matrix3d R_BCm = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  const Eigen::Matrix3d R_CmC = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear() = R_BCm * R_CmC;
  X_BC.translation() = Eigen::Vector3d(m->cam_pos[3 * cam], m->cam_pos[3 * cam + 1], m->cam_pos[3 * cam + 2]);
  return X_BC;
}

// The rig of one complete pair, after checking that it is a rectified stereo pair.
RigBinding BindPair(const mjModel* m, const std::string& body, const std::string& pair, int cam_l, int cam_r,
                    int width, int height) {
  const std::string name_l = pair + "_l";
  const std::string name_r = pair + "_r";
  for (int cam : {cam_l, cam_r}) {
    if (m->cam_mode[cam] != mjCAMLIGHT_FIXED) {
      throw InputError("camera '" + CameraName(m, cam) + "' on body '" + body +
                       "': expected mode=\"fixed\" so that it moves rigidly with the body");
    }
  }
  const double fovy_deg = m->cam_fovy[cam_l];
  if (!(fovy_deg > 0 && fovy_deg < 180)) {
    throw InputError("camera '" + name_l + "' on body '" + body + "': fovy " + std::to_string(fovy_deg) +
                     " deg; expected a field of view in (0, 180) deg");
  }
  if (std::abs(m->cam_fovy[cam_r] - fovy_deg) > kMaxFovyMismatch_deg) {
    throw InputError("camera '" + name_r + "' on body '" + body + "': fovy " +
                     std::to_string(m->cam_fovy[cam_r]) + " deg; expected the same as '" + name_l + "' (" +
                     std::to_string(fovy_deg) + " deg)");
  }
  const Eigen::Isometry3d X_BL = CameraPoseInBody(m, cam_l);
  const Eigen::Isometry3d X_BR = CameraPoseInBody(m, cam_r);
  const double mismatch_rad = Eigen::AngleAxisd(X_BL.linear().transpose() * X_BR.linear()).angle();
  if (mismatch_rad > kMaxRotationMismatch_rad) {
    throw InputError("camera '" + name_r + "' on body '" + body + "': orientation differs from '" + name_l +
                     "' by " + std::to_string(mismatch_rad * 180 / M_PI) +
                     " deg; expected the same orientation");
  }
  const Eigen::Vector3d p_LR_L = X_BL.inverse() * X_BR.translation();  // R's position in L [m]
  if (!(p_LR_L.x() > kMaxOffAxis_m) || std::hypot(p_LR_L.y(), p_LR_L.z()) > kMaxOffAxis_m) {
    std::ostringstream msg;
    msg << "camera '" << name_r << "' on body '" << body << "': sits at (" << p_LR_L.x() << ", " << p_LR_L.y()
        << ", " << p_LR_L.z() << ") m in '" << name_l
        << "' (x right, y down, z forward); expected it displaced along +x, to the image's right";
    throw InputError(msg.str());
  }
  RigBinding b;
  b.rig.name = pair;
  b.rig.camera = geometry::CameraFromFovy(width, height, fovy_deg);
  b.rig.baseline_m = p_LR_L.norm();
  b.rig.X_BL = X_BL;
  b.cam_l = cam_l;
  b.cam_r = cam_r;
  return b;
}

}  // namespace

std::vector<RigBinding> DiscoverRigs(const mjModel* m, int body_id, int width, int height) {
  if (m == nullptr) {
    throw std::invalid_argument("DiscoverRigs: null model");
  }
  if (body_id < 0 || body_id >= m->nbody) {
    throw std::out_of_range("DiscoverRigs: body id " + std::to_string(body_id) + " is not in [0, " +
                            std::to_string(m->nbody) + ")");
  }
  if (width < 1 || height < 1) {
    throw std::invalid_argument("DiscoverRigs: image size must be positive");
  }
  const std::string body = BodyName(m, body_id);

  struct Pair {
    int cam_l = -1;
    int cam_r = -1;
  };
  std::map<std::string, Pair> pairs;  // by pair name
  for (int cam = 0; cam < m->ncam; ++cam) {
    if (m->cam_bodyid[cam] != body_id) continue;
    const std::string name = CameraName(m, cam);
    if (name.size() < 3 || name[name.size() - 2] != '_') continue;
    const char side = name.back();
    if (side != 'l' && side != 'r') continue;
    Pair& p = pairs[name.substr(0, name.size() - 2)];
    (side == 'l' ? p.cam_l : p.cam_r) = cam;
  }

  std::vector<RigBinding> rigs;
  for (const auto& [pair, p] : pairs) {
    if (p.cam_l < 0 || p.cam_r < 0) {
      const std::string have = pair + (p.cam_l < 0 ? "_r" : "_l");
      const std::string missing = pair + (p.cam_l < 0 ? "_l" : "_r");
      const int elsewhere = mj_name2id(m, mjOBJ_CAMERA, missing.c_str());
      throw InputError("camera '" + have + "' on body '" + body + "': its partner '" + missing + "' " +
                       (elsewhere < 0 ? std::string("does not exist")
                                      : "is on body '" + BodyName(m, m->cam_bodyid[elsewhere]) + "'") +
                       "; expected both cameras of the pair on body '" + body + "'");
    }
    rigs.push_back(BindPair(m, body, pair, p.cam_l, p.cam_r, width, height));
  }
  // The map already sorts by name, so a stable sort by rank keeps the others by name.
  std::stable_sort(rigs.begin(), rigs.end(), [](const RigBinding& a, const RigBinding& b) {
    return PairRank(a.rig.name) < PairRank(b.rig.name);
  });
  return rigs;
}

int HideBodyFromCameras(mjModel* m, int body_id) {
  if (m == nullptr || body_id < 0 || body_id >= m->nbody) {
    throw std::out_of_range("HideBodyFromCameras: no body " + std::to_string(body_id));
  }
  int moved = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    while (b != 0 && b != body_id) b = m->body_parentid[b];
    if (b == body_id && m->geom_group[g] < kVehicleGeomGroup) {
      m->geom_group[g] = kVehicleGeomGroup;
      ++moved;
    }
  }
  return moved;
}

}  // namespace saa::sim
