#pragma once

namespace walktune {

// Whether this CPU (and its operating system, which must save the wider registers) runs code built
// for vectors of `width` doubles: 8 = AVX-512F, 4 = AVX2, 2 or 1 = the x86-64 baseline. The kernels
// compiled per width (the objective's FK, the pose job's joint pass) ask before they are picked.
bool CpuRunsDoubleWidth(int width);

}  // namespace walktune
