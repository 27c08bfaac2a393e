// The joint pass four frames a register, built with -mavx2 (native/CMakeLists.txt) where the compiler
// targets x86-64; only called after the CPU said it has AVX2 (joint_pass.cpp picks it).
#include "joint_pass_body.h"

namespace walktune::procedure_internal {

const JointPassKernel* JointPassAvx2() {
#if defined(__AVX2__)
  static const JointPassKernel kernel{4, "avx2", EvaluateBlock};
  return &kernel;
#else
  return nullptr;
#endif
}

}  // namespace walktune::procedure_internal
