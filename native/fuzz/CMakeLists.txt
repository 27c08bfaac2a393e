# libFuzzer targets; configure with CMAKE_CXX_COMPILER=clang++ and WALKTUNE_BUILD_FUZZ=ON.
