// ImGui context, DejaVu font atlas and the vendored OpenGL3 backend, all without a window.
#include "render/gl/imgui_headless.hpp"

#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "render/gl/third_party/imgui_impl_opengl3.h"

namespace marsadcs {

namespace {
constexpr int kFontSizes[4] = {14, 18, 24, 32};  // [px]
// Latin-1, Greek (omega, sigma), punctuation, subscripts, arrows and maths symbols (<=).
constexpr ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2000, 0x22FF, 0};
}

ImGuiHeadless::ImGuiHeadless(const std::string& font_path) {
  if (!std::ifstream(font_path).good())
    throw std::runtime_error(font_path + ": HUD font not found (install fonts-dejavu-core)");
  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ctx_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(ctx_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.DeltaTime = 1.0f / 30.0f;
  io.DisplaySize = ImVec2(1280, 720);
  // One atlas with the four sizes; oversampling 2x1 as imgui's default.
  for (int i = 0; i < 4; ++i) {
    fonts_[i] = io.Fonts->AddFontFromFileTTF(font_path.c_str(), float(kFontSizes[i]), nullptr, kGlyphRanges);
    if (!fonts_[i]) {
      ImGui::DestroyContext(ctx_);
      ImGui::SetCurrentContext(previous);
      throw std::runtime_error(font_path + ": cannot load the HUD font");
    }
  }
  io.Fonts->Build();
  io.FontDefault = fonts_[1];
  ImGui::StyleColorsDark();
  // GLSL 4.10 core matches the backend's core-profile shader variant.
  if (!ImGui_ImplOpenGL3_Init("#version 410 core")) {
    ImGui::DestroyContext(ctx_);
    ImGui::SetCurrentContext(previous);
    throw std::runtime_error("ImGui: OpenGL3 backend initialisation failed");
  }
}

ImGuiHeadless::~ImGuiHeadless() {
  ImGui::SetCurrentContext(ctx_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(ctx_);
}

ImFont* ImGuiHeadless::font(int px) const {
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (std::abs(kFontSizes[i] - px) < std::abs(kFontSizes[best] - px)) best = i;
  return fonts_[best];
}

void ImGuiHeadless::begin(int width, int height) {
  ImGui::SetCurrentContext(ctx_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(width), float(height));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = 1.0f / 30.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
}

void ImGuiHeadless::end_and_draw() {
  ImGui::SetCurrentContext(ctx_);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace marsadcs
