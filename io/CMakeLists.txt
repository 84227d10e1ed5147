# marsadcs_files: the version and commit (build_info.hpp), atomic writes, output-path checks, whole-file reads and the stop flag: the one
# part of io/ that render/ needs, in a library of its own so render/ never links io's parsers.
configure_file(build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp @ONLY)
add_library(marsadcs_files STATIC ${CMAKE_CURRENT_SOURCE_DIR}/files.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
target_link_libraries(marsadcs_files PUBLIC marsadcs_engine)
# marsadcs_io: scenario TOML, trajectory/event CSV files, CCSDS messages, the run-folder model.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM IO_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/files.cpp)
add_library(marsadcs_io STATIC ${IO_SOURCES})
target_link_libraries(marsadcs_io PUBLIC marsadcs_files marsadcs_engine tomlplusplus::tomlplusplus)
