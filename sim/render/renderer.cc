#include "sim/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "sim/base/errors.h"
#include "sim/render/gl_context.h"

namespace saa::sim {
namespace {

// Geom groups below this are the world the stereo cameras see; the vehicle's
// geoms are in group 3 (and MuJoCo hides 4-5 by default too).
constexpr int kFirstHiddenGeomGroup = 3;

// MuJoCo 2.2.2 draws the skybox as a cube of half-size 0.7 * far centred on the
// camera, and it writes depth; its nearest point seen through a pixel was measured
// at 0.6954 * far. With a skybox, hits at least this far along the ray are sky.
constexpr double kSkyboxNearestFraction = 0.69;  // of the far plane distance

// Scene room beyond the model's own geoms and sites: decorations a free view may
// enable (contacts, frames, tendon segments) and geoms diagnostic code appends.
constexpr int kSpareSceneGeoms = 2000;

// The camera views' options: the world's geoms only. Sites, joints, actuators and
// rangefinder rays are drawn as decorations that a real camera would not see.
mjvOption CameraViewOptions() {
  mjvOption opt;
  mjv_defaultOption(&opt);
  for (int g = 0; g < mjNGROUP; ++g) {
    opt.geomgroup[g] = g < kFirstHiddenGeomGroup;
    opt.skingroup[g] = g < kFirstHiddenGeomGroup;
    opt.sitegroup[g] = 0;
    opt.jointgroup[g] = 0;
    opt.actuatorgroup[g] = 0;
  }
  opt.flags[mjVIS_RANGEFINDER] = 0;
  return opt;
}

std::string ModelName(const mjModel* m) { return m->names != nullptr ? std::string(m->names) : ""; }

}  // namespace

struct Renderer::Impl {
  const mjModel* m = nullptr;
  mjData* d = nullptr;        // state of the last UpdateScene; null before it
  mjvScene scn;               // geoms [0, built_ngeom) from the last build, then appended ones
  mjrContext con;             // GL resources (offscreen FBO, textures, meshes) of m
  bool scene_made = false;    // whether scn holds allocations to free
  bool context_made = false;  // whether con holds GL resources to free
  mjvOption camera_opt = CameraViewOptions();
  mjvCamera scene_cam;             // the camera the scene is built with; each view then sets its own
  int built_ngeom = 0;             // geoms the last mjv_updateScene wrote
  bool built_for_cameras = false;  // whether scn was last built with camera_opt
  double near_m = 0;               // near clipping plane [m]
  double far_m = 0;                // far clipping plane [m]
  bool has_skybox = false;         // whether m has a skybox texture
  cv::Mat3b raw_rgb;               // read-back in MuJoCo's bottom-up row order, R, G, B
  cv::Mat1f raw_depth;             // read-back depth buffer in [0, 1], bottom-up
  cv::Mat1b raw_gray;              // gray of raw_rgb, bottom-up

  ~Impl() {
    if (context_made) {
      MakeGlContextCurrent();  // mjr_freeContext deletes GL objects of this context
      mjr_freeContext(&con);
    }
    if (scene_made) {
      mjv_freeScene(&scn);
    }
  }

  void RequireScene() const {
    if (d == nullptr) {
      throw std::logic_error("Renderer: call UpdateScene before rendering");
    }
  }

  // Rebuilds the scene from d with opt, keeping the geoms appended since the last build.
  void Build(const mjvOption& opt, mjvCamera* cam) {
    const std::vector<mjvGeom> appended(scn.geoms + built_ngeom, scn.geoms + scn.ngeom);
    mjv_updateScene(m, d, &opt, nullptr, cam, mjCAT_ALL, &scn);
    built_ngeom = scn.ngeom;
    if (static_cast<int>(appended.size()) > scn.maxgeom - scn.ngeom) {
      throw std::length_error("Renderer: no scene room left for " + std::to_string(appended.size()) +
                              " appended geoms");
    }
    std::copy(appended.begin(), appended.end(), scn.geoms + scn.ngeom);
    scn.ngeom += static_cast<int>(appended.size());
  }

