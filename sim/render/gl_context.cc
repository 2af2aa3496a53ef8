#include "sim/render/gl_context.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <GL/osmesa.h>

namespace saa::sim {
namespace {

// MuJoCo draws into its own offscreen framebuffer object, sized per model, so the
// buffer OSMesa binds as the default framebuffer is never drawn to or read; it only
// has to exist for OSMesaMakeCurrent.
constexpr int kDefaultFramebufferSize = 16;  // [px], width and height

struct GlContext {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // RGBA8 default framebuffer, kDefaultFramebufferSize^2 x 4
  // The thread it was last made current on. A thread's own record of its current
  // context is not enough: it goes stale when another thread takes the context.
  std::atomic<std::thread::id> owner;
};

// Heap-allocated and never freed, so it outlives every Renderer (see header).
GlContext& Context() {
  static GlContext* const context = [] {
    auto c = std::make_unique<GlContext>();
    // RGBA colour, 24-bit depth (ground-truth depth precision), 8-bit stencil, no
    // accumulation buffer, no shared context.
    c->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
    if (c->ctx == nullptr) {
      throw std::runtime_error("OSMesaCreateContextExt failed: no off-screen OpenGL context");
    }
    c->buffer.resize(4 * kDefaultFramebufferSize * kDefaultFramebufferSize);
    return c.release();
  }();
  return *context;
}

}  // namespace

void MakeGlContextCurrent() {
  GlContext& c = Context();
  if (c.owner.load() == std::this_thread::get_id() && OSMesaGetCurrentContext() == c.ctx) {
    return;
  }
  if (!OSMesaMakeCurrent(c.ctx, c.buffer.data(), GL_UNSIGNED_BYTE, kDefaultFramebufferSize,
                         kDefaultFramebufferSize)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  c.owner.store(std::this_thread::get_id());
}

std::string GlRendererString() {
  MakeGlContextCurrent();
  const GLubyte* s = glGetString(GL_RENDERER);
  return s == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(s));
}

int GlMaxFramebufferSize() {
  MakeGlContextCurrent();
  GLint renderbuffer = 0;
  GLint viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
  return std::min({renderbuffer, viewport[0], viewport[1]});
}

}  // namespace saa::sim
