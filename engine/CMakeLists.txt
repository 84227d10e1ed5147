# marsadcs_engine: the physics. Depends on Eigen only (no GL, GLM, ImGui, no file formats).
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(marsadcs_engine STATIC ${ENGINE_SOURCES})
target_include_directories(marsadcs_engine PUBLIC ${MARSADCS_ROOT})
target_link_libraries(marsadcs_engine PUBLIC Eigen3::Eigen)
