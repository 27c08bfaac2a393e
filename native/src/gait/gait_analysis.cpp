#include "walktune/gait/gait_analysis.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "walktune/error.h"
#include "walktune/gait/foot_contact_job.h"

namespace walktune {
namespace {

// The pelvis must travel at least this far around a step for its path to define the direction.
constexpr double kMinTravelForDirectionM = 0.01;

std::string RoleError(const char* role, Side side) {
  return std::string("gait analysis needs the ") + SideName(side) + " " + role +
         " role; map it (the role map has it as -1 or out of range)";
}

void CheckJoint(int joint, int joint_count, const char* role, Side side) {
  if (joint < 0 || joint >= joint_count) throw Error(RoleError(role, side));
}

// Rest-pose world positions (and rotations) by one pass over the flat parents array.
void RestPose(const Skeleton& s, std::vector<Eigen::Vector3d>* pos,
              std::vector<Eigen::Quaterniond>* rot) {
  const int n = s.joint_count();
  pos->assign(size_t(n), Eigen::Vector3d::Zero());
  rot->assign(size_t(n), Eigen::Quaterniond::Identity());
  for (int j = 0; j < n; ++j) {
    const int p = s.parents[size_t(j)];
    const Eigen::Quaterniond local =
        j < int(s.rest_rotations.size()) ? s.rest_rotations[size_t(j)] : Eigen::Quaterniond::Identity();
    if (p < 0) {
      (*pos)[size_t(j)] = s.rest_translations[size_t(j)];
      (*rot)[size_t(j)] = local;
    } else {
      (*pos)[size_t(j)] = (*pos)[size_t(p)] + (*rot)[size_t(p)] * s.rest_translations[size_t(j)];
      (*rot)[size_t(j)] = (*rot)[size_t(p)] * local;
    }
  }
}

void CheckSkeleton(const Skeleton& s) {
  const size_t n = s.names.size();
  if (s.parents.size() != n || s.rest_translations.size() != n)
    throw Error("gait analysis: skeleton arrays disagree (" + std::to_string(n) + " names, " +
                std::to_string(s.parents.size()) + " parents, " +
                std::to_string(s.rest_translations.size()) + " rest translations)");
  for (size_t j = 0; j < n; ++j)
    if (s.parents[j] >= int(j) || s.parents[j] < -1)
      throw Error("gait analysis: joint " + std::to_string(j) + " ('" + s.names[j] +
                  "') has parent " + std::to_string(s.parents[j]) +
                  "; parents must come before their children");
}

// Lowest rest z of the foot: ankle, toe joint and the toe's end site.
double RestSoleZ(const Skeleton& s, const LimbRoles& limb, const std::vector<Eigen::Vector3d>& pos,
                 const std::vector<Eigen::Quaterniond>& rot) {
  double z = pos[size_t(limb.ankle)].z();
  if (limb.toe >= 0) {
    z = std::min(z, pos[size_t(limb.toe)].z());
    if (size_t(limb.toe) < s.has_end_site.size() && s.has_end_site[size_t(limb.toe)] &&
        size_t(limb.toe) < s.end_sites.size())
      z = std::min(z, (pos[size_t(limb.toe)] + rot[size_t(limb.toe)] * s.end_sites[size_t(limb.toe)]).z());
  } else if (size_t(limb.ankle) < s.has_end_site.size() && s.has_end_site[size_t(limb.ankle)] &&
             size_t(limb.ankle) < s.end_sites.size()) {
    z = std::min(z, (pos[size_t(limb.ankle)] + rot[size_t(limb.ankle)] * s.end_sites[size_t(limb.ankle)]).z());
  }
  return z;
}

Eigen::Vector3d Horizontal(const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x(), v.y(), 0.0); }

}  // namespace

double RestAnkleHeight(const Skeleton& skeleton, const LimbRoles& limb) {
  CheckSkeleton(skeleton);
  const int n = skeleton.joint_count();
  if (limb.ankle < 0 || limb.ankle >= n || limb.toe >= n)
    throw Error("RestAnkleHeight: the ankle role is not mapped to a joint of the skeleton");
  std::vector<Eigen::Vector3d> pos;
  std::vector<Eigen::Quaterniond> rot;
  RestPose(skeleton, &pos, &rot);
  return pos[size_t(limb.ankle)].z() - RestSoleZ(skeleton, limb, pos, rot);
}

