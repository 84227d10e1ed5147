# marsadcs_pipeline: the main job as plain-data plan -> stages -> result, and the process pool
# its plots and renders run in. Between the front end (app/) and render/report.
file(GLOB PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
marsadcs_batch_sources(PIPELINE_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/batches 2 ${PIPELINE_SOURCES})  # two TUs (top-level CMakeLists.txt)
add_library(marsadcs_pipeline STATIC ${PIPELINE_SOURCES})
target_link_libraries(marsadcs_pipeline PUBLIC marsadcs_render marsadcs_report marsadcs_io)
