"""Objective of eq. 1: C++ versus vectorised numpy implementations of the same computation.

Run from the repository root:  PYTHONPATH=addon /usr/bin/python3 bench/bench_objective.py [CLIP.bvh]

One clip (default ../shared/mocap/cmu_02_01_walk.bvh), its default gait cycle resampled to 60 frames,
31 joints. What each side computes, per evaluation:

  numpy FK+distance  from the procedure's local poses (translations and pose quaternions, K x J, taken
                     from C++ once, before timing): forward kinematics over the skeleton (vectorised
                     over frames and over all joints of one tree depth, one depth at a time), removal
                     of the walking frame's progression, and the weighted sum of Euclidean distances to
                     the MoCap target. Two variants, both timed:
                       quaternions: a quaternion product and a quaternion rotation per depth;
                       matrices:    one quaternion-to-matrix conversion of all K x J local rotations,
                                    then one batched matmul per depth.
                     The faster of the two is the baseline every ratio is taken against.
  C++ FK+distance    exactly the same work on the same local poses, as the objective holds them
                     (joint-major arrays over frames, which the pose job writes directly;
                     WalkObjective::FkDistanceOfState), in the widest registers the CPU has.
  C++ full           what the annealer's Reset does: the walk procedure (194 parameters -> local
                     poses for all 60 frames) plus FK and distances, keeping every cache.
  C++ one-parameter  a proposal changing one parameter (cycling over all 194), recomputing only the
                     frames, joint groups and FK subtrees it influences and resampling only the
                     channels it enters.

Both numpy values must agree with the C++ value to 1e-6 relative; the script fails otherwise.
Targets: C++ FK+distance >= 300x the faster numpy; one-parameter re-evaluation <= 0.3x a full one; full
evaluation <= 30 us and one-parameter re-evaluation <= 6 us.
"""

import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
MOCAP = os.path.join(ROOT, "..", "shared", "mocap")


from walktune.rotations import quaternion_multiply, quaternion_rotate, quaternions_to_matrices  # noqa: E402


class NumpyObjective:
    """FK + distance of eq. 1 in numpy with quaternions, vectorised over frames and over the joints of one
    depth."""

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
            wp[:, idx] = wp[:, par] + quaternion_rotate(pq, t[:, idx])
            wq[:, idx] = quaternion_multiply(pq, q[:, idx])
        return self.distance(wp, step_length_m)

    def distance(self, wp, step_length_m):
        e = wp - self.target
        e[:, :, 1] -= (2.0 * step_length_m * self.phase)[:, None]
        return float(np.sum(np.sqrt(np.einsum("kjc,kjc->kj", e, e)) @ self.weights))


class NumpyMatrixObjective(NumpyObjective):
    """The same FK + distance with rotation matrices: the local quaternions become matrices once, then
    each depth is one batched matmul for the world rotations and one for the offsets."""

    def __call__(self, t, q, step_length_m):
        r = quaternions_to_matrices(q)  # (K, J, 3, 3)
        wp = np.empty_like(t)
        wr = np.empty_like(r)
        root = self.levels[0]
        wp[:, root] = t[:, root]
        wr[:, root] = r[:, root]
        for idx, par in zip(self.levels[1:], self.level_parents[1:]):
            pr = wr[:, par]
            wp[:, idx] = wp[:, par] + np.matmul(pr, t[:, idx, :, None])[..., 0]
            wr[:, idx] = np.matmul(pr, r[:, idx])
        return self.distance(wp, step_length_m)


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
    variants = [("quaternions", NumpyObjective(objective.parents, objective.weights, objective.target_positions)),
                ("matrices", NumpyMatrixObjective(objective.parents, objective.weights, objective.target_positions))]
    f_np = {name: fn(t, q, step_length_m) for name, fn in variants}
    f_fk = objective.fk_distance(t, q, step_length_m)
    rel = max(abs(f - f_cpp) / abs(f_cpp) for f in f_np.values())
    info = objective.target_info
    print("clip %s, cycle %d (%s foot, frames %d..%d), %d frames x %d joints"
          % (os.path.basename(clip_path), cycle, info["foot"], info["start_frame"], info["end_frame"],
             objective.frames_per_cycle, objective.joint_count))
    print("f: C++ full %.12f, C++ FK+distance %.12f, numpy quaternions %.12f, numpy matrices %.12f "
          "(largest relative difference to C++ %.2e; numpy variants differ by %.2e)"
          % (f_cpp, f_fk, f_np["quaternions"], f_np["matrices"], rel,
             abs(f_np["quaternions"] - f_np["matrices"]) / abs(f_cpp)))
    if rel > 1e-6 or abs(f_fk - f_cpp) > 1e-9 * abs(f_cpp):
        print("bench_objective: FAILED: the implementations disagree")
        return 1

    numpy_rates = {name: rate(lambda n, fn=fn: [fn(t, q, step_length_m) for _ in range(n)]) for name, fn in variants}
    fastest = max(numpy_rates, key=numpy_rates.get)
    numpy_rate = numpy_rates[fastest]
    fk_rate = rate(lambda n: objective.fk_distance_repeat(n))
    full_rate = rate(lambda n: objective.reset_repeat(x, n))
    objective(x)
    one_rate = rate(lambda n: objective.propose_repeat(n))
    objective(x)

    rows = [("numpy FK+distance, %s" % name, r, "%.2fx the faster numpy%s" % (r / numpy_rate, " (baseline)"
                                                                             if name == fastest else ""))
            for name, r in numpy_rates.items()]
    rows += [
        ("C++ FK+distance", fk_rate, "%.0fx the faster numpy" % (fk_rate / numpy_rate)),
        ("C++ full (procedure+FK+distance)", full_rate, "%.1fx the faster numpy's FK+distance" % (full_rate / numpy_rate)),
        ("C++ one-parameter re-evaluation", one_rate, "%.2fx the cost of a full one" % (full_rate / one_rate)),
    ]
    print()
    print("%-36s %14s %12s  %s" % ("evaluation", "per second", "us each", "ratio"))
    print("%-36s %14s %12s  %s" % ("-" * 36, "-" * 14, "-" * 12, "-" * 40))
    for name, r, ratio in rows:
        print("%-36s %14.0f %12.2f  %s" % (name, r, 1e6 / r, ratio))
    print()
    print("C++ FK kernel: %d doubles a register; pose job's joint pass: %s"
          % (objective.fk_width, _native.joint_pass_kernel()))
    met = lambda ok: "met" if ok else "NOT met"  # noqa: E731
    print("targets: C++ FK+distance >= 300x the faster numpy: %s; one-parameter <= 0.3x full: %s"
          % (met(fk_rate / numpy_rate >= 300), met(full_rate / one_rate <= 0.3)))
    print("         full evaluation <= 30 us: %s; one-parameter re-evaluation <= 6 us: %s"
          % (met(1e6 / full_rate <= 30.0), met(1e6 / one_rate <= 6.0)))
    print("machine load average (1 min): %.1f" % os.getloadavg()[0])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
