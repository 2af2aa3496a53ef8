#include "sim/render/gl_context.h"

#include <thread>

#include <GL/osmesa.h>
#include <gtest/gtest.h>

namespace saa::sim {
namespace {

TEST(GlContextTest, ReportsARendererAndAFramebufferLimit) {
  EXPECT_FALSE(GlRendererString().empty());
  // OpenGL 3.0 guarantees at least 1024 px; the camera views need 320.
  EXPECT_GE(GlMaxFramebufferSize(), 1024);
}

TEST(GlContextTest, OneContextFollowsTheCallingThread) {
  MakeGlContextCurrent();
  const OSMesaContext main_ctx = OSMesaGetCurrentContext();
  ASSERT_NE(main_ctx, nullptr);
  OSMesaContext worker_ctx = nullptr;
  std::string worker_renderer;
  std::thread worker([&] {
    worker_renderer = GlRendererString();
    worker_ctx = OSMesaGetCurrentContext();
  });
  worker.join();
  EXPECT_EQ(worker_ctx, main_ctx);
  EXPECT_FALSE(worker_renderer.empty());
  MakeGlContextCurrent();
  EXPECT_EQ(OSMesaGetCurrentContext(), main_ctx);
  EXPECT_EQ(GlRendererString(), worker_renderer);
}

}  // namespace
}  // namespace saa::sim
