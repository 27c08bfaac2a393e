#include "fk_kernel.h"

#include <initializer_list>

namespace walktune::objective_internal {
namespace {

// Whether this CPU (and its operating system, which must save the wider registers) runs a width.
// GCC's and Clang's __builtin_cpu_supports check both; __builtin_cpu_init makes them safe to ask even
// from a static initialiser that runs before the runtime's own.
bool CpuRuns(int width) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  if (width == 8) return __builtin_cpu_supports("avx512f");
  if (width == 4) return __builtin_cpu_supports("avx2");
#endif
  return width <= 2;
}

const FkKernel* Compiled(int width) {
  switch (width) {
    case 1: return FkKernelScalar();
    case 2: return FkKernelSse2();
    case 4: return FkKernelAvx2();
    case 8: return FkKernelAvx512();
    default: return nullptr;
  }
}

}  // namespace

const FkKernel* FkKernelOfWidth(int width) {
  const FkKernel* k = Compiled(width);
  return k && CpuRuns(width) ? k : nullptr;
}

const FkKernel& BestFkKernel() {
  static const FkKernel* best = [] {
    for (int width : {8, 4, 2})
      if (const FkKernel* k = FkKernelOfWidth(width)) return k;
    return FkKernelScalar();
  }();
  return *best;
}

}  // namespace walktune::objective_internal
