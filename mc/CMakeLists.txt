# marsadcs_mc: Monte Carlo campaigns (dispersions, runs on threads, statistics, figures, page).
file(GLOB MC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(marsadcs_mc STATIC ${MC_SOURCES})
target_link_libraries(marsadcs_mc PUBLIC marsadcs_pipeline marsadcs_report marsadcs_io Boost::headers Threads::Threads)
target_compile_definitions(marsadcs_mc PRIVATE MARSADCS_VERSION="${PROJECT_VERSION}"
                                               MARSADCS_GIT_COMMIT="${MARSADCS_GIT_COMMIT}")
