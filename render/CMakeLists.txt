# marsadcs_render: OSMesa frames, ImGui HUD and plots, PNG and video output.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(RENDER_SOURCES)
  add_library(marsadcs_render STATIC ${RENDER_SOURCES})
  target_link_libraries(marsadcs_render PUBLIC marsadcs_io)
  # PNG files (render/png_io.cpp): libpng, and a thread for PngWriteQueue.
  pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
  target_link_libraries(marsadcs_render PRIVATE PkgConfig::LIBPNG Threads::Threads)
else()
  add_library(marsadcs_render INTERFACE)
  target_link_libraries(marsadcs_render INTERFACE marsadcs_io)
endif()
