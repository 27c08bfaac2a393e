"""``walktune library build-default``: a gait library from a folder of MoCap walks, one sample per
usable gait cycle.

Steps (every cycle of every clip gets a line in the log saying what became of it):

1. Screen: the native gait analysis of each clip, and cycle_screen's checks (ground rise, step-over,
   turning, too short a step) drop cycles that are not flat straight walking, with the measure.
2. Cap: a clip with more usable cycles than ``max_cycles_per_clip`` keeps that many, evenly spread
   over the take (the others are logged "not tuned: per-clip cap"), so one long take does not
   outweigh the other clips nor dominate the build time.
3. Reference: the usable cycle whose analysed (step length, step height) is nearest the median of
   all usable cycles (per axis divided by the standard deviation, like the library's sites) is tuned
   first from the procedure's defaults with ``REFERENCE_BUDGET_FACTOR`` times the budget.
4. Tune: with ``consistency="reference"`` (the default) every other cycle starts from the reference
   set at a lower initial temperature and smaller initial steps (``WARM_OPTIONS``), so the annealer
   refines the reference instead of wandering to an unrelated optimum; samples of similar cycles
   stay close in parameter space and a blend of them is still a walk. ``consistency="none"`` tunes
   every cycle from the defaults at the annealer's usual temperature (what ``tune --all-cycles``
   does), for the comparison in docs/library.md and bench/bench_library_loo.py. ``neighbour_pass``
   (``--neighbour-pass``) then re-tunes every kept sample, warm, from the blend the other samples give
   at its site (twice the time for no measured gain: per sample a worse left-out error, on the split
   by subject a tie within noise; so not the default). In every tune the ``HELD_PARAMETERS`` stay at
   their table defaults (a walker's style that the library's two coordinates do not predict).
5. Keep: a tuned cycle whose MPJPE exceeds ``max_mpjpe_m`` is dropped ("poor fit"). A sample sits at
   its tuned step length and height (always positive: the parameter bounds are).

All cycles use the same seed and a fixed chain count, so a build is reproducible whatever --threads.
Parameters are rounded to ``SIGNIFICANT_DIGITS`` significant digits before the fit is measured (the
reported fit is that of the stored values), which keeps the shipped file small.

Every anneal goes through a ``Tuner`` (``tuner=``), which ``library validate`` shares between the
builds of its folds: a cycle tuned from the same start with the same settings is tuned once.
"""

import os
import statistics
import time

from ..cluster.cycle_task import ClipText, make_task
from ..cluster.runner import Job, SerialRunner
from ..io import library_file as lf
from .cycle_screen import screen_cycles

DEFAULT_BUDGET = 8000
DEFAULT_MAX_CYCLES_PER_CLIP = 8
# A tuned cycle fits "poorly" above this MPJPE. The flat CMU walks tune to 3 to 5 cm with the default
# budget; 8 cm is a set whose feet or pelvis are visibly off the clip.
DEFAULT_MAX_MPJPE_M = 0.08
REFERENCE_BUDGET_FACTOR = 3
# Warm starts: a third of the usual initial acceptance of uphill moves (0.3) and half the usual initial
# step (0.1 of the range): enough to adapt the start to the cycle, not to wander off its basin. On the
# split by subject a milder start (the usual 0.3 and 0.1) and a colder one (0.033 and 0.025) tie with
# it within the seed-to-seed noise (docs/library.md, "Choosing the build settings").
WARM_OPTIONS = {"initial_acceptance": 0.1, "initial_step": 0.05}
CHAINS = 4
# Parameters every sample holds at its table default instead of tuning. The pelvis lead is a style of
# the walker more than a function of step length and height (free fits of the 17 flat CMU walks range
# from -0.06 to +0.09 leg lengths, while the cycles of one take agree), so a sample's own value
# misleads every blend it takes part in (leave-one-out, docs/library.md "Held parameters"; on the split
# by subject a free lead ties within noise but makes the library's error far less stable across seeds).
# Its default, 0.01, is about the median of the free fits of the library's cycles.
HELD_PARAMETERS = ("pelvis_lead",)
SIGNIFICANT_DIGITS = 6
CONSISTENCY_MODES = ("reference", "none")
# What the shipped library is built with: re-chosen on the split by subject (docs/library.md, "Choosing
# the build settings").
DEFAULT_CONSISTENCY = "reference"
DEFAULT_NEIGHBOUR_PASS = False


