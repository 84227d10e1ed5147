# marsadcs_report: metrics from trajectories and the HTML report.
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(REPORT_SOURCES)
  add_library(marsadcs_report STATIC ${REPORT_SOURCES})
  target_link_libraries(marsadcs_report PUBLIC marsadcs_io)
else()
  add_library(marsadcs_report INTERFACE)
  target_link_libraries(marsadcs_report INTERFACE marsadcs_io)
endif()
