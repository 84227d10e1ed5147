# Run at every build (io/CMakeLists.txt, target marsadcs_build_info): writes OUT from IN with the
# commit SOURCE_DIR's HEAD is at now, so that --version and provenance.toml name the commit built
# (not the one of the last configure). configure_file rewrites OUT only when its text changes: a
# build without a new commit recompiles nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE MARSADCS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MARSADCS_GIT_COMMIT)
  set(MARSADCS_GIT_COMMIT "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