double LegLength(const Skeleton& skeleton, const RoleMap& roles) {
  CheckSkeleton(skeleton);
  const int n = skeleton.joint_count();
  std::vector<Eigen::Vector3d> pos;
  std::vector<Eigen::Quaterniond> rot;
  RestPose(skeleton, &pos, &rot);
  double total = 0.0;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LimbRoles& l = roles.limb(side);
    CheckJoint(l.hip, n, "hip", side);
    CheckJoint(l.knee, n, "knee", side);
    CheckJoint(l.ankle, n, "ankle", side);
    total += (pos[size_t(l.knee)] - pos[size_t(l.hip)]).norm() +
             (pos[size_t(l.ankle)] - pos[size_t(l.knee)]).norm();
  }
  return 0.5 * total;
}

Eigen::Vector3d WalkDirectionAround(const std::vector<Eigen::Vector3d>& positions, int joint_count,
                                    int pelvis, int from_frame, int to_frame,
                                    const Eigen::Vector3d& fallback) {
  if (joint_count <= 0 || pelvis < 0 || pelvis >= joint_count || from_frame < 0 || to_frame < 0 ||
      size_t(std::max(from_frame, to_frame) + 1) * size_t(joint_count) > positions.size())
    throw Error("WalkDirectionAround: pelvis " + std::to_string(pelvis) + " or frames " +
                std::to_string(from_frame) + ".." + std::to_string(to_frame) +
                " are outside the positions given (" + std::to_string(positions.size()) + " for " +
                std::to_string(joint_count) + " joints)");
  const Eigen::Vector3d d = Horizontal(positions[size_t(to_frame) * size_t(joint_count) + size_t(pelvis)] -
                                       positions[size_t(from_frame) * size_t(joint_count) + size_t(pelvis)]);
  if (d.norm() >= kMinTravelForDirectionM) return d.normalized();
  const Eigen::Vector3d f = Horizontal(fallback);
  if (f.norm() > 1e-12) return f.normalized();
  return Eigen::Vector3d::UnitY();
}

