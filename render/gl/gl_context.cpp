// OSMesa context + FBOs: the only translation unit that includes <GL/osmesa.h>.
#include "render/gl/gl_context.hpp"

#include "render/gl/gl.hpp"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace marsadcs {

namespace {
std::string hex(unsigned v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", v);
  return buf;
}
}  // namespace

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> osmesa_buffer;  // default framebuffer OSMesa insists on (1x1)
  int width = 0, height = 0, samples = 0;
  GLuint draw_fbo = 0, draw_color = 0, draw_depth = 0;  // multisampled (or plain) target
  GLuint resolve_fbo = 0, resolve_color = 0;            // single-sample target for read-back
  // Pixel buffers of the pipelined read-back: a ring of kMaxPendingReads, oldest at pbo_tail.
  GLuint pbo[GlContext::kMaxPendingReads] = {};
  GLsync fence[GlContext::kMaxPendingReads] = {};
  int pbo_tail = 0, pending = 0;

  std::size_t frame_bytes() const { return std::size_t(width) * height * 4; }

  void make_current() {
    if (OSMesaGetCurrentContext() == ctx) return;
    if (!OSMesaMakeCurrent(ctx, osmesa_buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }

  void destroy_targets() {
    for (int k = 0; k < GlContext::kMaxPendingReads; ++k) {
      if (fence[k]) glDeleteSync(fence[k]);
      fence[k] = nullptr;
    }
    glDeleteBuffers(GlContext::kMaxPendingReads, pbo);
    for (GLuint& b : pbo) b = 0;
    pending = pbo_tail = 0;
    if (draw_fbo) glDeleteFramebuffers(1, &draw_fbo);
    if (resolve_fbo) glDeleteFramebuffers(1, &resolve_fbo);
    GLuint rbs[] = {draw_color, draw_depth, resolve_color};
    glDeleteRenderbuffers(3, rbs);
    draw_fbo = draw_color = draw_depth = resolve_fbo = resolve_color = 0;
  }

  static GLuint renderbuffer(int samples, GLenum format, int w, int h) {
    GLuint rb = 0;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 1)
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
    else
      glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    return rb;
  }

  static void check_complete(const char* what) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error(std::string("OpenGL: ") + what + " framebuffer incomplete (status " +
                               hex(status) + ")");
  }

  void create_targets() {
    glGenBuffers(GlContext::kMaxPendingReads, pbo);
    for (GLuint b : pbo) {
      glBindBuffer(GL_PIXEL_PACK_BUFFER, b);
      glBufferData(GL_PIXEL_PACK_BUFFER, GLsizeiptr(frame_bytes()), nullptr, GL_STREAM_READ);
    }
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    // Plain single-sample colour target that read() reads from.
    resolve_color = renderbuffer(1, GL_RGBA8, width, height);
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    if (samples <= 1) {
      // Without MSAA the draw target is the resolve target plus a depth buffer.
      draw_depth = renderbuffer(1, GL_DEPTH24_STENCIL8, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, draw_depth);
      check_complete("single-sample");
      return;
    }
    // Multisampled colour + depth target that bind() draws into.
    draw_color = renderbuffer(samples, GL_RGBA8, width, height);
    draw_depth = renderbuffer(samples, GL_DEPTH24_STENCIL8, width, height);
    glGenFramebuffers(1, &draw_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, draw_depth);
    check_complete("multisampled");
  }

  GLuint target() const { return samples > 1 ? draw_fbo : resolve_fbo; }
};

GlContext::GlContext(int width, int height, int msaa_samples) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0)
    throw std::runtime_error("GlContext: size must be positive, got " + std::to_string(width) +
                             "x" + std::to_string(height));
  // Core profile 4.5 (llvmpipe's maximum); 3.3 core as a fallback for older Mesa.
  for (int version : {45, 33}) {
    const int attribs[] = {OSMESA_FORMAT,  OSMESA_RGBA,  OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION,
                           version / 10, OSMESA_CONTEXT_MINOR_VERSION, version % 10, 0};
    impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (impl_->ctx) break;
  }
  if (!impl_->ctx)
    throw std::runtime_error("OSMesa: could not create an OpenGL 3.3+ core context (is libosmesa6 "
                             "installed and libGL not linked?)");
  impl_->osmesa_buffer.assign(4, 0);
  impl_->make_current();
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  impl_->samples = msaa_samples <= 1 ? 1 : std::min(msaa_samples, int(max_samples));
  resize(width, height);
}

