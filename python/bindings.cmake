# Included by the top CMakeLists before the libraries: finds Debian's Python 3 (/usr/bin/python3
# unless -DPython_EXECUTABLE=... names another: a python3 earlier on PATH, e.g. pyenv's, is never
# picked up by itself), its headers, NumPy and pybind11. With all of them python/ is added (and
# builds the static libraries position-independent: they are linked into the module); without,
# one configure message and no module.
option(MARSADCS_PYTHON "Build the marsadcs Python module when Python 3 and pybind11 are found" ON)
set(MARSADCS_HAVE_PYTHON OFF)
if(MARSADCS_PYTHON AND MARSADCS_SANITIZE)
  message(STATUS "Python module not built in a sanitizer build (python3 cannot load an ASan module)")
elseif(MARSADCS_PYTHON)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the marsadcs module is built for")
  endif()
  set(PYTHON_EXECUTABLE ${Python_EXECUTABLE})  # pybind11's older FindPythonLibsNew reads this name
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(MARSADCS_HAVE_PYTHON ON)
    message(STATUS "Python module: build/python/marsadcs (Python ${Python_VERSION} at ${Python_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "Python module not built: needs ${Python_EXECUTABLE} with its headers, NumPy and pybind11 "
                   "(apt-get install python3-dev python3-numpy pybind11-dev)")
  endif()
endif()
