# The thin front end: one cmd_*.cpp per subcommand, each registering itself (app/command.hpp).
# The subcommands are compiled once as objects (each cmd_*.cpp registers itself from a static
# initialiser, so they are linked as objects, not from an archive): main.cpp and them make the
# marsadcs binary; with the tests, main.cpp, them and tests/faults/ (MPI fault injection) make the
# test executable marsadcs_faultable.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# Two translation units (marsadcs_batch_sources, top-level CMakeLists.txt): most of a cmd_*.cpp's
# compile time is CLI11's inline code, the same in each (a 38-line file took 6 s at -O3, 10 s
# under the sanitizers); marsadcs_cli, Release, cold: 73 s -> 21 s. Each file keeps its helpers
# in a namespace of its own (marsadcs::app::cmd_NAME), so the files of a batch do not collide.
marsadcs_batch_sources(APP_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/batches 2 ${APP_SOURCES})
add_library(marsadcs_cli OBJECT ${APP_SOURCES})
target_link_libraries(marsadcs_cli PUBLIC marsadcs_mc marsadcs_pipeline marsadcs_render marsadcs_report marsadcs_io CLI11::CLI11 Threads::Threads)
# No precompiled header for CLI11: the two batches parse it twice, and GCC's .gch holds the build
# folder's path (every object using it missed ccache in a fresh clone).
add_executable(marsadcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(marsadcs PRIVATE marsadcs_cli)
# The binary lives at build/marsadcs (the README's commands use that path).
set_target_properties(marsadcs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The example campaign, built in for bench-mc (runs from any folder).
set(PAPER_MC_FILE ${MARSADCS_ROOT}/assets/scenarios/paper_mc.toml)
file(READ ${PAPER_MC_FILE} PAPER_MC_BODY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PAPER_MC_FILE})
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_mc_embedded.hpp
     CONTENT "// Generated from assets/scenarios/paper_mc.toml by app/CMakeLists.txt: do not edit.\n#pragma once\ninline constexpr const char* kPaperMcToml = R\"toml(${PAPER_MC_BODY})toml\";\n" @ONLY)
target_include_directories(marsadcs_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
