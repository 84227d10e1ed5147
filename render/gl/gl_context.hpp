#pragma once
/// Headless OpenGL 4.5 core context (OSMesa, llvmpipe) with a multisampled framebuffer that is
/// resolved before read-back. The only file that includes <GL/osmesa.h> is gl_context.cpp, so
/// swapping OSMesa for EGL one day touches one file.
#include <memory>
#include <string>

#include "render/gl/image.hpp"

namespace marsadcs {

class GlContext {
 public:
  /// width x height pixels, msaa_samples per pixel (<= 1: no multisampling).
  /// Throws std::runtime_error with a clear text when no context can be made.
  GlContext(int width, int height, int msaa_samples = 4);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// New framebuffer size (reallocates the render targets).
  void resize(int width, int height);
  /// Makes the context current, binds the (multisampled) draw FBO and sets the full viewport.
  void bind();
  /// Resolves MSAA into a plain FBO, reads RGBA8 pixels and flips them so row 0 is the top.
  Image read();
  /// read() into an existing image (no allocation when the size is unchanged). Throws
  /// std::logic_error when pipelined reads are pending.
  void read_into(Image& img);

  /// Pipelined read-back, so llvmpipe rasterizes frame n while the caller builds frame n + 1:
  /// read_begin() resolves the frame and queues its copy into a pixel buffer without waiting;
  /// read_end() waits for the oldest queued frame and copies it into img (row 0 at the top).
  /// At most kMaxPendingReads frames may be queued; read_begin() throws std::logic_error beyond.
  static constexpr int kMaxPendingReads = 2;
  void read_begin();
  void read_end(Image& img);
  int pending_reads() const;
  /// "GL_RENDERER / GL_VERSION".
  std::string renderer() const;
  int width() const;
  int height() const;
  int samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marsadcs
