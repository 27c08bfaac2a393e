# libFuzzer targets; configure with CMAKE_CXX_COMPILER=clang++ and WALKTUNE_BUILD_FUZZ=ON
# (scripts/fuzz.sh does both). walktune_core is built without the fuzzer's coverage instrumentation,
# so the sources under test are compiled into each target with the sanitizer flags instead.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WALKTUNE_BUILD_FUZZ=ON needs clang++ for libFuzzer (found "
          "${CMAKE_CXX_COMPILER_ID}); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(WALKTUNE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)

file(GLOB _wt_fuzz_bvh_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/native/src/bvh/*.cpp)
add_executable(bvh_reader_fuzz
  ${CMAKE_CURRENT_SOURCE_DIR}/bvh_reader_fuzz.cpp
  ${_wt_fuzz_bvh_sources}
  ${PROJECT_SOURCE_DIR}/native/src/error.cpp)
target_include_directories(bvh_reader_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/native/include)
target_link_libraries(bvh_reader_fuzz PRIVATE Eigen3::Eigen)
target_compile_options(bvh_reader_fuzz PRIVATE ${WALKTUNE_FUZZ_FLAGS})
target_link_options(bvh_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
message(STATUS "walktune: fuzz target bvh_reader_fuzz")
