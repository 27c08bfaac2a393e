#include "walktune/gait/foot_contact_job.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace walktune {
namespace {

// Half width of the centred moving average on the ankle speed, seconds (5 frames at 120 fps).
constexpr double kSpeedSmoothingHalfSeconds = 0.02;
// Hysteresis: a found plant grows while the foot is below this multiple of contact_speed_mps.
constexpr double kGrowSpeedFactor = 2.0;
// Heel strike also needs the foot down: not coming lower by more than this fraction of
// contact_height_m (1.5 cm by default) within the next kSettleSeconds. Stepping down onto a lower
// block, the foot stops travelling a few centimetres above it and is then lowered; it is not on the
// ground until it is down.
constexpr double kStrikeHeightFactor = 1.0 / 4.0;
// How far ahead "down" looks for the foot still coming lower, seconds.
constexpr double kSettleSeconds = 0.1;

int FramesOf(double seconds, double fps) { return std::max(1, int(std::lround(seconds * fps))); }

}  // namespace

bool FootContactJob::Validate() const {
  if (!positions || !out_contacts) return false;
  if (joint_count <= 0 || frame_count <= 0 || fps <= 0.0) return false;
  if (first_frame < 0 || first_frame >= frame_count) return false;
  if (ankle < 0 || ankle >= joint_count || toe >= joint_count || toe < -1) return false;
  if (!(options.contact_speed_mps > 0.0) || !(options.contact_height_m > 0.0) ||
      !(options.min_contact_seconds >= 0.0))
    return false;
  return true;
}

