// The FK kernel eight frames a register, built with -mavx512f (native/CMakeLists.txt) where the
// compiler targets x86-64; only called after the CPU said it has AVX-512F (fk_kernel_dispatch.cpp).
// GCC 12's _mm512_undefined_pd is `__m512d y = y;`, which -Wall reports wherever an intrinsic built
// on it (unpack, sqrt) is inlined; the value is never read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#include "fk_kernel_body.h"

namespace walktune::objective_internal {

const FkKernel* FkKernelAvx512() {
#if defined(__AVX512F__)
  static const FkKernel kernel{8, "avx512", UpdateRange<8>, FrameSums<8>};
  return &kernel;
#else
  return nullptr;
#endif
}

}  // namespace walktune::objective_internal
