# render/: three rooms, one library each, bottom up:
#   gl/     marsadcs_gl      the OSMesa context, images, PNG files, image diffs, palette, headless ImGui
#   frames/ marsadcs_frames  the 3D scene, HUD, Mars map, the frame producer and video (ffmpeg)
#   plots/  marsadcs_plots   plot model, axes, decimation, plot scene and drawing
# frames/ and plots/ stand on gl/, never on each other. marsadcs_render is all three.
# Every target links libOSMesa for every GL entry point and NEVER libGL / OpenGL::GL (with libGL
# linked, every GL call silently does nothing under OSMesa).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
find_package(glm REQUIRED)
add_subdirectory(gl)
add_subdirectory(frames)
add_subdirectory(plots)
add_library(marsadcs_render INTERFACE)
target_link_libraries(marsadcs_render INTERFACE marsadcs_frames marsadcs_plots marsadcs_gl)
