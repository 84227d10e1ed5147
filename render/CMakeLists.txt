# marsadcs_render: OSMesa frames, ImGui HUD and plots, PNG and video output.
# Links libOSMesa for every GL entry point and NEVER libGL / OpenGL::GL (with libGL linked,
# every GL call silently does nothing under OSMesa).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glm REQUIRED)

file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# imgui's OpenGL3 backend, vendored and compiled with IMGUI_IMPL_OPENGL_LOADER_CUSTOM.
set(IMGUI_BACKEND ${CMAKE_CURRENT_SOURCE_DIR}/third_party/imgui_impl_opengl3_osmesa.cpp)
set_source_files_properties(${IMGUI_BACKEND} PROPERTIES COMPILE_OPTIONS "-w")

add_library(marsadcs_render STATIC ${RENDER_SOURCES} ${IMGUI_BACKEND})
target_link_libraries(marsadcs_render PUBLIC marsadcs_io PkgConfig::IMGUI
                      PRIVATE PkgConfig::OSMESA PkgConfig::STB glm::glm Threads::Threads)
# PNG files (render/png_io.cpp): libpng, and a thread for PngWriteQueue.
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
target_link_libraries(marsadcs_render PRIVATE PkgConfig::LIBPNG)
