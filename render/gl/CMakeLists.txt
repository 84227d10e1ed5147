# marsadcs_gl: the OSMesa context (the one file that includes <GL/osmesa.h>), images, PNG files
# (libpng, and a thread for PngWriteQueue), image diffs, the palette and headless ImGui.
file(GLOB GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# imgui's OpenGL3 backend, vendored and compiled with IMGUI_IMPL_OPENGL_LOADER_CUSTOM.
set(IMGUI_BACKEND ${CMAKE_CURRENT_SOURCE_DIR}/third_party/imgui_impl_opengl3_osmesa.cpp)
set_source_files_properties(${IMGUI_BACKEND} PROPERTIES COMPILE_OPTIONS "-w")
add_library(marsadcs_gl STATIC ${GL_SOURCES} ${IMGUI_BACKEND})
target_link_libraries(marsadcs_gl PUBLIC marsadcs_process marsadcs_engine PkgConfig::IMGUI
                      PRIVATE PkgConfig::OSMESA PkgConfig::STB PkgConfig::LIBPNG Threads::Threads)
