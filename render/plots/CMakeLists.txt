# marsadcs_plots: the time-history plots: plot model, axes and ticks, decimation, the plot scene
# (no GL) and its drawing through headless ImGui.
file(GLOB PLOTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
marsadcs_batch_sources(PLOTS_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/batches 2 ${PLOTS_SOURCES})  # two TUs (top-level CMakeLists.txt)
add_library(marsadcs_plots STATIC ${PLOTS_SOURCES})
target_link_libraries(marsadcs_plots PUBLIC marsadcs_gl marsadcs_analysis PRIVATE PkgConfig::OSMESA)
