// Off-screen MuJoCo renderer for one model: the stereo cameras' images and
// ground-truth depth, plus free views for diagnostics.
#pragma once

#include <memory>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

namespace saa::sim {

// One rendered view. Rows run top-down (row 0 is the top of the image), columns
// left to right, as in OpenCV; MuJoCo's bottom-up rows are already flipped.
// Sky is where no geom was hit before the far plane (zfar * extent). MuJoCo draws
// a skybox as a cube of half-size 0.7 * far around the camera that writes depth,
// so with a skybox, anything 0.69 * far or more along the pixel's ray counts as
// sky too: geoms that far (usually hundreds of metres) read as +inf.
struct RenderedView {
  cv::Mat1b gray;     // luminance from RGB, height x width
  cv::Mat3b rgb;      // channels in R, G, B order (not OpenCV's B, G, R), height x width; empty unless asked
  cv::Mat1f depth_m;  // z-depth along the optical axis [m], height x width; +inf for sky; empty unless asked
};

// Renders a model's cameras with the process-wide OSMesa context (gl_context.h).
// It owns the model's mjvScene and mjrContext; the model must outlive it.
//
// Per perception frame: UpdateScene once, then RenderCamera per view, which moves
// only the camera. The camera views show geom groups 0-2: the vehicle (group 3),
// sites, rangefinder rays and other decorations are left out, as a real camera
// would not see them.
//
// Appended geoms: diagnostic code may add mjvGeoms to scene() after UpdateScene
// (keep ngeom < maxgeom). They are drawn by RenderFree, never by RenderCamera, and
// last until the next UpdateScene, which clears them; RenderFree rebuilds the scene
// with its own options but carries the appended geoms over.
class Renderer {
 public:
  // The framebuffer is <visual><global offwidth offheight> of the model. Throws
  // InputError if that size is not positive or too large for the GL context.
  explicit Renderer(const mjModel* m);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;  // a moved-from Renderer may only be destroyed or assigned

  // Builds the camera views' scene from d's kinematics (geom_xpos, cam_xpos, ...:
  // call after mj_forward or mj_step). d is kept for the Render calls until the next
  // UpdateScene and must stay alive; it is not const because MuJoCo's scene update
  // uses d's stack as scratch.
  void UpdateScene(mjData* d);

  // A fixed model camera's view, with the vehicle hidden. The gray image is always
  // made; rgb and depth only when asked. Throws std::out_of_range for a bad cam_id
  // and std::logic_error before the first UpdateScene.
  RenderedView RenderCamera(int cam_id, bool want_rgb, bool want_depth);
  // The same view's gray image only, into gray (its storage reused when it has the
  // framebuffer's size), so a perception frame allocates no image.
  void RenderCameraGray(int cam_id, cv::Mat1b& gray);

  // A view from any camera with any options (a chase view can show group 3), with
  // gray and rgb, and depth when asked. Rebuilds the scene with opt from the mjData
  // of the last UpdateScene, so a later RenderCamera in the same frame rebuilds the
  // camera views' scene again: render the camera views first.
  RenderedView RenderFree(const mjvCamera& cam, const mjvOption& opt, bool want_depth);

  int width() const;   // framebuffer width [px]
  int height() const;  // framebuffer height [px]

  // The scene, for appending geoms (see above). Valid for the Renderer's lifetime.
  mjvScene* scene();

 private:
  void RasterCamera(int cam_id, bool want_depth);  // RenderCamera's raster, into the read-back buffers

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace saa::sim
