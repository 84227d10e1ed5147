# marsadcs_render: OSMesa frames, ImGui HUD and plots, PNG and video output.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(RENDER_SOURCES)
  add_library(marsadcs_render STATIC ${RENDER_SOURCES})
  target_link_libraries(marsadcs_render PUBLIC marsadcs_io)
else()
  add_library(marsadcs_render INTERFACE)
  target_link_libraries(marsadcs_render INTERFACE marsadcs_io)
endif()