GlContext::~GlContext() {
  if (!impl_ || !impl_->ctx) return;
  if (OSMesaMakeCurrent(impl_->ctx, impl_->osmesa_buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
    impl_->destroy_targets();
  OSMesaDestroyContext(impl_->ctx);
}

void GlContext::resize(int width, int height) {
  GLint max_size = 0;
  impl_->make_current();
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size)
    throw std::runtime_error("GlContext: size " + std::to_string(width) + "x" + std::to_string(height) +
                             " outside 1.." + std::to_string(max_size));
  impl_->destroy_targets();
  impl_->width = width;
  impl_->height = height;
  impl_->create_targets();
  bind();
}

void GlContext::bind() {
  impl_->make_current();
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->target());
  glViewport(0, 0, impl_->width, impl_->height);
}

Image GlContext::read() {
  Image img;
  read_into(img);
  return img;
}

void GlContext::read_into(Image& img) {
  if (impl_->pending) throw std::logic_error("GlContext::read_into with pipelined reads pending");
  read_begin();
  read_end(img);
}

void GlContext::read_begin() {
  Impl& d = *impl_;
  if (d.pending >= kMaxPendingReads) throw std::logic_error("GlContext::read_begin: too many pending reads");
  d.make_current();
  // Resolve the multisampled target into the plain one.
  if (d.samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, d.draw_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d.resolve_fbo);
    glBlitFramebuffer(0, 0, d.width, d.height, 0, 0, d.width, d.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  // Queue the copy into the next free pixel buffer (bottom-up rows) and fence it.
  const int k = (d.pbo_tail + d.pending) % kMaxPendingReads;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, d.resolve_fbo);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, d.pbo[k]);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, d.width, d.height, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  d.fence[k] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();  // hand the frame to the rasterizer threads now
  ++d.pending;
  // Back to drawing into the frame's target.
  glBindFramebuffer(GL_FRAMEBUFFER, d.target());
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + hex(err) + " during the frame");
}

void GlContext::read_end(Image& img) {
  Impl& d = *impl_;
  if (d.pending == 0) throw std::logic_error("GlContext::read_end without read_begin");
  d.make_current();
  const int k = d.pbo_tail;
  const GLenum waited = glClientWaitSync(d.fence[k], GL_SYNC_FLUSH_COMMANDS_BIT, GLuint64(60) * 1000000000u);
  glDeleteSync(d.fence[k]);
  d.fence[k] = nullptr;
  d.pbo_tail = (d.pbo_tail + 1) % kMaxPendingReads;
  --d.pending;
  if (waited != GL_ALREADY_SIGNALED && waited != GL_CONDITION_SATISFIED)
    throw std::runtime_error("OpenGL: frame read-back did not finish within 60 s");
  glBindBuffer(GL_PIXEL_PACK_BUFFER, d.pbo[k]);
  const auto* rows = static_cast<const std::uint8_t*>(
      glMapBufferRange(GL_PIXEL_PACK_BUFFER, 0, GLsizeiptr(d.frame_bytes()), GL_MAP_READ_BIT));
  if (!rows) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    throw std::runtime_error("OpenGL: cannot map the read-back buffer (error " + hex(glGetError()) + ")");
  }
  // Flip while copying so row 0 is the top.
  const std::size_t row_bytes = std::size_t(d.width) * 4;
  img.width = d.width;
  img.height = d.height;
  img.rgba.resize(d.frame_bytes());
  for (int y = 0; y < d.height; ++y)
    std::memcpy(img.rgba.data() + std::size_t(y) * row_bytes, rows + std::size_t(d.height - 1 - y) * row_bytes,
                row_bytes);
  glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + hex(err) + " during read-back");
}

int GlContext::pending_reads() const { return impl_->pending; }

std::string GlContext::renderer() const {
  impl_->make_current();
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + " / " + (v ? v : "?");
}

int GlContext::width() const { return impl_->width; }
int GlContext::height() const { return impl_->height; }
int GlContext::samples() const { return impl_->samples; }

}  // namespace marsadcs
