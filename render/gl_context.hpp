#pragma once
/// Headless OpenGL 4.5 core context (OSMesa, llvmpipe) with a multisampled framebuffer that is
/// resolved before read-back. The only file that includes <GL/osmesa.h> is gl_context.cpp, so
/// swapping OSMesa for EGL one day touches one file.
#include <memory>
#include <string>

#include "render/image.hpp"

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
  /// read() into an existing image (no allocation when the size is unchanged).
  void read_into(Image& img);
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
