#include "walktune/objective/joint_weights.h"

#include <cmath>

#include "walktune/error.h"

namespace walktune {
namespace {

void CheckWeight(double w, const std::string& what) {
  if (!std::isfinite(w) || w < 0.0)
    throw Error("joint weights: " + what + " must be a finite, non-negative number (got " + std::to_string(w) + ")");
}

}  // namespace

std::vector<double> JointWeights(const Skeleton& skeleton, const RoleMap& roles, const JointWeightOptions& o) {
  const int J = skeleton.joint_count();
  std::vector<double> w;
  if (!o.per_joint.empty()) {
    if (int(o.per_joint.size()) != J)
      throw Error("joint weights: per_joint has " + std::to_string(o.per_joint.size()) + " weights, the skeleton has " +
                  std::to_string(J) + " joints");
    for (int j = 0; j < J; ++j) CheckWeight(o.per_joint[j], "the weight of joint '" + skeleton.names[j] + "'");
    w = o.per_joint;
  } else {
    CheckWeight(o.body, "body");
    CheckWeight(o.feet, "feet");
    CheckWeight(o.hands, "hands");
    // 0 = body, 1 = foot, 2 = hand; a joint inherits its parent's class (parents come first).
    std::vector<int> cls(J, 0);
    for (int s = 0; s < 2; ++s) {
      const LimbRoles& limb = roles.side[s];
      if (limb.ankle >= 0 && limb.ankle < J) cls[limb.ankle] = 1;
      if (limb.wrist >= 0 && limb.wrist < J) cls[limb.wrist] = 2;
    }
    for (int j = 0; j < J; ++j)
      if (cls[j] == 0 && skeleton.parents[j] >= 0) cls[j] = cls[skeleton.parents[j]];
    // Joints off the body (a placeholder root above the pelvis) are not driven by the procedure.
    const std::vector<char> body = BodyJoints(skeleton.parents, roles);
    w.resize(J);
    for (int j = 0; j < J; ++j) w[j] = !body[j] ? 0.0 : cls[j] == 1 ? o.feet : cls[j] == 2 ? o.hands : o.body;
  }
  double sum = 0.0;
  for (double v : w) sum += v;
  if (!(sum > 0.0)) throw Error("joint weights: every weight is zero; the objective would be constant");
  return w;
}

}  // namespace walktune
