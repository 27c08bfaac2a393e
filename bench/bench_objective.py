"""Objective of eq. 1: C++ versus a vectorised numpy implementation of the same computation.

Run from the repository root:  PYTHONPATH=addon /usr/bin/python3 bench/bench_objective.py [CLIP.bvh]

One clip (default ../shared/mocap/cmu_02_01_walk.bvh), its middle gait cycle resampled to 60 frames,
31 joints. What each side computes, per evaluation:

  numpy FK+distance  from the procedure's local poses (translations and pose quaternions, K x J, taken
                     from C++ once, before timing): forward kinematics over the skeleton (vectorised
                     over frames and over all joints of one tree depth, one depth at a time), removal
                     of the walking frame's progression, and the weighted sum of Euclidean distances to
                     the MoCap target.
  C++ FK+distance    exactly the same work on the same local poses, as the objective holds them
                     (joint-major arrays over frames, which the pose job writes directly;
                     WalkObjective::FkDistanceOfState), in the widest registers the CPU has.
  C++ full           what the annealer's Reset does: the walk procedure (194 parameters -> local
                     poses for all 60 frames) plus FK and distances, keeping every cache.
  C++ one-parameter  a proposal changing one parameter (cycling over all 194), recomputing only the
                     frames, joint groups and FK subtrees it influences and resampling only the
                     channels it enters.

The numpy value must agree with the C++ value to 1e-6 relative; the script fails otherwise.
Targets (docs/DESIGN.md section 8): C++ >= 300x numpy; one-parameter re-evaluation <= 0.3x a full one.
"""

import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
MOCAP = os.path.join(ROOT, "..", "shared", "mocap")


def quat_mul(a, b):
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def quat_rotate(q, v):
    # v + 2 w (u x v) + 2 u x (u x v), u the vector part.
    u = q[..., 1:]
    w = q[..., :1]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


class NumpyObjective:
    """FK + distance of eq. 1 in numpy, vectorised over frames and over the joints of one depth."""

    def __init__(self, parents, weights, target):
        self.parents = np.asarray(parents)
        self.weights = np.asarray(weights, dtype=float)
        self.target = np.asarray(target, dtype=float)  # (K, J, 3)
        k = self.target.shape[0]
        self.phase = np.arange(k) / k
        depth = np.zeros(len(parents), dtype=int)
        for j, p in enumerate(parents):
            depth[j] = 0 if p < 0 else depth[p] + 1
        self.levels = [np.nonzero(depth == d)[0] for d in range(depth.max() + 1)]
        self.level_parents = [self.parents[idx] for idx in self.levels]

    def __call__(self, t, q, step_length_m):
        wp = np.empty_like(t)
        wq = np.empty_like(q)
        root = self.levels[0]
        wp[:, root] = t[:, root]
        wq[:, root] = q[:, root]
        for idx, par in zip(self.levels[1:], self.level_parents[1:]):
            pq = wq[:, par]
            wp[:, idx] = wp[:, par] + quat_rotate(pq, t[:, idx])
            wq[:, idx] = quat_mul(pq, q[:, idx])
        e = wp - self.target
        e[:, :, 1] -= (2.0 * step_length_m * self.phase)[:, None]
        return float(np.sum(np.sqrt(np.einsum("kjc,kjc->kj", e, e)) @ self.weights))


def rate(fn, min_seconds=1.0):
    """Calls fn(n) with growing n until it runs min_seconds; returns calls per second."""
    n = 1
    while True:
        start = time.perf_counter()
        fn(n)
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return n / elapsed
        n = max(n * 2, int(n * min_seconds / max(elapsed, 1e-9) * 1.2))


def main(argv):
    from walktune.cli.common import load_clip
    from walktune.native import _native

    clip_path = argv[1] if len(argv) > 1 else os.path.join(MOCAP, "cmu_02_01_walk.bvh")
    if not os.path.exists(clip_path):
        print("bench_objective: skipped: %s not found (the shared MoCap folder ../shared/mocap is absent)"
              % clip_path)
        return 0
    fit = _native.prepare_clip_fit(load_clip(clip_path))
    cycle = _native.default_cycle(fit)
    objective = _native.make_cycle_objective(fit, cycle, frames_per_cycle=60)
    if not objective.rest_rotations_identity:
        print("bench_objective: the numpy side assumes identity rest rotations (BVH skeletons); this clip has others")
        return 1
    x = objective.state.copy()
    f_cpp = objective(x)
    t, q = objective.local_poses()
    step_length_m = x[objective.parameter_names.index("step_length")] * objective.leg_length_m
    npo = NumpyObjective(objective.parents, objective.weights, objective.target_positions)
    f_np = npo(t, q, step_length_m)
    f_fk = objective.fk_distance(t, q, step_length_m)
    rel = abs(f_np - f_cpp) / abs(f_cpp)
    info = objective.target_info
    print("clip %s, cycle %d (%s foot, frames %d..%d), %d frames x %d joints"
          % (os.path.basename(clip_path), cycle, info["foot"], info["start_frame"], info["end_frame"],
             objective.frames_per_cycle, objective.joint_count))
    print("f: C++ full %.9f, C++ FK+distance %.9f, numpy FK+distance %.9f (relative difference %.2e)"
          % (f_cpp, f_fk, f_np, rel))
    if rel > 1e-6 or abs(f_fk - f_cpp) > 1e-9 * abs(f_cpp):
        print("bench_objective: FAILED: the implementations disagree")
        return 1

    numpy_rate = rate(lambda n: [npo(t, q, step_length_m) for _ in range(n)])
    fk_rate = rate(lambda n: objective.fk_distance_repeat(n))
    full_rate = rate(lambda n: objective.reset_repeat(x, n))
    objective(x)
    one_rate = rate(lambda n: objective.propose_repeat(n))
    objective(x)

    rows = [
        ("numpy FK+distance", numpy_rate, "1.0x"),
        ("C++ FK+distance", fk_rate, "%.0fx numpy" % (fk_rate / numpy_rate)),
        ("C++ full (procedure+FK+distance)", full_rate, "%.0fx numpy" % (full_rate / numpy_rate)),
        ("C++ one-parameter re-evaluation", one_rate, "%.2fx the cost of a full one" % (full_rate / one_rate)),
    ]
    print()
    print("%-36s %14s  %s" % ("evaluation", "per second", "ratio"))
    print("%-36s %14s  %s" % ("-" * 36, "-" * 14, "-" * 30))
    for name, r, ratio in rows:
        print("%-36s %14.0f  %s" % (name, r, ratio))
    print()
    print("time per evaluation: numpy %.1f us, C++ FK+distance %.1f us, C++ full %.1f us, one-parameter %.1f us"
          % (1e6 / numpy_rate, 1e6 / fk_rate, 1e6 / full_rate, 1e6 / one_rate))
    print("C++ FK kernel: %d doubles a register" % objective.fk_width)
    print("targets: C++ FK+distance >= 300x numpy: %s; one-parameter <= 0.3x full: %s"
          % ("met" if fk_rate / numpy_rate >= 300 else "NOT met",
             "met" if full_rate / one_rate <= 0.3 else "NOT met"))
    print("machine load average (1 min): %.1f" % os.getloadavg()[0])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
