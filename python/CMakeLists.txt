# The marsadcs Python module (README "Python"): a thin pybind11 layer over the C++ libraries,
# built into build/python/marsadcs*.so when python/bindings.cmake found Python and pybind11.
# The static libraries it links are built with -fPIC; the executables keep their flags (and so
# their compiler cache). Found by walking the project's folders: a new library is covered.
function(marsadcs_pic_libraries dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "STATIC_LIBRARY" OR type STREQUAL "OBJECT_LIBRARY")
      set_property(TARGET ${t} PROPERTY POSITION_INDEPENDENT_CODE ON)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    marsadcs_pic_libraries(${d})
  endforeach()
endfunction()
marsadcs_pic_libraries(${MARSADCS_ROOT})

pybind11_add_module(marsadcs_python MODULE ${CMAKE_CURRENT_SOURCE_DIR}/marsadcs_module.cpp)
target_link_libraries(marsadcs_python PRIVATE marsadcs_mc marsadcs_pipeline marsadcs_render marsadcs_report
                      marsadcs_analysis marsadcs_io Threads::Threads)
set_target_properties(marsadcs_python PROPERTIES OUTPUT_NAME marsadcs
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# `cmake --install build --prefix ~/.local` puts it into the user's site-packages
# (~/.local/lib/python3.X/site-packages); -DMARSADCS_PYTHON_INSTALL_DIR=... names any other folder.
set(MARSADCS_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the marsadcs Python module (relative: under the prefix)")
install(TARGETS marsadcs_python LIBRARY DESTINATION ${MARSADCS_PYTHON_INSTALL_DIR} COMPONENT python)
