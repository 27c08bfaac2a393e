#include "cpu_width.h"

namespace walktune {

// GCC's and Clang's __builtin_cpu_supports check both the CPU and the OS; __builtin_cpu_init makes
// them safe to ask even from a static initialiser that runs before the runtime's own.
bool CpuRunsDoubleWidth(int width) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  if (width == 8) return __builtin_cpu_supports("avx512f");
  if (width == 4) return __builtin_cpu_supports("avx2");
#endif
  return width <= 2;
}

}  // namespace walktune
