cmake_minimum_required(VERSION 3.22)
project(marsadcs VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MARSADCS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MARSADCS_TESTS "Build the Catch2 tests" ON)

# ccache, when installed (scripts/setup.sh installs it): base_dir makes paths below the source tree
# relative in the cache key, so a fresh clone in another folder reuses what this machine compiled.
option(MARSADCS_CCACHE "Compile through ccache when it is installed" ON)
find_program(MARSADCS_CCACHE_PROGRAM ccache)
if(MARSADCS_CCACHE AND MARSADCS_CCACHE_PROGRAM)
  set(MARSADCS_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${MARSADCS_CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${MARSADCS_LAUNCHER})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MARSADCS_LAUNCHER})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(MARSADCS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only Boost.Math (the campaign's Clopper-Pearson bound)

# The Python module's prerequisites (before the libraries: they are then built with -fPIC).
include(python/bindings.cmake)

# Sources include one another as "engine/x.hpp", "render/y.hpp", ...
set(MARSADCS_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

# Version and commit for --version and provenance (io/build_info.cpp.in).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE MARSADCS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MARSADCS_GIT_COMMIT)
  set(MARSADCS_GIT_COMMIT "unknown")
endif()

# marsadcs_batch_sources(OUT DIR COUNT SOURCES...): OUT = SOURCES compiled as COUNT translation
# units ("batches" of consecutive files, as even as the count allows; COUNT 2 keeps both cores
# of a -j2 build busy on one library). DIR/batch_K.cpp includes its files in order by a path
# relative to DIR, so the text of a batch (and ccache's key) is the same in every clone. The code
# the files all instantiate (Catch, CLI11, Eigen, the standard library) is then compiled once
# per batch instead of once per file. The files of a batch share one translation unit: their
# file-local helpers need names of their own. A batch file is rewritten only when its list
# changes. -DMARSADCS_BATCHES=OFF compiles every file alone.
option(MARSADCS_BATCHES "Compile the sources of app/, tests/ and most libraries in batches" ON)
function(marsadcs_batch_sources out dir count)
  set(sources ${ARGN})
  list(LENGTH sources total)
  if(NOT MARSADCS_BATCHES OR count LESS_EQUAL 1 OR total LESS_EQUAL 1)
    set(${out} ${sources} PARENT_SCOPE)
    return()
  endif()
  math(EXPR size "(${total} + ${count} - 1) / ${count}")
  file(MAKE_DIRECTORY ${dir})
  set(batches "")
  set(text "")
  set(in_batch 0)
  set(left ${total})
  foreach(src ${sources})
    file(RELATIVE_PATH rel ${dir} ${src})
    string(APPEND text "#include \"${rel}\"\n")
    math(EXPR in_batch "${in_batch} + 1")
    math(EXPR left "${left} - 1")
    if(in_batch EQUAL size OR left EQUAL 0)
      list(LENGTH batches k)
      set(batch ${dir}/batch_${k}.cpp)
      set(old "")
      if(EXISTS ${batch})
        file(READ ${batch} old)
      endif()
      if(NOT old STREQUAL text)
        file(WRITE ${batch} "${text}")
      endif()
      list(APPEND batches ${batch})
      set(text "")
      set(in_batch 0)
    endif()
  endforeach()
  set(${out} ${batches} PARENT_SCOPE)
endfunction()

add_subdirectory(process)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(pipeline)
add_subdirectory(mc)
add_subdirectory(app)
add_subdirectory(examples/controllers)
if(MARSADCS_HAVE_PYTHON)
  add_subdirectory(python)
endif()
if(MARSADCS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
