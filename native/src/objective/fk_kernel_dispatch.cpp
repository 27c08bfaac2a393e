#include "fk_kernel.h"

#include <initializer_list>

#include "../math/cpu_width.h"

namespace walktune::objective_internal {
namespace {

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
  return k && CpuRunsDoubleWidth(width) ? k : nullptr;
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
