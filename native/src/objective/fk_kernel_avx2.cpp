// The FK kernel four frames a register, built with -mavx2 (native/CMakeLists.txt) where the compiler
// targets x86-64; only called after the CPU said it has AVX2 (fk_kernel_dispatch.cpp).
#include "fk_kernel_body.h"

namespace walktune::objective_internal {

const FkKernel* FkKernelAvx2() {
#if defined(__AVX2__)
  static const FkKernel kernel{4, "avx2", UpdateRange<4>, FrameSums<4>};
  return &kernel;
#else
  return nullptr;
#endif
}

}  // namespace walktune::objective_internal
