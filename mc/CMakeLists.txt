# marsadcs_mc: Monte Carlo campaigns (dispersions, runs on threads, statistics, figures, page).
# With MPI found (Open MPI: libopenmpi-dev), mpi_campaign.cpp spreads `mc` over the ranks of
# `mpirun`; without it everything else builds and `mc` under mpirun says how to get it.
file(GLOB MC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(MPI COMPONENTS C)
if(NOT MPI_C_FOUND)
  list(REMOVE_ITEM MC_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_campaign.cpp)
endif()
marsadcs_batch_sources(MC_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/batches 2 ${MC_SOURCES})  # two TUs (top-level CMakeLists.txt)
add_library(marsadcs_mc STATIC ${MC_SOURCES})
target_link_libraries(marsadcs_mc PUBLIC marsadcs_pipeline marsadcs_report marsadcs_io Boost::headers Threads::Threads)
if(MPI_C_FOUND)
  target_link_libraries(marsadcs_mc PUBLIC MPI::MPI_C)
  target_compile_definitions(marsadcs_mc PUBLIC MARSADCS_HAVE_MPI=1)
else()
  message(STATUS "MPI not found: `marsadcs mc` runs in one process only (apt-get install libopenmpi-dev openmpi-bin)")
endif()
