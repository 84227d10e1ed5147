# marsadcs_process: the process's lifetime, apart from the physics (engine/) and the file formats
# (io/): the stop flag raised by SIGINT / SIGTERM and its watchdog, temporary outputs and child
# process groups removed when the process must end at once, atomic writes and guarded whole-file
# reads (files.*), the supervisor and the control-law plug-in guard (process_guard.*), and what an
# MPI launcher tells the process (launcher.hpp). Header-only use of engine/types.hpp (InputError).
add_library(marsadcs_process STATIC ${CMAKE_CURRENT_SOURCE_DIR}/files.cpp ${CMAKE_CURRENT_SOURCE_DIR}/process_guard.cpp)
target_include_directories(marsadcs_process PUBLIC ${MARSADCS_ROOT} ${MARSADCS_ROOT}/include)
target_link_libraries(marsadcs_process PUBLIC Eigen3::Eigen)
