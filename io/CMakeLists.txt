# marsadcs_io: scenario TOML and trajectory/event CSV files, atomic writes.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(marsadcs_io STATIC ${IO_SOURCES})
target_link_libraries(marsadcs_io PUBLIC marsadcs_engine tomlplusplus::tomlplusplus)
