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

if(WALKTUNE_BUILD_PYTHON)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/find_blender_python.cmake)
  add_subdirectory(python)
endif()

if(WALKTUNE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
