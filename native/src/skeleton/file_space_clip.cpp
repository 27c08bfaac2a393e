#include "file_space_clip.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "walktune/anim/local_to_model_job.h"
#include "walktune/error.h"

namespace walktune::detail {
namespace {

// The detections take medians and means over frames; a thousand frames spread over the clip say as
// much as all of a long take and keep import fast.
constexpr int kMaxPosedFrames = 1000;

}  // namespace

FileSpaceClip PoseInFileSpace(const bvh::RawClip& raw) {
  FileSpaceClip out;
  ImportOptions as_is;
  as_is.unit_scale = 1.0;
  as_is.axis_forward = "Y";  // Forward Y and up Z is the identity conversion.
  as_is.axis_up = "Z";
  // Only the frames that are posed are converted.
  const int stride = std::max(1, (raw.frame_count + kMaxPosedFrames - 1) / kMaxPosedFrames);
  if (stride > 1) {
    bvh::RawClip sampled;
    sampled.source = raw.source;
    sampled.joints = raw.joints;
    sampled.channel_count = raw.channel_count;
    sampled.frame_time = raw.frame_time * stride;
    for (int f = 0; f < raw.frame_count; f += stride, ++sampled.frame_count)
      sampled.values.insert(sampled.values.end(), raw.values.begin() + ptrdiff_t(size_t(f) * raw.channel_count),
                            raw.values.begin() + ptrdiff_t(size_t(f + 1) * raw.channel_count));
    out.clip = ImportClip(sampled, as_is);
  } else {
    out.clip = ImportClip(raw, as_is);
  }
  const Skeleton& sk = out.clip.skeleton;
  const Motion& m = out.clip.motion;
  out.roles = MapRoles(sk.names, sk.parents, "auto");
  const int n = sk.joint_count();

  std::vector<Eigen::Vector3d> rest_t = sk.rest_translations;
  std::vector<Eigen::Quaterniond> rest_r(size_t(n), Eigen::Quaterniond::Identity());
  out.posed_frames = m.frame_count > 0 ? m.frame_count : 1;
  out.positions.resize(size_t(out.posed_frames) * size_t(n));
  out.foot_tips.assign(size_t(out.posed_frames) * 2, Eigen::Vector3d::Zero());
  std::vector<Eigen::Quaterniond> world_r(static_cast<size_t>(n));
  for (int k = 0; k < out.posed_frames; ++k) {
    LocalToModelJob job;
    job.skeleton = &sk;
    if (m.frame_count > 0) {
      job.translations = m.translations.data() + size_t(k) * size_t(n);
      job.rotations = m.rotations.data() + size_t(k) * size_t(n);
    } else {
      job.translations = rest_t.data();
      job.rotations = rest_r.data();
    }
    job.out_positions = out.positions.data() + size_t(k) * size_t(n);
    job.out_rotations = world_r.data();
    if (!job.Run()) throw Error(raw.source, 0, "cannot pose the clip: its skeleton is inconsistent");
    for (int s = 0; s < 2; ++s) {
      const LimbRoles& limb = out.roles.side[s];
      const int tip = limb.toe >= 0 ? limb.toe : limb.ankle;
      Eigen::Vector3d& t = out.foot_tips[size_t(k) * 2 + size_t(s)];
      if (tip < 0) continue;
      t = job.out_positions[tip];
      if (sk.has_end_site[size_t(tip)])
        t = EndSitePosition(sk, tip, job.out_positions[tip], world_r[size_t(tip)]);
    }
  }
  return out;
}

}  // namespace walktune::detail
