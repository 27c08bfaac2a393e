find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)

# The core is plain C++: no Python, no Blender. New source files are picked up by the glob so that
# adding a concept means adding its header and source, not editing this list.
file(GLOB_RECURSE WALKTUNE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(walktune_core STATIC ${WALKTUNE_CORE_SOURCES})
target_include_directories(walktune_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(walktune_core PUBLIC Eigen3::Eigen CGAL::CGAL Threads::Threads)
target_compile_options(walktune_core PRIVATE -Wall -Wextra -Wno-unused-parameter)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(walktune_core PRIVATE -O3)
endif()

# The objective's FK kernel is compiled once per vector width and picked at run time from what the
# CPU supports (src/objective/fk_kernel.h), so the library stays portable: only these two files get
# wider instruction sets, never -march=native. Contraction into fused multiply-adds (which AVX-512F
# has) is off so that every width rounds as the SSE2 baseline does.
include(CheckCXXCompilerFlag)
set(_wt_fk ${CMAKE_CURRENT_SOURCE_DIR}/src/objective)
set(_wt_fk_widths "scalar sse2")
set_source_files_properties(${_wt_fk}/fk_kernel_sse2.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  check_cxx_compiler_flag(-mavx2 WALKTUNE_HAVE_MAVX2)
  check_cxx_compiler_flag(-mavx512f WALKTUNE_HAVE_MAVX512F)
  if(WALKTUNE_HAVE_MAVX2)
    set_source_files_properties(${_wt_fk}/fk_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
    string(APPEND _wt_fk_widths " avx2")
  endif()
  if(WALKTUNE_HAVE_MAVX512F)
    set_source_files_properties(${_wt_fk}/fk_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-ffp-contract=off")
    string(APPEND _wt_fk_widths " avx512")
  endif()
endif()
message(STATUS "walktune: FK kernels built: ${_wt_fk_widths} (the widest the CPU runs is used)")

# The pose job's joint pass, the same way: one file per width, no contraction. Its loops are vectorised
# by the compiler, which needs sqrt as an instruction (no errno) and selects it may compute both sides
# of (no trapping, and no rounding modes other than the default, which CGAL's flags would assume). None
# of these changes a result: every operation rounds as written.
set(_wt_jp ${CMAKE_CURRENT_SOURCE_DIR}/src/procedure/joint_pass)
set(_wt_jp_flags "-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-fno-rounding-math")
set_source_files_properties(${_wt_jp}_sse2.cpp PROPERTIES COMPILE_OPTIONS "${_wt_jp_flags}")
if(WALKTUNE_HAVE_MAVX2)
  set_source_files_properties(${_wt_jp}_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;${_wt_jp_flags}")
endif()
if(WALKTUNE_HAVE_MAVX512F)
  set_source_files_properties(${_wt_jp}_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;${_wt_jp_flags}")
endif()

if(WALKTUNE_BUILD_PYTHON)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/find_blender_python.cmake)
  add_subdirectory(python)
endif()

if(WALKTUNE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