bool FootContactJob::Run() const {
  if (!Validate()) return false;
  const int m = frame_count - first_frame;
  const size_t stride = size_t(joint_count);
  auto ankle_at = [&](int i) -> const Eigen::Vector3d& {
    return positions[size_t(first_frame + i) * stride + size_t(ankle)];
  };
  auto toe_at = [&](int i) -> const Eigen::Vector3d& {
    return positions[size_t(first_frame + i) * stride + size_t(toe)];
  };

  // Smoothed horizontal speeds of the ankle and the toe, and the foot's lowest point above its sole.
  // `raw` keeps the ankle's unsmoothed speed: heel strike is placed on it (see below).
  std::vector<double> raw(size_t(m), 0.0), toe_raw, speed, toe_speed, sole(size_t(m), 0.0);
  const int h = FramesOf(kSpeedSmoothingHalfSeconds, fps);
  auto smoothed_speed = [&](auto&& joint_at, std::vector<double>& unsmoothed,
                            std::vector<double>* out) {
    // Central differences (one-sided at the ends).
    unsmoothed.assign(size_t(m), 0.0);
    for (int i = 0; i < m; ++i) {
      const int a = std::max(0, i - 1), b = std::min(m - 1, i + 1);
      if (b > a) {
        const Eigen::Vector3d d = joint_at(b) - joint_at(a);
        unsmoothed[size_t(i)] = std::hypot(d.x(), d.y()) * fps / double(b - a);
      }
    }
    // Centred moving average by a running sum: one pass, no per-frame allocation.
    out->assign(size_t(m), 0.0);
    double sum = 0.0;
    int lo = 0, hi = -1;  // Window [lo, hi] currently summed.
    for (int i = 0; i < m; ++i) {
      const int want_lo = std::max(0, i - h), want_hi = std::min(m - 1, i + h);
      while (hi < want_hi) sum += unsmoothed[size_t(++hi)];
      while (lo < want_lo) sum -= unsmoothed[size_t(lo++)];
      (*out)[size_t(i)] = sum / double(hi - lo + 1);
    }
  };
  smoothed_speed(ankle_at, raw, &speed);
  if (toe >= 0) smoothed_speed(toe_at, toe_raw, &toe_speed);
  for (int i = 0; i < m; ++i) {
    double low = ankle_at(i).z() - rest_ankle_height_m;
    if (toe >= 0) low = std::min(low, toe_at(i).z() - rest_toe_height_m);
    sole[size_t(i)] = low;
  }

  const double slow = options.contact_speed_mps;
  const double grow = kGrowSpeedFactor * slow;
  const int min_frames = FramesOf(options.min_contact_seconds, fps);
  const int settle_frames = FramesOf(kSettleSeconds, fps);

  // Runs of slow frames. Two runs are one plant when the gap between them is shorter than a plant
  // (the forefoot slap at heel strike) or when the toe stays put through the gap: the heel rises and
  // the ankle moves while the foot rolls over its planted toe, which on the terrain blocks can last a
  // quarter of a second before the toe leaves. The toe is held to the hysteresis speed, as a found
  // plant is when it grows.
  struct Run {
    int a, b;
  };
  auto toe_planted = [&](int from, int to) {
    if (toe < 0) return false;
    for (int i = from; i <= to; ++i)
      if (toe_speed[size_t(i)] >= grow) return false;
    return true;
  };
  std::vector<Run> runs;
  for (int i = 0; i < m;) {
    if (speed[size_t(i)] >= slow) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < m && speed[size_t(j + 1)] < slow) ++j;
    if (!runs.empty() &&
        (i - runs.back().b - 1 < min_frames || toe_planted(runs.back().b + 1, i - 1)))
      runs.back().b = j;
    else
      runs.push_back({i, j});
    i = j + 1;
  }

  // A planted foot is still vertically too. A slow run in which the foot stands still at two levels
  // more than contact_height_m apart holds two plants: a short plant on a block and the step off it
  // that moves the foot mostly down, or the step up to it mostly up, are slow horizontally all along.
  // Left whole, the run's local ground would be the lower level and the plant above it lost; so the
  // run is split between the two levels.
  {
    std::vector<double> rise(size_t(m), 0.0), climb;
    for (int i = 0; i < m; ++i) {
      const int a = std::max(0, i - 1), b = std::min(m - 1, i + 1);
      if (b > a) rise[size_t(i)] = std::abs(sole[size_t(b)] - sole[size_t(a)]) * fps / double(b - a);
    }
    climb.assign(size_t(m), 0.0);
    for (int i = 0; i < m; ++i) {
      const int a = std::max(0, i - h), b = std::min(m - 1, i + h);
      double sum = 0.0;
      for (int j = a; j <= b; ++j) sum += rise[size_t(j)];
      climb[size_t(i)] = sum / double(b - a + 1);
    }
    std::vector<Run> split;
    for (const Run& run : runs) {
      // Levels: stretches of a plant's length at least where the foot is still vertically.
      struct Level {
        int a, b;
        double sole;
      };
      std::vector<Level> levels;
      for (int i = run.a; i <= run.b;) {
        if (climb[size_t(i)] >= slow) {
          ++i;
          continue;
        }
        int j = i;
        while (j + 1 <= run.b && climb[size_t(j + 1)] < slow) ++j;
        if (j - i + 1 >= min_frames) {
          double low_sole = sole[size_t(i)];
          for (int k = i; k <= j; ++k) low_sole = std::min(low_sole, sole[size_t(k)]);
          // The apex of a swing that hardly moves forward is still too; but the foot comes up to it
          // and goes down from it, where a foot lands on a plant from above.
          auto lower_within = [&](int from, int to) {
            for (int k = std::max(0, from); k <= std::min(m - 1, to); ++k)
              if (sole[size_t(k)] < low_sole - kStrikeHeightFactor * options.contact_height_m) return true;
            return false;
          };
          if (!(lower_within(i - settle_frames, i - 1) && lower_within(j + 1, j + settle_frames)))
            levels.push_back({i, j, low_sole});
        }
        i = j + 1;
      }
      // Each part keeps its own level and not the frames of the move between: they would be the
      // part's lowest frames and set its ground between the two levels.
      int from = run.a;
      for (size_t l = 1; l < levels.size(); ++l) {
        if (std::abs(levels[l].sole - levels[l - 1].sole) <= options.contact_height_m) continue;
        split.push_back({from, levels[l - 1].b});
        from = levels[l].a;
      }
      split.push_back({from, run.b});
    }
    runs = std::move(split);
  }

  std::vector<FootContact> found;
  int previous_end = -1;  // Last frame (relative) of the previous plant; plants never overlap.
  for (size_t r = 0; r < runs.size(); ++r) {
    const Run run = runs[r];
    // Local ground: the foot's own lowest point over the slow run.
    int k = run.a;
    for (int i = run.a; i <= run.b; ++i)
      if (sole[size_t(i)] < sole[size_t(k)]) k = i;
    const double ceiling = sole[size_t(k)] + options.contact_height_m;
    auto low = [&](int i) { return sole[size_t(i)] <= ceiling; };
    // Down: the foot will not come lower than this by more than the strike band within the next
    // kSettleSeconds. Measured against what follows rather than against the run's minimum, because the
    // stance level itself drifts by a few centimetres over a long plant (marker drift, foot roll).
    const double strike_band = kStrikeHeightFactor * options.contact_height_m;
    auto down = [&](int i) {
      double lowest = sole[size_t(i)];
      for (int j = i + 1; j <= std::min(m - 1, i + settle_frames); ++j)
        lowest = std::min(lowest, sole[size_t(j)]);
      return sole[size_t(i)] - lowest <= strike_band;
    };
    // The low part of the run around its lowest frame, starting once the foot is down...
    int a = k, b = k;
    while (a - 1 >= run.a && low(a - 1)) --a;
    while (b + 1 <= run.b && low(b + 1)) ++b;
    while (a < k && !down(a)) ++a;
    // ...grown by hysteresis while the foot stays fairly slow and low. Backwards, towards heel strike,
    // on the unsmoothed speed and across excursions shorter than a plant: when the heel lands the
    // ankle has nearly stopped, then the foot rotates about the heel and the ankle moves forward a few
    // centimetres in a few frames until the forefoot is down. Smoothing would merge that slap with
    // the end of the swing and put heel strike at foot-flat, about 50 ms late.
    const int next_start = r + 1 < runs.size() ? int(runs[r + 1].a) : m;
    for (;;) {
      int j = a - 1;  // Nearest earlier frame that is slow enough and down, within a plant's length.
      while (j > previous_end && a - j <= min_frames && !(raw[size_t(j)] < grow && down(j))) --j;
      if (j <= previous_end || a - j > min_frames) break;
      bool all_low = true;
      for (int i = j; i < a; ++i) all_low = all_low && low(i);
      if (!all_low) break;
      a = j;
    }
    while (b + 1 < next_start && speed[size_t(b + 1)] < grow && low(b + 1)) ++b;
    // A run found while the foot was still being lowered has grown forwards into the plant proper;
    // its start is where the foot is down.
    while (a < b && !down(a)) ++a;
    if (b - a + 1 < min_frames && !(!found.empty() && a - previous_end - 1 < min_frames)) continue;
    // Plants that end up closer than a plant's length are one plant that slid a little on landing.
    if (!found.empty() && a - (found.back().end_frame - first_frame) - 1 < min_frames) {
      found.back().end_frame = first_frame + b;
    } else {
      FootContact c;
      c.foot = foot;
      c.start_frame = first_frame + a;
      c.end_frame = first_frame + b;
      found.push_back(c);
    }
    previous_end = b;
  }

  // Ground point: per-coordinate median of the ankle over the plant (robust to the heel-strike and
  // toe-off frames at its ends), z lowered by the rest ankle height.
  std::vector<double> xs, ys, zs;
  auto median = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  for (FootContact& c : found) {
    xs.clear();
    ys.clear();
    zs.clear();
    for (int f = c.start_frame; f <= c.end_frame; ++f) {
      const Eigen::Vector3d& p = positions[size_t(f) * stride + size_t(ankle)];
      xs.push_back(p.x());
      ys.push_back(p.y());
      zs.push_back(p.z());
    }
    c.position = Eigen::Vector3d(median(xs), median(ys), median(zs) - rest_ankle_height_m);
    out_contacts->push_back(c);
  }
  return true;
}

}  // namespace walktune
