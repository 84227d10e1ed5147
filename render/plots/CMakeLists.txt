# marsadcs_plots: the time-history plots: plot model, axes and ticks, decimation, the plot scene
# (no GL) and its drawing through headless ImGui.
file(GLOB PLOTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(marsadcs_plots STATIC ${PLOTS_SOURCES})
target_link_libraries(marsadcs_plots PUBLIC marsadcs_gl marsadcs_analysis PRIVATE PkgConfig::OSMESA)
