#pragma once
/// Dear ImGui without a window: the vendored OpenGL3 backend (IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
/// draws into whatever framebuffer is bound. Fonts: DejaVu Sans (fonts-dejavu-core) at 14, 18,
/// 24 and 32 px; io.IniFilename = nullptr and a fixed io.DeltaTime so frames are reproducible.
/// Needs a current GlContext: create the GlContext first, destroy it last.
#include <imgui.h>

#include <string>

namespace marsadcs {

/// Where the HUD font is read from.
inline constexpr const char* kDejaVuSansPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

class ImGuiHeadless {
 public:
  /// Throws std::runtime_error naming the font file when it is missing (install fonts-dejavu-core).
  explicit ImGuiHeadless(const std::string& font_path = kDejaVuSansPath);
  ~ImGuiHeadless();
  ImGuiHeadless(const ImGuiHeadless&) = delete;
  ImGuiHeadless& operator=(const ImGuiHeadless&) = delete;

  /// The atlas font nearest to px among 14, 18, 24, 32.
  ImFont* font(int px) const;
  /// ImGui::NewFrame for a frame of width x height pixels.
  void begin(int width, int height);
  /// ImGui::Render and draw the lists into the currently bound framebuffer.
  void end_and_draw();

 private:
  ImGuiContext* ctx_ = nullptr;
  ImFont* fonts_[4] = {};
};

}  // namespace marsadcs