  // Draws the first ngeom scene geoms with the scene's camera and reads them back.
  void Raster(int ngeom, bool want_depth) {
    MakeGlContextCurrent();
    // Every Renderer has its own offscreen FBO in the one GL context: bind ours.
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
    const mjrRect viewport{0, 0, raw_rgb.cols, raw_rgb.rows};
    const int all = scn.ngeom;
    scn.ngeom = ngeom;
    mjr_render(viewport, &scn, &con);
    scn.ngeom = all;
    mjr_readPixels(raw_rgb.data, want_depth ? raw_depth.ptr<float>() : nullptr, viewport, &con);
  }

  // The read-back as a top-down view, for the camera the scene holds now.
  RenderedView Convert(bool want_rgb, bool want_depth) {
    RenderedView v;
    if (want_rgb) {
      cv::flip(raw_rgb, v.rgb, 0);
      cv::cvtColor(v.rgb, v.gray, cv::COLOR_RGB2GRAY);
    } else {
      GrayInto(v.gray);
    }
    if (want_depth) {
      ConvertDepth(&v.depth_m);
    }
    return v;
  }

  // The read-back's gray image, top-down, into gray (its storage kept at the right size).
  void GrayInto(cv::Mat1b& gray) {
    cv::cvtColor(raw_rgb, raw_gray, cv::COLOR_RGB2GRAY);
    cv::flip(raw_gray, gray, 0);
  }

