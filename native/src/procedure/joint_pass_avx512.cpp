// The joint pass eight frames a register, built with -mavx512f (native/CMakeLists.txt) where the compiler
// targets x86-64; only called after the CPU said it has AVX-512F (joint_pass.cpp picks it).
#include "joint_pass_body.h"

namespace walktune::procedure_internal {

const JointPassKernel* JointPassAvx512() {
#if defined(__AVX512F__)
  static const JointPassKernel kernel{8, "avx512", EvaluateBlock};
  return &kernel;
#else
  return nullptr;
#endif
}

}  // namespace walktune::procedure_internal
