# marsadcs_report: pages only (the run report, the shared page parts the campaign page uses, the
# compare page); the numbers come from analysis/.
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
marsadcs_batch_sources(REPORT_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/batches 2 ${REPORT_SOURCES})  # two TUs (top-level CMakeLists.txt)
add_library(marsadcs_report STATIC ${REPORT_SOURCES})
target_link_libraries(marsadcs_report PUBLIC marsadcs_analysis marsadcs_gl marsadcs_plots marsadcs_io)
# assets/report.css and assets/report.js are embedded (report/css_embedded.hpp, js_embedded.hpp in
# the build folder), so the binary writes the report's stylesheet and script from anywhere,
# without the source tree beside it.
function(marsadcs_embed_asset FILE HEADER VAR TAG)
  file(READ ${MARSADCS_ROOT}/assets/${FILE} BODY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MARSADCS_ROOT}/assets/${FILE})
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/report/${HEADER}
       CONTENT "// Generated from assets/${FILE} by report/CMakeLists.txt: do not edit.\n#pragma once\ninline constexpr const char* ${VAR} = R\"${TAG}(${BODY})${TAG}\";\n" @ONLY)
endfunction()
marsadcs_embed_asset(report.css css_embedded.hpp kReportCss css)
marsadcs_embed_asset(report.js js_embedded.hpp kReportJs js)
target_include_directories(marsadcs_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
