# marsadcs_io: scenario TOML, trajectory/event CSV files, CCSDS messages, the run-folder model, and
# the version and commit of the build (build_info.hpp).
# build_info.cpp is written at configure time and refreshed at every build with the commit HEAD is
# at then (io/build_info.cmake; rewritten only when the commit changed).
set(MARSADCS_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
configure_file(build_info.cpp.in ${MARSADCS_BUILD_INFO} @ONLY)
add_custom_target(marsadcs_build_info
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/build_info.cpp.in -DOUT=${MARSADCS_BUILD_INFO}
          -DSOURCE_DIR=${MARSADCS_ROOT} -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${MARSADCS_BUILD_INFO}
  VERBATIM)
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(marsadcs_io STATIC ${IO_SOURCES} ${MARSADCS_BUILD_INFO})
add_dependencies(marsadcs_io marsadcs_build_info)
target_link_libraries(marsadcs_io PUBLIC marsadcs_process marsadcs_engine tomlplusplus::tomlplusplus)