def list_clips(mocap_dir):
    """Sorted BVH files of a folder; ValueError naming the folder when it holds none."""
    mocap_dir = os.fspath(mocap_dir)
    if not os.path.isdir(mocap_dir):
        raise ValueError("--mocap %s: not a folder" % mocap_dir)
    clips = sorted(os.path.join(mocap_dir, n) for n in os.listdir(mocap_dir)
                   if n.lower().endswith(".bvh") and os.path.isfile(os.path.join(mocap_dir, n)))
    if not clips:
        raise ValueError("--mocap %s: the folder holds no .bvh files" % mocap_dir)
    return clips


def even_subsample(items, cap):
    """At most ``cap`` items, evenly spread and including the first and the last."""
    n = len(items)
    if cap <= 0 or n <= cap:
        return list(items)
    if cap == 1:
        return [items[n // 2]]
    picks = sorted({int(round(i * (n - 1) / (cap - 1))) for i in range(cap)})
    return [items[i] for i in picks]


def plan_cycles(clip_paths, max_cycles_per_clip=DEFAULT_MAX_CYCLES_PER_CLIP, screen_options=None):
    """Screens and caps the cycles of the clips; returns (clips, entries).

    ``clips``: [{"path", "clip", "fit"}]; ``entries``: one log record per cycle with the screening
    measures and "decision" = "candidate" | "dropped" | "not tuned", "reason".
    """
    from ..cli.common import load_clip
    from ..native import _native

    clips, entries = [], []
    for path in clip_paths:
        clip = load_clip(path)
        fit = _native.prepare_clip_fit(clip, "auto")
        gait = _native.analyze_gait(clip)
        name = os.path.basename(path)
        clips.append({"path": path, "clip": name, "fit": fit})
        fit_cycles = {(c["start_frame"], c["end_frame"]): i for i, c in enumerate(fit.cycles)}
        usable = []
        for record in screen_cycles(gait, **(screen_options or {})):
            entry = dict(record)
            entry["clip"] = name
            entry["leg_length_m"] = float(fit.leg_length_m)
            entry["fit_cycle"] = fit_cycles.get((record["start_frame"], record["end_frame"]))
            if entry["fit_cycle"] is None:
                entry["reasons"] = entry["reasons"] + ["not a cycle of the fitting analysis"]
            if entry["reasons"]:
                entry["decision"], entry["reason"] = "dropped", "; ".join(entry["reasons"])
            else:
                entry["decision"], entry["reason"] = "candidate", ""
                usable.append(entry)
            entries.append(entry)
        kept = {id(e) for e in even_subsample(usable, max_cycles_per_clip)}
        for e in usable:
            if id(e) not in kept:
                e["decision"] = "not tuned"
                e["reason"] = "per-clip cap: %d of the clip's %d usable cycles are tuned, evenly spread" % (
                    len(kept), len(usable))
    return clips, entries


def choose_reference(candidates):
    """The steady candidate nearest the median analysed site (leg lengths, per axis over the spread).

    Steady: not the first or the last cycle of its clip, which hold gait initiation and termination
    (they fit worst of all cycles and a warm start from one of them drags every other cycle toward an
    atypical walk). Falls back to all candidates when no clip has three cycles.
    """
    last = {}
    for c in candidates:
        last[c["clip"]] = max(last.get(c["clip"], -1), c["cycle"])
    steady = [c for c in candidates if 0 < c["cycle"] < last[c["clip"]]] or candidates
    xs = [c["step_length_m"] / c["leg_length_m"] for c in steady]
    ys = [c["step_height_m"] / c["leg_length_m"] for c in steady]
    mx, my = statistics.median(xs), statistics.median(ys)
    sx = statistics.pstdev(xs) or 1.0
    sy = statistics.pstdev(ys) or 1.0
    best = min(range(len(steady)), key=lambda i: ((xs[i] - mx) / sx) ** 2 + ((ys[i] - my) / sy) ** 2)
    return steady[best]


def _default_value(name):
    from ..native import _native

    return next(p["default"] for p in _native.param_table() if p["name"] == name)


def _parameter_names():
    from ..native import _native

    return [p["name"] for p in _native.param_table()]


def _vector(names, doc):
    return [doc["parameters"][n] for n in names]


class Tuner:
    """Remembers each tuned cycle of the builds under everything that determines it.

    The key is the clip's file name, the cycle's frames, the frames per cycle, the start vector (its
    bytes: a warm start from another reference is another key; None for the defaults), the budget, the
    seed, the chain count, the warm-start options and the held parameters with the values they are
    held at (a build holding another set, or none, is another key). The thread count is not in
    it: the annealer gives bit-identical results whatever the threads (tested). ``tuned`` and
    ``reused`` count the anneals run and the results handed out again.
    """

    def __init__(self):
        self._done = {}
        self.tuned = 0
        self.reused = 0

    @staticmethod
    def key(clip_name, entry, frames_per_cycle, start, budget, seed, warm_options, held):
        import hashlib

        import numpy as np

        digest = "defaults" if start is None else hashlib.sha256(
            np.ascontiguousarray(start, dtype=np.float64).tobytes()).hexdigest()
        return (clip_name, int(entry["start_frame"]), int(entry["end_frame"]), int(frames_per_cycle), digest,
                int(budget), int(seed), CHAINS, tuple(sorted((warm_options or {}).items())),
                tuple(sorted(held.items())))

    def cached(self, key):
        """A copy of the document tuned under ``key``, or None."""
        import copy

        if key not in self._done:
            return None
        self.reused += 1
        return copy.deepcopy(self._done[key])

    def store(self, key, doc):
        import copy

        self.tuned += 1
        self._done[key] = copy.deepcopy(doc)


def held_values(names):
    """{name: table default} of the parameters a build holds; ValueError naming an unknown one."""
    known = set(_parameter_names())
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ValueError("held parameter(s) %s: not in the native parameter table" % ", ".join(unknown))
    return {name: _default_value(name) for name in names}


def _job(entry, clip_texts, start, budget, seed, threads, warm_options, held, frames_per_cycle, start_label):
    """The task tuning one cycle of the build (a fixed chain count, the held parameters ``held``
    {name: value}, parameters rounded to SIGNIFICANT_DIGITS before their fit is measured)."""
    key = Tuner.key(entry["clip"], entry, frames_per_cycle, start, budget, seed, warm_options, held)
    return Job(clip_texts[entry["clip"]],
               make_task(entry["fit_cycle"], seed, CHAINS, budget, frames_per_cycle, threads=threads,
                         start=start, held=held, anneal_options=warm_options,
                         significant_digits=SIGNIFICANT_DIGITS),
               "%s cycle %d" % (entry["clip"], entry["cycle"]), (entry, start_label, budget, key))


def _run(runner, tuner, jobs, on_doc):
    """Runs the jobs the tuner has no result for; on_doc(entry, doc) per cycle, the cached ones first,
    then in the order the others finish. Ctrl-C raises KeyboardInterrupt once the runner has stopped
    (nothing of the build is written)."""
    todo = []
    for job in jobs:
        entry, start_label, budget, key = job.extra
        doc = tuner.cached(key)
        if doc is None:
            todo.append(job)
            continue
        doc["fit"]["start"] = start_label
        on_doc(entry, doc)

    def on_result(job, result):
        entry, start_label, budget, key = job.extra
        if result["interrupted"]:
            return
        doc = result["doc"]
        doc["fit"]["start"] = start_label
        doc["fit"]["budget"] = int(budget)
        tuner.store(key, doc)
        on_doc(entry, doc)

    if todo and runner.run(todo, on_result):
        raise KeyboardInterrupt


def _judge(entry, doc, max_mpjpe_m, stats):
    """Sets the entry's decision from a tuned document; True when the cycle becomes a sample."""
    entry["mpjpe_m"] = float(doc["fit"]["mpjpe_m"])
    entry["seconds"] = float(doc["fit"]["seconds"])
    if entry["mpjpe_m"] > max_mpjpe_m:
        entry["decision"], entry["reason"] = "dropped", "poor fit: MPJPE %.1f cm > %.1f cm" % (
            100 * entry["mpjpe_m"], 100 * max_mpjpe_m)
        stats["poor_fit"] += 1
        return False
    entry["decision"], entry["reason"] = "kept", ""
    return True


def _neighbour_pass(samples, runner, tuner, clip_texts, budget, seed, threads, max_mpjpe_m, warm_options,
                    held, frames_per_cycle, say):
    """Second pass: each sample re-tuned (warm) from the blend the other samples give at its site.

    All starts come from the first pass's samples (not from already re-tuned ones), so the pass does
    not depend on the order the cycles are tuned or finish in. A re-tuned set replaces the first one
    unless its fit got worse than the poor-fit limit allows; it never drops a sample.
    """
    lib_samples = [lf.sample_from_params(doc, i) for i, (_, doc) in enumerate(samples)]
    names = list(lib_samples[0]["parameters"].keys())
    table_names = _parameter_names()
    jobs = []
    for i, (entry, doc) in enumerate(samples):
        others = lib_samples[:i] + lib_samples[i + 1:]
        held_out = lf.GaitLibrary({"parameter_names": names, "samples": others}, "<first pass>")
        site = lib_samples[i]["coordinates"]
        answer = held_out.query(site["step_length_rel"], site["step_height_rel"])
        jobs.append(_job(entry, clip_texts, _vector(table_names, {"parameters": answer["parameters"]}), budget,
                         seed, threads, warm_options, held, frames_per_cycle, "neighbours"))
    second = {}
    _run(runner, tuner, jobs, lambda entry, doc: second.__setitem__(id(entry), doc))
    out = []
    for entry, doc in samples:
        retuned = second[id(entry)]
        before = entry["mpjpe_m"]
        if retuned["fit"]["mpjpe_m"] <= max_mpjpe_m:
            doc = retuned
            entry["mpjpe_m"] = float(retuned["fit"]["mpjpe_m"])
            entry["seconds"] += float(retuned["fit"]["seconds"])
            entry["start"] += ", re-tuned from its neighbours"
        out.append((entry, doc))
        say("%-40s cycle %2d  second pass: MPJPE %5.2f -> %5.2f cm" % (
            entry["clip"], entry["cycle"], 100 * before, 100 * entry["mpjpe_m"]))
    return out


def select_clips(mocap_dir, clip_names=None):
    """The BVH files of the folder, or of those file names in it; ValueError naming what is missing."""
    paths = list_clips(mocap_dir)
    if clip_names is not None:
        wanted = set(clip_names)
        paths = [p for p in paths if os.path.basename(p) in wanted]
        missing = wanted - {os.path.basename(p) for p in paths}
        if missing:
            raise ValueError("--mocap %s: no clip(s) %s" % (mocap_dir, ", ".join(sorted(missing))))
    return paths


def build_default(mocap_dir, budget=DEFAULT_BUDGET, seed=1, threads=2, consistency=DEFAULT_CONSISTENCY,
                  max_cycles_per_clip=DEFAULT_MAX_CYCLES_PER_CLIP, max_mpjpe_m=DEFAULT_MAX_MPJPE_M,
                  clip_names=None, say=None, frames_per_cycle=60, neighbour_pass=DEFAULT_NEIGHBOUR_PASS,
                  warm_options=None, held_parameters=HELD_PARAMETERS, runner=None, tuner=None):
    """Runs the whole build; returns {"doc": library document, "entries": log records, "stats": {...}}.

    ``clip_names`` restricts the build to those file names of the folder (benches, tests).
    ``say(text)`` receives a line per tuned cycle. ``neighbour_pass`` adds the second pass;
    ``warm_options`` replaces WARM_OPTIONS and ``held_parameters`` HELD_PARAMETERS (benches).
    ``runner`` (cluster.runner) runs the cycle tasks: the reference alone first, then every other cycle
    at once, then the neighbour pass; default this process. ``threads`` None lets each worker choose.
    The library is the same wherever it runs. ``tuner``: a Tuner shared with other builds.
    """
    began = time.time()
    clips, entries = plan_cycles(select_clips(mocap_dir, clip_names), max_cycles_per_clip)
    return build_from_plan(clips, entries, budget=budget, seed=seed, threads=threads, consistency=consistency,
                           max_cycles_per_clip=max_cycles_per_clip, max_mpjpe_m=max_mpjpe_m, say=say,
                           frames_per_cycle=frames_per_cycle, neighbour_pass=neighbour_pass,
                           warm_options=warm_options, held_parameters=held_parameters, runner=runner, tuner=tuner,
                           began=began,
                           source="--mocap %s" % mocap_dir)


def build_from_plan(clips, entries, budget=DEFAULT_BUDGET, seed=1, threads=2, consistency=DEFAULT_CONSISTENCY,
                    max_cycles_per_clip=DEFAULT_MAX_CYCLES_PER_CLIP, max_mpjpe_m=DEFAULT_MAX_MPJPE_M, say=None,
                    frames_per_cycle=60, neighbour_pass=DEFAULT_NEIGHBOUR_PASS, warm_options=None,
                    held_parameters=HELD_PARAMETERS, runner=None, tuner=None, began=None, source="the clips"):
    """Steps 3 to 5 of the build on planned cycles (plan_cycles's clips and entries, whose entries get
    their decisions); returns what build_default returns."""
    warm_options = dict(WARM_OPTIONS if warm_options is None else warm_options)
    held = held_values(tuple(held_parameters))
    if consistency not in CONSISTENCY_MODES:
        raise ValueError("consistency must be one of %s, not %r" % (", ".join(CONSISTENCY_MODES), consistency))
    say = say or (lambda text: None)
    runner = runner or SerialRunner()
    tuner = tuner or Tuner()
    began = time.time() if began is None else began
    clip_texts = {c["clip"]: ClipText.from_file(c["path"]) for c in clips}
    candidates = [e for e in entries if e["decision"] == "candidate"]
    stats = {"clips": len(clips), "cycles": len(entries),
             "screened_out": sum(e["decision"] == "dropped" for e in entries),
             "capped": sum(e["decision"] == "not tuned" for e in entries), "tuned": 0, "kept": 0, "poor_fit": 0,
             "neighbour_pass": bool(neighbour_pass), "warm_options": warm_options, "budget": budget, "seed": seed,
             "threads": threads, "consistency": consistency, "max_mpjpe_m": max_mpjpe_m,
             "max_cycles_per_clip": max_cycles_per_clip, "held": held, "reference": None}
    if not candidates:
        raise ValueError("%s: no usable gait cycle in %d clip(s) (see the reasons in the log)"
                         % (source, len(clips)))
    reference = choose_reference(candidates)
    docs, kept = {}, set()

    def on_doc(entry, doc):
        is_reference = entry is reference
        if is_reference:
            stats["reference"] = "%s cycle %d (frames %d-%d)" % (entry["clip"], entry["cycle"],
                                                                entry["start_frame"], entry["end_frame"])
        stats["tuned"] += 1
        entry["start"] = doc["fit"]["start"] + (" (reference)" if is_reference else "")
        docs[id(entry)] = doc
        if _judge(entry, doc, max_mpjpe_m, stats):
            kept.add(id(entry))
        say("%-40s cycle %2d  MPJPE %5.2f cm  %5.1f s  %s%s" % (
            entry["clip"], entry["cycle"], 100 * entry["mpjpe_m"], entry["seconds"], entry["decision"],
            (": " + entry["reason"]) if entry["reason"] else ""))

    # The reference first (with consistency "reference" every other cycle starts from it), then the rest.
    reference_budget = budget * REFERENCE_BUDGET_FACTOR if consistency == "reference" else budget
    _run(runner, tuner, [_job(reference, clip_texts, None, reference_budget, seed, threads, None, held,
                              frames_per_cycle, "defaults")], on_doc)
    warm = consistency == "reference"
    reference_start = _vector(_parameter_names(), docs[id(reference)]) if warm else None
    others = [e for e in candidates if e is not reference]
    _run(runner, tuner, [_job(e, clip_texts, reference_start, budget, seed, threads, warm_options if warm else None,
                              held, frames_per_cycle, "reference" if warm else "defaults") for e in others], on_doc)
    # Candidates' order (clip by clip), not the order the cycles finished in.
    samples = [(e, docs[id(e)]) for e in [reference] + others if id(e) in kept]
    if not samples:
        raise ValueError("%s: every tuned cycle was dropped (see the log)" % source)
    if neighbour_pass and len(samples) > 1:
        samples = _neighbour_pass(samples, runner, tuner, clip_texts, budget, seed, threads, max_mpjpe_m, warm_options,
                                  held, frames_per_cycle, say)
    # Ids follow the clips' sorted order and the cycles' order within a clip, not the tuning order.
    clip_rank = {c["clip"]: i for i, c in enumerate(clips)}
    samples.sort(key=lambda s: (clip_rank[s[0]["clip"]], s[0]["cycle"]))
    lib_samples = []
    for sid, (entry, doc) in enumerate(samples):
        entry["sample_id"] = sid
        lib_samples.append(lf.sample_from_params(doc, sid))
    stats["kept"] = len(lib_samples)
    stats["seconds"] = time.time() - began
    return {"doc": lf.build_library(lib_samples), "entries": entries, "stats": stats}


def format_log(outcome, command=None):
    """The text of the build log: settings, totals, then one line per cycle."""
    from ..cli.common import format_table

    s = outcome["stats"]
    lines = ["walktune library build-default log"]
    if command:
        lines.append("command: %s" % command)
    lines.append("settings: budget %d evaluations per cycle (reference x%d), seed %d, %d chains, "
                 "consistency %s%s (warm starts %s), at most %d cycles per clip, poor fit above %.1f cm MPJPE, "
                 "held at their defaults: %s"
                 % (s["budget"], REFERENCE_BUDGET_FACTOR if s["consistency"] == "reference" else 1,
                    s["seed"], CHAINS, s["consistency"], " + neighbour pass" if s["neighbour_pass"] else "",
                    ", ".join("%s %g" % kv for kv in sorted(s["warm_options"].items())),
                    s["max_cycles_per_clip"], 100 * s["max_mpjpe_m"],
                    ", ".join("%s %g" % kv for kv in sorted(s["held"].items())) or "none"))
    lines.append("reference cycle: %s" % s["reference"])
    lines.append("clips %d, cycles %d: %d dropped by the screen, %d not tuned (cap), %d tuned, %d dropped "
                 "for a poor fit, %d kept as samples; %.0f s (%s threads)"
                 % (s["clips"], s["cycles"], s["screened_out"], s["capped"], s["tuned"], s["poor_fit"],
                    s["kept"], s["seconds"], "each worker's" if s["threads"] is None else s["threads"]))
    lines.append("")
    rows = []
    for e in outcome["entries"]:
        rows.append([e["clip"], e["cycle"], e["foot"], "%d-%d" % (e["start_frame"], e["end_frame"]),
                     "-" if e["step_length_m"] is None else "%.3f" % e["step_length_m"],
                     "-" if e["step_height_m"] is None else "%.3f" % e["step_height_m"],
                     "-" if e["max_rise_m"] is None else "%.2f" % e["max_rise_m"],
                     "-" if e["turn_deg"] is None else "%.0f" % e["turn_deg"],
                     "%.2f" % (100 * e["mpjpe_m"]) if "mpjpe_m" in e else "-",
                     e.get("sample_id", "-"), e["decision"], e["reason"]])
    lines.append(format_table(["clip", "cycle", "foot", "frames", "step m", "lift m", "rise m", "turn deg",
                               "MPJPE cm", "sample", "decision", "reason"], rows,
                              align=["<", ">", "<", ">", ">", ">", ">", ">", ">", ">", "<", "<"]))
    return "\n".join(lines) + "\n"