  // z-depth [m] from the read-back depth buffer, top-down; +inf for sky.
  void ConvertDepth(cv::Mat1f* depth_m) const {
    const int h = raw_depth.rows;
    const int w = raw_depth.cols;
    depth_m->create(h, w);
    // Inverse of the perspective depth mapping; double because 1 - depth * k
    // cancels badly in float near the far plane.
    const double k = 1.0 - near_m / far_m;
    // The skybox test compares the squared distance along the pixel's ray,
    // z^2 (1 + ((x - cx)^2 + (y - cy)^2) / f^2), with the skybox's nearest point.
    const bool sky_has_depth = has_skybox && scn.flags[mjRND_SKYBOX];
    const double sky_ray2_m2 = std::pow(kSkyboxNearestFraction * far_m, 2);
    const mjvGLCamera& gl = scn.camera[0];
    const double f_px = h * gl.frustum_near / (gl.frustum_top - gl.frustum_bottom);  // symmetric frustum
    std::vector<double> ray2_x(w);  // ((x - cx) / f)^2 per column
    for (int c = 0; c < w; ++c) ray2_x[c] = std::pow((c - 0.5 * (w - 1)) / f_px, 2);
    for (int r = 0; r < h; ++r) {
      const float* src = raw_depth.ptr<float>(h - 1 - r);
      float* dst = depth_m->ptr<float>(r);
      const double ray2_y = 1.0 + std::pow((r - 0.5 * (h - 1)) / f_px, 2);
      for (int c = 0; c < w; ++c) {
        const double z = near_m / (1.0 - src[c] * k);
        // The buffer is cleared to exactly 1 where nothing was drawn.
        const bool sky = src[c] >= 1.0f || (sky_has_depth && z * z * (ray2_y + ray2_x[c]) >= sky_ray2_m2);
        dst[c] = sky ? std::numeric_limits<float>::infinity() : static_cast<float>(z);
      }
    }
  }
};

Renderer::Renderer(const mjModel* m) : impl_(std::make_unique<Impl>()) {
  if (m == nullptr) {
    throw std::invalid_argument("Renderer: null model");
  }
  Impl& s = *impl_;
  s.m = m;
  const int w = m->vis.global.offwidth;
  const int h = m->vis.global.offheight;
  const int max_size = GlMaxFramebufferSize();
  if (w < 1 || h < 1 || w > max_size || h > max_size) {
    throw InputError("model '" + ModelName(m) + "': <visual><global offwidth offheight> is " +
                     std::to_string(w) + " x " + std::to_string(h) + "; expected a framebuffer size in [1, " +
                     std::to_string(max_size) + "] px");
  }
  s.near_m = m->vis.map.znear * m->stat.extent;
  s.far_m = m->vis.map.zfar * m->stat.extent;
  if (!(s.near_m > 0 && s.far_m > s.near_m)) {
    throw InputError(
        "model '" + ModelName(m) + "': <visual><map znear zfar> times the extent gives clip planes " +
        std::to_string(s.near_m) + " m and " + std::to_string(s.far_m) + " m; expected 0 < near < far");
  }
  for (int t = 0; t < m->ntex; ++t) {
    s.has_skybox = s.has_skybox || m->tex_type[t] == mjTEXTURE_SKYBOX;
  }
  s.raw_rgb.create(h, w);
  s.raw_depth.create(h, w);
  mjv_defaultFreeCamera(m, &s.scene_cam);

  MakeGlContextCurrent();
  mjv_defaultScene(&s.scn);
  mjv_makeScene(m, &s.scn, m->ngeom + m->nsite + kSpareSceneGeoms);
  s.scene_made = true;
  mjr_defaultContext(&s.con);
  mjr_makeContext(m, &s.con, mjFONTSCALE_100);
  s.context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &s.con);
  if (s.con.currentBuffer != mjFB_OFFSCREEN || s.con.offWidth != w || s.con.offHeight != h) {
    throw std::runtime_error("Renderer: MuJoCo could not make a " + std::to_string(w) + " x " +
                             std::to_string(h) + " offscreen framebuffer");
  }
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::UpdateScene(mjData* d) {
  if (d == nullptr) {
    throw std::invalid_argument("Renderer::UpdateScene: null mjData");
  }
  Impl& s = *impl_;
  s.d = d;
  s.scn.ngeom = 0;  // drop the last frame's appended geoms
  s.built_ngeom = 0;
  s.Build(s.camera_opt, &s.scene_cam);
  s.built_for_cameras = true;
}

RenderedView Renderer::RenderCamera(int cam_id, bool want_rgb, bool want_depth) {
  RasterCamera(cam_id, want_depth);
  return impl_->Convert(want_rgb, want_depth);
}

void Renderer::RenderCameraGray(int cam_id, cv::Mat1b& gray) {
  RasterCamera(cam_id, false);
  impl_->GrayInto(gray);
}

void Renderer::RasterCamera(int cam_id, bool want_depth) {
  Impl& s = *impl_;
  s.RequireScene();
  if (cam_id < 0 || cam_id >= s.m->ncam) {
    throw std::out_of_range("Renderer::RenderCamera: camera id " + std::to_string(cam_id) +
                            " is not in [0, " + std::to_string(s.m->ncam) + ")");
  }
  if (!s.built_for_cameras) {
    s.Build(s.camera_opt, &s.scene_cam);
    s.built_for_cameras = true;
  }
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FIXED;
  cam.fixedcamid = cam_id;
  mjv_updateCamera(s.m, s.d, &cam, &s.scn);
  s.Raster(s.built_ngeom, want_depth);  // appended geoms are for free views only
}

RenderedView Renderer::RenderFree(const mjvCamera& cam, const mjvOption& opt, bool want_depth) {
  Impl& s = *impl_;
  s.RequireScene();
  mjvCamera c = cam;  // mjv_updateScene writes a tracking camera's lookat
  s.built_for_cameras = false;
  s.Build(opt, &c);
  s.Raster(s.scn.ngeom, want_depth);
  return s.Convert(true, want_depth);
}

int Renderer::width() const { return impl_->raw_rgb.cols; }
int Renderer::height() const { return impl_->raw_rgb.rows; }
mjvScene* Renderer::scene() { return &impl_->scn; }

}  // namespace saa::sim
