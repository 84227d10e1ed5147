# marsadcs_report: pages only (the run report, the shared page parts the campaign page uses, the
# compare page); the numbers come from analysis/.
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(marsadcs_report STATIC ${REPORT_SOURCES})
target_link_libraries(marsadcs_report PUBLIC marsadcs_analysis marsadcs_gl marsadcs_io)
# assets/report.css is embedded (report/css_embedded.hpp in the build folder), so the binary
# writes the report's stylesheet from anywhere, without the source tree beside it.
set(CSS_FILE ${MARSADCS_ROOT}/assets/report.css)
file(READ ${CSS_FILE} CSS_BODY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CSS_FILE})
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/report/css_embedded.hpp
     CONTENT "// Generated from assets/report.css by report/CMakeLists.txt: do not edit.\n#pragma once\ninline constexpr const char* kReportCss = R\"css(${CSS_BODY})css\";\n" @ONLY)
target_include_directories(marsadcs_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
