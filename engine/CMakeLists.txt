# marsadcs_engine: the physics. Depends on Eigen only (no GL, GLM, ImGui, no file formats), and on
# libdl to load control-law plug-ins (engine/control.cpp, guarded by process/process_guard.*). Rooms: step/ (the step state, the one
# RK4, the body's equations, the torque contributor table), environment/ (one file per torque or
# model of the world), actuators/, sensors/, estimation/ (plants and filters), flight/ (flight
# software beside the law: allocation, momentum management), budget/ (power, relay link, science
# time: what the attitude earns, never acting on it), guidance/ (planned slews: the reference the
# law tracks at a mode switch).
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/step/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/environment/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/flight/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/actuators/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sensors/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/estimation/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/budget/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/guidance/*.cpp)
add_library(marsadcs_engine STATIC ${ENGINE_SOURCES})
# include/: the public C header of control-law plug-ins (marsadcs/controller.h).
target_include_directories(marsadcs_engine PUBLIC ${MARSADCS_ROOT} ${MARSADCS_ROOT}/include)
target_link_libraries(marsadcs_engine PUBLIC marsadcs_process Eigen3::Eigen ${CMAKE_DL_LIBS})
# The per-step loop crosses several small functions (mrp_rate, state_rate, ...): let the
# optimiser inline across files in optimised builds.
include(CheckIPOSupported)
check_ipo_supported(RESULT MARSADCS_IPO OUTPUT MARSADCS_IPO_MSG LANGUAGES CXX)
if(MARSADCS_IPO AND NOT MARSADCS_SANITIZE)
  set_property(TARGET marsadcs_engine PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
