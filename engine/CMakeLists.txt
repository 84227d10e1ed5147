# marsadcs_engine: the physics. Depends on Eigen only (no GL, GLM, ImGui, no file formats), and on
# libdl to load control-law plug-ins (engine/control.cpp). New physics lives in rooms of its own
# (engine/actuators/, engine/sensors/, engine/estimation/), wired into the step by simulate.cpp.
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/actuators/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sensors/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/estimation/*.cpp)
add_library(marsadcs_engine STATIC ${ENGINE_SOURCES})
# include/: the public C header of control-law plug-ins (marsadcs/controller.h).
target_include_directories(marsadcs_engine PUBLIC ${MARSADCS_ROOT} ${MARSADCS_ROOT}/include)
target_link_libraries(marsadcs_engine PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS})
# The per-step loop crosses several small functions (mrp_rate, state_rate, ...): let the
# optimiser inline across files in optimised builds.
include(CheckIPOSupported)
check_ipo_supported(RESULT MARSADCS_IPO OUTPUT MARSADCS_IPO_MSG LANGUAGES CXX)
if(MARSADCS_IPO AND NOT MARSADCS_SANITIZE)
  set_property(TARGET marsadcs_engine PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
