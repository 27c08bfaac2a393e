// The joint pass two frames a register: the x86-64 baseline, and plain C++ elsewhere (joint_pass.cpp
// picks it when the CPU has nothing wider).
#include "joint_pass_body.h"

namespace walktune::procedure_internal {

const JointPassKernel* JointPassSse2() {
  static const JointPassKernel kernel{2, "sse2", EvaluateBlock};
  return &kernel;
}

}  // namespace walktune::procedure_internal