GaitAnalysis AnalyzeGait(const Skeleton& skeleton, const RoleMap& roles,
                         const std::vector<Eigen::Vector3d>& positions, int frame_count, double fps,
                         const GaitOptions& options) {
  CheckSkeleton(skeleton);
  const int n = skeleton.joint_count();
  if (n <= 0) throw Error("gait analysis: the skeleton has no joints");
  if (frame_count <= 0) throw Error("gait analysis: the clip has no frames");
  if (!(fps > 0.0)) throw Error("gait analysis: fps must be positive (got " + std::to_string(fps) + ")");
  if (positions.size() != size_t(frame_count) * size_t(n))
    throw Error("gait analysis: expected " + std::to_string(size_t(frame_count) * size_t(n)) +
                " positions (" + std::to_string(frame_count) + " frames x " + std::to_string(n) +
                " joints), got " + std::to_string(positions.size()));
  if (roles.pelvis < 0 || roles.pelvis >= n)
    throw Error("gait analysis needs the pelvis role; map it (the role map has it as -1 or out of range)");
  if (!(options.contact_speed_mps > 0.0))
    throw Error("gait options: contact_speed_mps must be positive");
  if (!(options.contact_height_m > 0.0))
    throw Error("gait options: contact_height_m must be positive");
  if (!(options.min_contact_seconds >= 0.0))
    throw Error("gait options: min_contact_seconds must not be negative");
  if (options.first_frame >= frame_count)
    throw Error("gait options: first_frame " + std::to_string(options.first_frame) +
                " is past the last frame " + std::to_string(frame_count - 1));
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LimbRoles& l = roles.limb(side);
    CheckJoint(l.hip, n, "hip", side);
    CheckJoint(l.knee, n, "knee", side);
    CheckJoint(l.ankle, n, "ankle", side);
    if (l.toe >= n) throw Error(RoleError("toe", side));
  }

  GaitAnalysis out;
  out.first_frame = options.first_frame >= 0
                        ? options.first_frame
                        : DetectFirstMotionFrame(positions, n, frame_count, fps);
  out.leg_length_m = LegLength(skeleton, roles);

  std::vector<Eigen::Vector3d> rest_pos;
  std::vector<Eigen::Quaterniond> rest_rot;
  RestPose(skeleton, &rest_pos, &rest_rot);
  double rest_ankle[2] = {0.0, 0.0};
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LimbRoles& l = roles.limb(side);
    const double sole = RestSoleZ(skeleton, l, rest_pos, rest_rot);
    rest_ankle[int(side)] = rest_pos[size_t(l.ankle)].z() - sole;
    FootContactJob job;
    job.positions = positions.data();
    job.joint_count = n;
    job.frame_count = frame_count;
    job.first_frame = out.first_frame;
    job.fps = fps;
    job.ankle = l.ankle;
    job.toe = l.toe;
    job.rest_ankle_height_m = rest_ankle[int(side)];
    job.rest_toe_height_m = l.toe >= 0 ? rest_pos[size_t(l.toe)].z() - sole : 0.0;
    job.foot = side;
    job.options = options;
    job.out_contacts = &out.contacts;
    job.Run();
  }
  std::stable_sort(out.contacts.begin(), out.contacts.end(),
                   [](const FootContact& a, const FootContact& b) { return a.start_frame < b.start_frame; });

  // Mean walking direction and speed from the pelvis's horizontal path.
  const size_t stride = size_t(n);
  auto pelvis_at = [&](int f) -> const Eigen::Vector3d& {
    return positions[size_t(f) * stride + size_t(roles.pelvis)];
  };
  double path = 0.0;
  for (int f = out.first_frame + 1; f < frame_count; ++f)
    path += Horizontal(pelvis_at(f) - pelvis_at(f - 1)).norm();
  const int span = frame_count - 1 - out.first_frame;
  out.speed_mps = span > 0 ? path * fps / double(span) : 0.0;
  const Eigen::Vector3d net = Horizontal(pelvis_at(frame_count - 1) - pelvis_at(out.first_frame));
  out.direction = net.norm() > 1e-12 ? Eigen::Vector3d(net.normalized()) : Eigen::Vector3d::UnitY();

  // Steps: each contact after a contact of the other foot and after an earlier one of its own.
  const FootContact* last[2] = {nullptr, nullptr};
  for (const FootContact& c : out.contacts) {
    const int self = int(c.foot), other = 1 - self;
    const FootContact* prev_self = last[self];
    const FootContact* prev_other = last[other];
    // The other foot's contact must have started before this one (it is the one stepped from).
    if (prev_self && prev_other && prev_other->start_frame < c.start_frame) {
      Step s;
      s.foot = c.foot;
      s.contact_frame = c.start_frame;
      const Eigen::Vector3d u = WalkDirectionAround(positions, n, roles.pelvis, prev_other->start_frame,
                                                    c.end_frame, out.direction);
      s.step_length_m = (c.position - prev_other->position).dot(u);
      const int ankle = roles.limb(c.foot).ankle;
      const double left_ankle_z = prev_self->position.z() + rest_ankle[self];
      bool any = false;
      double apex = 0.0;
      for (int f = prev_self->end_frame + 1; f < c.start_frame; ++f) {
        const double z = positions[size_t(f) * stride + size_t(ankle)].z();
        apex = any ? std::max(apex, z) : z;
        any = true;
      }
      s.step_height_m = any ? apex - left_ankle_z : 0.0;
      s.rise_m = c.position.z() - prev_self->position.z();
      out.steps.push_back(s);
    }
    last[self] = &c;
  }

  // Cycles: heel strike to the next heel strike of the same foot with exactly one heel strike of the
  // other foot in between (anything else is a stop, a shuffle or a missed plant, not a gait cycle).
  for (size_t i = 0; i < out.contacts.size(); ++i) {
    const FootContact& c = out.contacts[i];
    int between = 0;
    for (size_t j = i + 1; j < out.contacts.size(); ++j) {
      const FootContact& d = out.contacts[j];
      if (d.foot != c.foot) {
        // A plant of the other foot that starts on the same frame is not in between.
        if (d.start_frame > c.start_frame) ++between;
        continue;
      }
      if (between == 1) {
        GaitCycle g;
        g.foot = c.foot;
        g.start_frame = c.start_frame;
        g.end_frame = d.start_frame;
        out.cycles.push_back(g);
      }
      break;
    }
  }
  return out;
}

}  // namespace walktune
