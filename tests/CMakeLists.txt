find_package(Catch2 REQUIRED)
include(Catch)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(marsadcs_tests ${TEST_SOURCES})
target_link_libraries(marsadcs_tests PRIVATE marsadcs_mc marsadcs_render marsadcs_report marsadcs_io Catch2::Catch2WithMain)
add_dependencies(marsadcs_tests marsadcs)
# Catch2's single header, Eigen and the standard headers most test files use, parsed once: the
# test build is most of the build (and is done twice in CI, plain and sanitized).
target_precompile_headers(marsadcs_tests PRIVATE <catch2/catch.hpp> <Eigen/Dense> <filesystem> <fstream>
                          <string> <vector> <cmath>)
target_compile_definitions(marsadcs_tests PRIVATE
  MARSADCS_BIN="$<TARGET_FILE:marsadcs>"
  MARSADCS_SOURCE_DIR="${MARSADCS_ROOT}"
  MARSADCS_TEST_OUT="${CMAKE_BINARY_DIR}/test-output")
# Each TEST_CASE is one ctest test; Catch tags ([engine], [io], [cli], [gl], [plot], [golden],
# [report], [browser]) select a slice: build/tests/marsadcs_tests "[golden]".
catch_discover_tests(marsadcs_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES TIMEOUT 600)
