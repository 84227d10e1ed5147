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

# GLSL sources live in assets/shaders/ and are embedded into the binary as string constants
# (render/shaders_embedded.hpp in the build folder), so the tool runs from anywhere.
file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${MARSADCS_ROOT}/assets/shaders/*.vert
     ${MARSADCS_ROOT}/assets/shaders/*.geom ${MARSADCS_ROOT}/assets/shaders/*.frag)
set(SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/render/shaders_embedded.hpp)
set(SHADER_TEXT "// Generated from assets/shaders/ by render/CMakeLists.txt: do not edit.\n#pragma once\n")
foreach(f ${SHADER_FILES})
  get_filename_component(name ${f} NAME)
  string(REPLACE "." "_" name ${name})
  file(READ ${f} body)
  string(APPEND SHADER_TEXT "inline constexpr const char* kShader_${name} = R\"glsl(${body})glsl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
file(CONFIGURE OUTPUT ${SHADER_HEADER} CONTENT "${SHADER_TEXT}" @ONLY)

add_library(marsadcs_render STATIC ${RENDER_SOURCES} ${IMGUI_BACKEND})
target_include_directories(marsadcs_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(marsadcs_render PUBLIC marsadcs_io PkgConfig::IMGUI glm::glm
                      PRIVATE PkgConfig::OSMESA PkgConfig::STB Threads::Threads)
# PNG files (render/png_io.cpp): libpng, and a thread for PngWriteQueue.
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
target_link_libraries(marsadcs_render PRIVATE PkgConfig::LIBPNG)
