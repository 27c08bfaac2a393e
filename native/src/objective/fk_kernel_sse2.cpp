// The FK kernel at x86-64's baseline: two frames a register in SSE2 (or plain doubles elsewhere), and
// the plain-double kernel the tests compare every width with.
#include "fk_kernel_body.h"

namespace walktune::objective_internal {

const FkKernel* FkKernelScalar() {
  static const FkKernel kernel{1, "scalar", UpdateRange<1>, FrameSums<1>};
  return &kernel;
}

const FkKernel* FkKernelSse2() {
#if defined(__SSE2__)
  static const FkKernel kernel{2, "sse2", UpdateRange<2>, FrameSums<2>};
  return &kernel;
#else
  return nullptr;
#endif
}

}  // namespace walktune::objective_internal
