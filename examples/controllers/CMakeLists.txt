# Example control-law plug-ins (include/marsadcs/controller.h), built as MODULE libraries without
# the "lib" prefix: build/examples/controllers/pd.so and pid.so. Their scenarios pd.toml and
# pid.toml name ../../build/examples/controllers/*.so (the build folder of the README); a copy of
# each beside the libraries names the library beside it, whatever the build folder is.
foreach(law pd pid)
  add_library(marsadcs_example_${law} MODULE ${law}.c)
  set_target_properties(marsadcs_example_${law} PROPERTIES PREFIX "" OUTPUT_NAME ${law}
                        C_STANDARD 11 C_EXTENSIONS OFF)
  target_include_directories(marsadcs_example_${law} PRIVATE ${MARSADCS_ROOT}/include)
  # ISO C does not fuse a * b - c into one rounding (no -ffp-contract=fast): the same doubles as
  # the built-in law's Eigen expression, also on machines with FMA.
  target_compile_options(marsadcs_example_${law} PRIVATE -ffp-contract=off)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${law}.toml text)
  string(REPLACE "../../build/examples/controllers/${law}.so" "${law}.so" text "${text}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${law}.toml "${text}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${law}.toml)
endforeach()
