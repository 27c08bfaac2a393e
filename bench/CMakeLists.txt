# Each bench/*.cpp is one benchmark executable (bench_<name>); Python benchmarks sit beside them.
file(GLOB _wt_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_wt_bench_sources})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE walktune_core)
  target_compile_options(${_name} PRIVATE -O3)
endforeach()
