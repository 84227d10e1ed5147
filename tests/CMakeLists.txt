find_package(Catch2 REQUIRED)
include(Catch)
# The test sources by room: tests/<room>/ mirrors the source folder of the unit a file tests, in
# this order (a test file anywhere else is an error, not silently left out). golden_util.cpp holds
# helpers of the golden tests.
set(MARSADCS_TEST_ROOMS engine io analysis render report pipeline mc app)
file(GLOB MARSADCS_STRAY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(MARSADCS_STRAY_TESTS)
  message(FATAL_ERROR "test files outside a room folder (move them to tests/<room>/): ${MARSADCS_STRAY_TESTS}")
endif()
set(TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/golden_util.cpp)
foreach(room ${MARSADCS_TEST_ROOMS})
  file(GLOB room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  # The sanitizer tree compiles every test file but those whose tests need headless Chromium
  # (*_browser.cpp) or MPI (*_mpi.cpp): mpirun of a sanitized binary is not what is under test
  # and Open MPI's start-up allocations read as leaks. scripts/sanitize.sh checks that this rule
  # leaves out exactly the plain program's [browser] and [mpi] tests.
  if(MARSADCS_SANITIZE)
    list(FILTER room_sources EXCLUDE REGEX "_(browser|mpi)\\.cpp$")
  endif()
  list(APPEND TEST_SOURCES ${room_sources})
endforeach()
# The test files compile as nine translation units (marsadcs_batch_sources, top-level
# CMakeLists.txt), cut from the list above in its room order, so a batch holds one room's files or
# two neighbours'. Measured, the Release test program cold: 123 s -> 94 s. A test file's helpers
# therefore share a namespace with its batch's other files: give them names of their own, or
# take the shared ones of cli_util.hpp.
marsadcs_batch_sources(TEST_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/batches 9 ${TEST_SOURCES})
add_executable(marsadcs_tests ${TEST_SOURCES})
target_link_libraries(marsadcs_tests PRIVATE marsadcs_mc marsadcs_render marsadcs_report marsadcs_io Catch2::Catch2WithMain)
add_dependencies(marsadcs_tests marsadcs)
# No precompiled header: the batches parse Catch and Eigen nine times, not 51, and GCC's .gch
# holds the build folder's path, so with one every test object missed ccache in a fresh clone.
# Under the sanitizers the test files themselves build at -O0: they are most of the files and
# little of the run time (the code under test keeps the tree's -O1). Measured cold: the test
# program builds in about a third less time, its tests run about a fifth longer.
if(MARSADCS_SANITIZE)
  target_compile_options(marsadcs_tests PRIVATE -O0)
endif()
# Each TEST_CASE is one ctest test; Catch tags ([engine], [io], [cli], [gl], [plot], [golden],
# [report], [browser]) select a slice: build/tests/marsadcs_tests "[golden]".
catch_discover_tests(marsadcs_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES TIMEOUT 600)
# The MPI SIGTERM test races mpirun's own 1 s SIGKILL: alone, never beside other tests.
get_target_property(MARSADCS_MC_DEFS marsadcs_mc INTERFACE_COMPILE_DEFINITIONS)
if("MARSADCS_HAVE_MPI=1" IN_LIST MARSADCS_MC_DEFS)
  # marsadcs with MPI fault injection (tests/faults/): the fault tests of tests/mc/test_mc_mpi.cpp run it.
  add_executable(marsadcs_faultable ${MARSADCS_ROOT}/app/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/faults/mpi_fault_env.cpp)
  target_link_libraries(marsadcs_faultable PRIVATE marsadcs_cli)
  add_dependencies(marsadcs_tests marsadcs_faultable)
  set(MARSADCS_FAULTABLE_PATH "$<TARGET_FILE:marsadcs_faultable>")
  add_test(NAME "SIGTERM to mpirun -n 2 mc (run alone)" COMMAND marsadcs_tests "[mpi_serial]"
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties("SIGTERM to mpirun -n 2 mc (run alone)" PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
endif()
# Plug-ins for the tests: the examples, and one faulty library per failure (tests/plugins/faulty.c).
set(MARSADCS_FAULTY_PLUGINS none no_control abi init_null return nan hang exit print huge)
foreach(fault ${MARSADCS_FAULTY_PLUGINS})
  add_library(faulty_${fault} MODULE plugins/faulty.c)
  string(TOUPPER ${fault} FAULT)
  target_compile_definitions(faulty_${fault} PRIVATE FAULT=FAULT_${FAULT})
  target_include_directories(faulty_${fault} PRIVATE ${MARSADCS_ROOT}/include)
  set_target_properties(faulty_${fault} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  add_dependencies(marsadcs_tests faulty_${fault})
endforeach()
# Plug-ins that end the process (exit, _exit, quick_exit, abort) or take the stop signals away,
# one library per way (tests/plugins/exits.c; tests/engine/test_plugin.cpp runs them).
set(MARSADCS_EXIT_PLUGINS ctor_exit abi_quick_exit init_exit control_exit free_abort init_sigign control_sigign)
foreach(how ${MARSADCS_EXIT_PLUGINS})
  add_library(exits_${how} MODULE plugins/exits.c)
  string(TOUPPER ${how} HOW)
  target_compile_definitions(exits_${how} PRIVATE HOW=HOW_${HOW})
  target_include_directories(exits_${how} PRIVATE ${MARSADCS_ROOT}/include)
  set_target_properties(exits_${how} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  add_dependencies(marsadcs_tests exits_${how})
endforeach()
# The same PD law built for plug-in ABI 1 and ABI 2 (tests/plugins/abi_probe.c).
foreach(abi 1 2)
  add_library(abi${abi}_probe MODULE plugins/abi_probe.c)
  target_compile_definitions(abi${abi}_probe PRIVATE PROBE_ABI=${abi})
  target_include_directories(abi${abi}_probe PRIVATE ${MARSADCS_ROOT}/include)
  target_link_libraries(abi${abi}_probe PRIVATE m)
  set_target_properties(abi${abi}_probe PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
  add_dependencies(marsadcs_tests abi${abi}_probe)
endforeach()
add_dependencies(marsadcs_tests marsadcs_example_pd marsadcs_example_pid)
# This build's absolute paths, in one generated file (tests/test_paths.hpp declares them): no
# test file's compile command names a folder of the checkout, so ccache's keys are the same in
# every clone.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp CONTENT
"// Generated by tests/CMakeLists.txt: this build's paths.
#include \"tests/test_paths.hpp\"
namespace marsadcs::test::paths {
const char* const marsadcs_bin = \"$<TARGET_FILE:marsadcs>\";
const char* const faultable_bin = \"${MARSADCS_FAULTABLE_PATH}\";
const char* const source_dir = \"${MARSADCS_ROOT}\";
const char* const test_out = \"${CMAKE_BINARY_DIR}/test-output\";
const char* const examples_dir = \"${CMAKE_BINARY_DIR}/examples/controllers\";
const char* const test_plugins_dir = \"${CMAKE_CURRENT_BINARY_DIR}/plugins\";
}  // namespace marsadcs::test::paths
")
target_sources(marsadcs_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp)
# A fifth pointing mode (inertial hold) added in a test build through exactly its two places: its
# row (tests/modes/inertial_hold.def, read after the paper's rows of include/marsadcs/modes.def)
# and its reference function (tests/modes/inertial_hold.cpp). The engine is compiled a second
# time for it, so the whole program sees one Mode enum.
get_target_property(MARSADCS_ENGINE_SOURCES marsadcs_engine SOURCES)
add_library(marsadcs_engine_fifth_mode STATIC ${MARSADCS_ENGINE_SOURCES} modes/inertial_hold.cpp)
target_include_directories(marsadcs_engine_fifth_mode PUBLIC ${MARSADCS_ROOT} ${MARSADCS_ROOT}/include)
target_link_libraries(marsadcs_engine_fifth_mode PUBLIC marsadcs_process Eigen3::Eigen ${CMAKE_DL_LIBS})
# -O1: this copy of the engine only runs the few short cases of modes/test_fifth_mode.cpp, and
# compiles in about 3/4 of the time -O3 takes (measured on engine/actuators/wheels.cpp: 27 s -> 19 s).
target_compile_options(marsadcs_engine_fifth_mode PRIVATE -O1)
# The row file by a name below tests/ (an include path): its compile commands name no folder of
# the checkout (ccache, above).
target_include_directories(marsadcs_engine_fifth_mode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(marsadcs_engine_fifth_mode PUBLIC MARSADCS_EXTRA_MODE_ROWS="modes/inertial_hold.def")
add_executable(marsadcs_fifth_mode_tests modes/test_fifth_mode.cpp)
target_link_libraries(marsadcs_fifth_mode_tests PRIVATE marsadcs_engine_fifth_mode Catch2::Catch2WithMain)
catch_discover_tests(marsadcs_fifth_mode_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES TIMEOUT 600)
