find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per area folder (tests/native/<area>/*.cpp -> test_<area>), mirroring native/src.
set(WALKTUNE_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/tests/data)
get_filename_component(WALKTUNE_SHARED_MOCAP_DIR ${PROJECT_SOURCE_DIR}/../shared/mocap ABSOLUTE)
file(GLOB _wt_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_wt_areas})
  if(IS_DIRECTORY ${_dir})
    get_filename_component(_area ${_dir} NAME)
    file(GLOB _srcs CONFIGURE_DEPENDS ${_dir}/*.cpp)
    if(_srcs)
      add_executable(test_${_area} ${_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_paths.cc)
      # native/src too: a few tests check internal kernels against the code they stand in for.
      target_include_directories(test_${_area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR}/native/src)
      target_link_libraries(test_${_area} PRIVATE walktune_core GTest::gtest GTest::gtest_main)
      target_compile_definitions(test_${_area} PRIVATE
        WALKTUNE_TEST_DATA_DIR="${WALKTUNE_TEST_DATA_DIR}"
        WALKTUNE_SHARED_MOCAP_DIR="${WALKTUNE_SHARED_MOCAP_DIR}")
      gtest_discover_tests(test_${_area} DISCOVERY_TIMEOUT 60)
    endif()
  endif()
endforeach()
