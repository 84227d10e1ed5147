#pragma once
/// One GL pass draws one Scene (render/frames/scene.hpp) into its viewport of the bound framebuffer:
/// stars, opaque meshes and solid arrows, wide lines (screen-space quads from a geometry
/// shader, dashed by arc length), then translucent items and glows. Shaders come from
/// assets/shaders/ (embedded at build time). Needs a current GlContext.
#include <memory>

#include "render/gl/image.hpp"
#include "render/frames/scene.hpp"

namespace marsadcs {

class GlDrawer {
 public:
  /// mars_map: equirectangular RGBA map (row 0 = north), uploaded once with mipmaps.
  explicit GlDrawer(const Image& mars_map);
  ~GlDrawer();
  GlDrawer(const GlDrawer&) = delete;
  GlDrawer& operator=(const GlDrawer&) = delete;

  /// Clears the scene's viewport to its background and draws it; frame size in pixels.
  void draw(const Scene& scene, int frame_width, int frame_height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marsadcs
