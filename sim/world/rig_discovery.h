// Stereo rigs read from a vehicle's MJCF cameras, so
// the intrinsics, baseline and mounting pose are typed once, in the model.
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "core/geometry/camera.h"

namespace saa::sim {

// A stereo rig and the model cameras that render it.
struct RigBinding {
  geometry::StereoRig rig;  // name, intrinsics, baseline and X_BL, all from the model
  int cam_l = -1;           // model camera id of the left (base) camera L
  int cam_r = -1;           // model camera id of the right camera R
};

// Finds every camera pair <pair>_l / <pair>_r attached directly to body body_id
// (whose frame is taken as B). Other cameras on the body are ignored.
// - Intrinsics: CameraFromFovy(width, height, fovy) of the pair's common fovy.
// - X_BL: L's pose relative to the body, with MuJoCo's camera axes (look along
//   -z, y up) turned to C's (x right, y down, z forward): R_CmujocoC = diag(1, -1, -1).
// - Baseline: the distance from L to R.
// Throws InputError naming the camera if a pair is incomplete, a camera is not
// fixed to the body, the fovys or orientations differ, or R is not displaced
// along +x_C of L. Rigs come in the order front, left, right, then others by name;
// the list is empty if the body has no pairs.
std::vector<RigBinding> DiscoverRigs(const mjModel* m, int body_id, int width, int height);

// The geom group the renderer's camera views leave out (they show groups 0-2).
inline constexpr int kVehicleGeomGroup = 3;

// Hides a body and everything attached below it from the camera views, by body:
// its geoms in groups 0-2 (Menagerie puts visual meshes in group 2) move to
// kVehicleGeomGroup; geoms in groups 3-5 stay where they are. Groups only affect
// drawing, never contacts. Returns how many geoms moved.
int HideBodyFromCameras(mjModel* m, int body_id);

}  // namespace saa::sim
