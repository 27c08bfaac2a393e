"""The annealer against scipy's dual_annealing and CMA-ES on exactly the same C++ objective.

Run from the repository root:
    PYTHONPATH=addon /usr/bin/python3 bench/bench_tuner.py [--budget N] [--seeds S] [--methods M ...]
                                                           [CLIP.bvh ...]

Every method starts from the default parameters, works in the same bounded box of 194 parameters and
gets the same number of objective evaluations (--budget, default 24000, a quarter of the CLI's) on the
default (steadiest) gait cycle of each clip (default: two shared clips). The objective is the native WalkObjective:
the peers call it as a Python callable (a full evaluation each call, GIL released); the annealer uses
its cheap one-parameter re-evaluation, so its wall time per evaluation is lower by design.

Printed per clip and method, over the seeds: median final f, median MPJPE, median number of
evaluations the method needed to reach the median final f of its peer (the annealer's peer is the best
other method on that clip, the one with the lowest median final f; every other method's peer is the
annealer; "-" = not reached on most seeds within the budget), and median wall time. For the peers it
is read from their trace (every call is seen). The annealer reports progress only when its chains
exchange states (every few thousand evaluations), too coarse for a trace, so for it the figure is the
smallest budget, on a grid of --budget/12 steps, whose whole run (its cooling laid out over that
budget) ends at or below the peer's f. Then 1 versus 2 threads evaluations per second for the annealer (whose
result does not depend on the thread count, which is checked), and the wall time of a default tune
(the CLI's budget on 2 threads).

Peers: scipy.optimize.dual_annealing with no_local_search=True and with the default local search;
CMA-ES (python3-cmaes, `from cmaes import CMA`) in coordinates normalised to the unit box, sigma 0.2,
its default population size, samples clipped into the box.
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
MOCAP = os.path.join(ROOT, "..", "shared", "mocap")
DEFAULT_CLIPS = ["cmu_07_03_walk.bvh", "cmu_08_06_walk.bvh"]


class Budgeted:
    """The objective as a Python callable that counts calls, keeps the best-so-far trace and refuses to
    go over the budget (returns the best value so far, which moves no optimiser anywhere)."""

    def __init__(self, objective, budget):
        self.objective = objective
        self.budget = budget
        self.calls = 0
        self.best = np.inf
        self.best_x = None
        self.trace = []  # (calls, best) whenever the best improves.

    def __call__(self, x):
        if self.calls >= self.budget:
            return self.best
        x = np.clip(np.asarray(x, dtype=float), self.objective.lower, self.objective.upper)
        f = self.objective(x)
        self.calls += 1
        if f < self.best:
            self.best = f
            self.best_x = x.copy()
            self.trace.append((self.calls, f))
        return f


def evaluations_to_reach(trace, target):
    for calls, f in trace:
        if f <= target:
            return calls
    return None


def annealer_budget_to_reach(objective, x0, seed, budget, target, steps=12):
    """Smallest budget on a grid of budget/steps whose annealer run ends at or below target; None if none."""
    from walktune.native import _native

    for k in range(1, steps + 1):
        b = max(1, budget * k // steps)
        if _native.anneal(objective, x0, seed=seed, threads=2, max_evaluations=b)["best_f"] <= target:
            return b
    return None


def run_annealer(objective, x0, seed, budget, threads=2):
    from walktune.native import _native

    trace = []
    start = time.perf_counter()
    r = _native.anneal(objective, x0, seed=seed, threads=threads, max_evaluations=budget,
                       progress=lambda p: trace.append((p["evaluations"], p["best_f"])), progress_hz=1e9)
    wall = time.perf_counter() - start
    return r["best_x"], r["best_f"], r["evaluations"], wall, trace


def run_dual_annealing(objective, x0, seed, budget, local_search):
    from scipy.optimize import dual_annealing

    fn = Budgeted(objective, budget)
    bounds = list(zip(objective.lower, objective.upper))
    start = time.perf_counter()
    dual_annealing(fn, bounds, x0=x0, maxfun=budget, seed=seed, no_local_search=not local_search)
    wall = time.perf_counter() - start
    return fn.best_x, fn.best, fn.calls, wall, fn.trace


def run_cmaes(objective, x0, seed, budget):
    from cmaes import CMA

    lo, hi = objective.lower, objective.upper
    span = np.where(hi > lo, hi - lo, 1.0)
    fn = Budgeted(objective, budget)
    # No `bounds` given to CMA: with 194 dimensions almost every sample has some coordinate outside the
    # unit box and cmaes's resampling then dominates the run; samples are clipped into the box instead
    # (Budgeted clips), the usual treatment of box constraints in CMA-ES.
    opt = CMA(mean=(x0 - lo) / span, sigma=0.2, seed=seed)
    start = time.perf_counter()
    while fn.calls < budget:
        solutions = []
        for _ in range(opt.population_size):
            u = opt.ask()
            solutions.append((u, fn(lo + np.clip(u, 0.0, 1.0) * span)))
        opt.tell(solutions)
    wall = time.perf_counter() - start
    return fn.best_x, fn.best, fn.calls, wall, fn.trace


METHODS = [
    ("annealer", "walktune annealer", lambda o, x0, s, b: run_annealer(o, x0, s, b)),
    ("da", "dual_annealing (no local search)", lambda o, x0, s, b: run_dual_annealing(o, x0, s, b, False)),
    ("da-local", "dual_annealing (local search)", lambda o, x0, s, b: run_dual_annealing(o, x0, s, b, True)),
    ("cmaes", "CMA-ES", lambda o, x0, s, b: run_cmaes(o, x0, s, b)),
]


def mpjpe(objective, x):
    objective(x)
    return objective.report()["mpjpe_m"]


def main(argv):
    from walktune.cli.common import load_clip
    from walktune.native import _native

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="*")
    ap.add_argument("--budget", type=int, default=24000)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--methods", nargs="+", choices=[key for key, _, _ in METHODS], default=None,
                    help="methods to run (default: all; the annealer always runs). CMA-ES costs minutes a run")
    args = ap.parse_args(argv[1:])
    chosen = [(name, method) for key, name, method in METHODS
              if args.methods is None or key in args.methods or key == "annealer"]
    if len(chosen) < 2:
        ap.error("--methods: name at least one peer of the annealer")
    clips = args.clips or [os.path.join(MOCAP, c) for c in DEFAULT_CLIPS]
    missing = [c for c in clips if not os.path.exists(c)]
    if missing:
        print("bench_tuner: skipped: %s not found (the shared MoCap folder ../shared/mocap is absent)"
              % ", ".join(missing))
        return 0
    seeds = list(range(1, args.seeds + 1))
    print("budget %d evaluations per run, seeds %s, machine load average %.1f"
          % (args.budget, seeds, os.getloadavg()[0]))
    for clip_path in clips:
        fit = _native.prepare_clip_fit(load_clip(clip_path))
        cycle = _native.default_cycle(fit)
        objective = _native.make_cycle_objective(fit, cycle)
        x0 = objective.state.copy()
        f0 = objective(x0)
        results = {}
        for name, method in chosen:
            runs = []
            for seed in seeds:
                best_x, best_f, evals, wall, trace = method(objective, x0, seed, args.budget)
                runs.append({"f": best_f, "mpjpe": mpjpe(objective, best_x), "evals": evals, "wall": wall,
                             "trace": trace})
                print("  %s %s seed %d: f %.3f, MPJPE %.2f cm, %d evaluations, %.1f s"
                      % (os.path.basename(clip_path), name, seed, best_f, 100 * runs[-1]["mpjpe"], evals, wall),
                      flush=True)
            results[name] = runs
        medians = {name: statistics.median(r["f"] for r in runs) for name, runs in results.items()}
        print()
        print("%s, cycle %d: f at the defaults %.3f" % (os.path.basename(clip_path), cycle, f0))
        header = ("method", "median f", "median MPJPE cm", "evals to peer's f", "median wall s")
        print("%-34s %10s %16s %18s %14s" % header)
        print("%-34s %10s %16s %18s %14s" % tuple("-" * len(h) if i else "-" * 34 for i, h in enumerate(header)))
        best_peer = min((name for name in medians if name != "walktune annealer"), key=medians.get)
        for name, runs in results.items():
            peer = best_peer if name == "walktune annealer" else "walktune annealer"
            if name == "walktune annealer":
                reach = [annealer_budget_to_reach(objective, x0, seed, args.budget, medians[peer]) for seed in seeds]
            else:
                reach = [evaluations_to_reach(r["trace"], medians[peer]) for r in runs]
            reached = [v for v in reach if v is not None]
            reach_text = ("%d" % statistics.median(reached)) if len(reached) * 2 > len(reach) else "-"
            reach_text += " (%d/%d)" % (len(reached), len(reach))
            print("%-34s %10.3f %16.2f %18s %14.2f" % (name, medians[name],
                                                       100 * statistics.median(r["mpjpe"] for r in runs),
                                                       reach_text, statistics.median(r["wall"] for r in runs)))
        print("(peer of the annealer: the best other method here, %s; of the others: the annealer)" % best_peer)
        print()

    # Thread scaling of the annealer on the first clip; the result must not depend on the threads.
    fit = _native.prepare_clip_fit(load_clip(clips[0]))
    objective = _native.make_cycle_objective(fit, _native.default_cycle(fit))
    x0 = objective.state.copy()
    rates = {}
    best = {}
    for threads in (1, 2):
        start = time.perf_counter()
        r = _native.anneal(objective, x0, seed=1, threads=threads, max_evaluations=args.budget)
        rates[threads] = r["evaluations"] / (time.perf_counter() - start)
        best[threads] = r["best_x"]
    same = bool(np.array_equal(best[1], best[2]))
    print("annealer evaluations/s: 1 thread %.0f, 2 threads %.0f (%.2fx); identical results: %s; load %.1f"
          % (rates[1], rates[2], rates[2] / rates[1], same, os.getloadavg()[0]))
    # What `walktune tune` pays by default: its budget, 2 threads, the fastest of three runs.
    from walktune.cli.cmd_tune import DEFAULT_BUDGET
    walls = []
    for _ in range(3):
        start = time.perf_counter()
        _native.anneal(objective, x0, seed=1, threads=2, max_evaluations=DEFAULT_BUDGET)
        walls.append(time.perf_counter() - start)
    print("default tune (%d evaluations, 2 threads, %s): %.2f s, fastest of 3 (target <= 0.6 s: %s); load %.1f"
          % (DEFAULT_BUDGET, os.path.basename(clips[0]), min(walls), "met" if min(walls) <= 0.6 else "NOT met",
             os.getloadavg()[0]))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
