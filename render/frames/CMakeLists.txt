# marsadcs_frames: the abstract 3D scene (no GL), its GL pass, the HUD, the Mars map, the frame
# producer and the video encoder (ffmpeg through a pipe).
file(GLOB FRAMES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# GLSL sources live in assets/shaders/ and are embedded into the binary as string constants
# (render/frames/shaders_embedded.hpp in the build folder), so the tool runs from anywhere.
file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${MARSADCS_ROOT}/assets/shaders/*.vert
     ${MARSADCS_ROOT}/assets/shaders/*.geom ${MARSADCS_ROOT}/assets/shaders/*.frag)
set(SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/render/frames/shaders_embedded.hpp)
set(SHADER_TEXT "// Generated from assets/shaders/ by render/frames/CMakeLists.txt: do not edit.\n#pragma once\n")
foreach(f ${SHADER_FILES})
  get_filename_component(name ${f} NAME)
  string(REPLACE "." "_" name ${name})
  file(READ ${f} body)
  string(APPEND SHADER_TEXT "inline constexpr const char* kShader_${name} = R\"glsl(${body})glsl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
file(CONFIGURE OUTPUT ${SHADER_HEADER} CONTENT "${SHADER_TEXT}" @ONLY)

marsadcs_batch_sources(FRAMES_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/batches 2 ${FRAMES_SOURCES})  # two TUs (top-level CMakeLists.txt)
add_library(marsadcs_frames STATIC ${FRAMES_SOURCES})
target_include_directories(marsadcs_frames PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(marsadcs_frames PUBLIC marsadcs_gl glm::glm PRIVATE PkgConfig::OSMESA Threads::Threads)
