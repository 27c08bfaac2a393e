"""Leave-one-out validation of a gait library (``walktune library validate``).

``validate_folds`` (``--by clip``, ``--by subject``, the figure to quote): whole clips, or every clip of
one CMU subject, are left out; the library of the remaining clips is rebuilt from scratch with the
library's build-default settings (its warm-start reference chosen again), each left-out cycle is
answered at the step length and height its gait analysis measured, and the MPJPE on the cycle of the
answer, of the fold library's mean set and of its nearest sample is compared with the cycle's own
tuned set. See docs/library.md.

``validate`` (``--by sample``, optimistic: the other cycles of the same take and the shared reference
stay in, and the query uses the sample's tuned site): each sample is held out, the library of the
other samples is queried at its site, and the answer is compared with the held-out sample:

- parameter error: |interpolated - own| / (upper - lower) per dependent parameter (the parameter's
  range in the native table), averaged over the dependent parameters; the independent step length
  and step height are the query itself and are left out of the mean;
- motion error, when the sample's clip is found: the MPJPE of the interpolated set on the sample's
  own MoCap cycle, next to the MPJPE of the sample's own tuned set on that cycle (the tuner's fit,
  re-measured with the same objective).

Its summary holds the medians and median(LOO MPJPE) / median(own MPJPE).
"""

import math
import os
import re
import statistics
import time

from ..io import library_file as lf
from .clip_cache import ClipCache


def _median(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return statistics.median(values) if values else None


def parameter_ranges(names):
    """(lower, upper) per name from the native parameter table."""
    from ..io.params_file import parameter_table

    rows = {row["name"]: row for row in parameter_table()}
    missing = [n for n in names if n not in rows]
    if missing:
        raise ValueError("parameter(s) %s of the library are not in the native parameter table"
                         % ", ".join(missing[:5]))
    return [(float(rows[n]["lower"]), float(rows[n]["upper"])) for n in names]


def _held_out_library(library, keep):
    """A GaitLibrary of the samples ``keep`` with the same merge and axis settings (not re-validated:
    it is a subset of a validated library)."""
    doc = {
        "parameter_names": library.parameter_names,
        "samples": keep,
        "merge_distance": library.doc.get("merge_distance", lf.DEFAULT_MERGE_DISTANCE),
        "min_axis_scale": library.doc.get("min_axis_scale", lf.DEFAULT_MIN_AXIS_SCALE),
    }
    return lf.GaitLibrary(doc, library.source)


def _mpjpe(objective, names, params):
    import numpy as np

    x = np.array([params[n] for n in objective.parameter_names], dtype=float)
    objective(x)
    return float(objective.report()["mpjpe_m"])


def validate(library, method="barycentric", clips=None):
    """Leave-one-out over every sample; returns {"samples": [row...], "summary": {...}}.

    ``clips`` is a ClipCache (None: no motion error). Each row has the sample id, clip, cycle frames,
    site, the blend used (ids, weights, flags, hull distance), the parameter errors and the MPJPEs.
    """
    names = library.parameter_names
    ranges = parameter_ranges(names)
    dependent = [k for k, n in enumerate(names) if n not in lf.INDEPENDENT_PARAMETERS]
    rows = []
    samples = library.samples
    for i, sample in enumerate(samples):
        prov = sample["provenance"]
        coords = sample["coordinates"]
        row = {
            "id": int(sample["id"]),
            "clip": prov["clip"],
            "cycle": [int(prov["cycle_start_frame"]), int(prov["cycle_end_frame"])],
            "site_rel": [float(coords["step_length_rel"]), float(coords["step_height_rel"])],
            "fit_mpjpe_m": sample["fit"].get("mpjpe_m"),
        }
        others = samples[:i] + samples[i + 1:]
        if not others:
            row["skipped"] = "no other sample to interpolate from"
            rows.append(row)
            continue
        answer = _held_out_library(library, others).query(row["site_rel"][0], row["site_rel"][1], method)
        row["blend"] = {"sample_ids": [int(s) for s in answer["sample_ids"]],
                        "weights": [float(w) for w in answer["weights"]],
                        "flags": list(answer["flags"]),
                        "hull_distance_rel": float(answer["hull_distance"])}
        row["outside_hull"] = bool(answer["outside_hull"])
        errors = []
        for k in dependent:
            lower, upper = ranges[k]
            span = upper - lower
            errors.append(abs(answer["parameters"][names[k]] - sample["parameters"][names[k]]) / span
                          if span > 0 else 0.0)
        worst = max(range(len(errors)), key=errors.__getitem__) if errors else None
        row["param_error_mean"] = float(sum(errors) / len(errors)) if errors else 0.0
        row["param_error_max"] = float(errors[worst]) if errors else 0.0
        row["param_error_worst"] = names[dependent[worst]] if errors else None
        if clips is not None:
            objective, why = clips.objective(prov["clip"], row["cycle"][0], row["cycle"][1])
            if objective is None:
                row["motion"] = why
            else:
                row["own_mpjpe_m"] = _mpjpe(objective, names, sample["parameters"])
                row["loo_mpjpe_m"] = _mpjpe(objective, names, answer["parameters"])
        rows.append(row)
    return {"method": method, "samples": rows, "summary": summarize(rows)}


def summarize(rows):
    done = [r for r in rows if "skipped" not in r]
    motion = [r for r in done if "loo_mpjpe_m" in r]
    inside = [r for r in motion if not r["outside_hull"]]
    own = _median([r["own_mpjpe_m"] for r in motion])
    loo = _median([r["loo_mpjpe_m"] for r in motion])
    return {
        "samples": len(rows),
        "held_out": len(done),
        "outside_hull": sum(1 for r in done if r["outside_hull"]),
        "with_motion": len(motion),
        "median_param_error": _median([r["param_error_mean"] for r in done]),
        "median_param_error_max": _median([r["param_error_max"] for r in done]),
        "median_own_mpjpe_m": own,
        "median_loo_mpjpe_m": loo,
        "mpjpe_ratio": (loo / own) if (own and loo is not None) else None,
        "inside_hull_median_own_mpjpe_m": _median([r["own_mpjpe_m"] for r in inside]),
        "inside_hull_median_loo_mpjpe_m": _median([r["loo_mpjpe_m"] for r in inside]),
        "missing_clips": sorted({r["clip"] for r in done if "motion" in r}),
    }


def make_clip_cache(mocap_dirs, base_dir, frames_per_cycle=60):
    return ClipCache(mocap_dirs, base_dir=base_dir, frames_per_cycle=frames_per_cycle)


# ---------------------------------------------------------------------------------------------------
# Leave whole clips or whole subjects out, rebuilding the library of each fold from scratch.

FOLD_MODES = ("clip", "subject")
BASELINES = ("library", "mean", "nearest")
_CMU_NAME = re.compile(r"^(?:cmu_)?(\d+)_(\d+)(?:_|\.|$)", re.IGNORECASE)


def subject_of(clip):
    """The CMU subject number of a clip from its file name: ``cmu_07_01_walk.bvh`` and ``07_01.bvh`` are
    subject "07" (the CMU database names a take SUBJECT_TAKE). ValueError naming the clip otherwise."""
    name = os.path.basename(clip)
    m = _CMU_NAME.match(name)
    if not m:
        raise ValueError("clip %s: cannot tell its subject; --by subject needs CMU file names "
                         "SUBJECT_TAKE[_...].bvh, optionally prefixed cmu_ (e.g. cmu_07_01_walk.bvh: subject 07)"
                         % name)
    return m.group(1)


def build_settings(library, budget=None, max_cycles_per_clip=None, max_mpjpe_m=None):
    """The build-default settings a library was built with, from its samples' fit records.

    The budget of the cycles warm-started from the reference (or of every cycle, when none was) and the
    seed are read from the samples; ``budget`` replaces the budget (tests, quick looks). ValueError when
    the samples disagree or were not made by build-default. The per-clip cap and the poor-fit limit
    are not recorded in a library: build-default's defaults unless given.
    """
    from . import default_build as db

    fits = [s["fit"] for s in library.samples]
    starts = {f.get("start") for f in fits}
    if not starts <= {"reference", "defaults"}:
        raise ValueError("%s: the samples' fit.start are %s; a fold rebuild needs a library made by "
                         "`library build-default` (starts 'reference' or 'defaults')"
                         % (library.source, ", ".join(sorted(str(x) for x in starts))))
    consistency = "reference" if "reference" in starts else "none"
    seeds = {f.get("seed") for f in fits}
    if len(seeds) != 1 or not isinstance(next(iter(seeds)), int):
        raise ValueError("%s: the samples were tuned with different seeds (%s); a fold rebuild needs one"
                         % (library.source, ", ".join(sorted(str(x) for x in seeds))))
    if budget is None:
        plain = [f.get("budget") for f in fits if f.get("start") == ("reference" if consistency == "reference"
                                                                     else "defaults")]
        budgets = {b for b in plain if isinstance(b, int)}
        if len(budgets) != 1:
            raise ValueError("%s: cannot tell the build's budget per cycle from the samples (%s); pass --budget"
                             % (library.source, ", ".join(sorted(str(b) for b in budgets)) or "none recorded"))
        budget = budgets.pop()
    return {"budget": int(budget), "seed": int(seeds.pop()), "consistency": consistency,
            "max_cycles_per_clip": db.DEFAULT_MAX_CYCLES_PER_CLIP if max_cycles_per_clip is None
            else int(max_cycles_per_clip),
            "max_mpjpe_m": db.DEFAULT_MAX_MPJPE_M if max_mpjpe_m is None else float(max_mpjpe_m)}


def _fold_groups(clip_names, by):
    groups = {}
    for clip in clip_names:
        groups.setdefault(clip if by == "clip" else subject_of(clip), []).append(clip)
    return sorted(groups.items())


def _nearest_sample(library, rel):
    norm = library.doc["normalization"]
    cx, cy = norm["center"]
    sx, sy = norm["scale"]

    def distance(sample):
        c = sample["coordinates"]
        return math.hypot((c["step_length_rel"] - rel[0]) / sx, (c["step_height_rel"] - rel[1]) / sy)

    return min(library.samples, key=distance)


def _mean_parameters(library):
    names = library.parameter_names
    return {n: sum(s["parameters"][n] for s in library.samples) / len(library.samples) for n in names}


def _fold_build(clips, entries, names, settings, threads, tuner, frames_per_cycle):
    """build_from_plan on the planned cycles of the clips ``names`` (fresh copies of their entries)."""
    import copy

    from . import default_build as db

    keep = set(names)
    fold_clips = [c for c in clips if c["clip"] in keep]
    fold_entries = [copy.deepcopy(e) for e in entries if e["clip"] in keep]
    return db.build_from_plan(fold_clips, fold_entries, budget=settings["budget"], seed=settings["seed"],
                              threads=threads, consistency=settings["consistency"],
                              neighbour_pass=settings.get("neighbour_pass", False),
                              warm_options=settings.get("warm_options"),
                              held_parameters=settings.get("held_parameters", db.HELD_PARAMETERS),
                              max_cycles_per_clip=settings["max_cycles_per_clip"],
                              max_mpjpe_m=settings["max_mpjpe_m"], frames_per_cycle=frames_per_cycle,
                              tuner=tuner, source="fold without %s" % ", ".join(sorted(set(c["clip"] for c in clips)
                                                                                        - keep)))


def validate_folds(library, mocap_dir, by="clip", method="barycentric", budget=None, threads=2,
                   frames_per_cycle=60, score=None, say=None, tuner=None, max_cycles_per_clip=None,
                   max_mpjpe_m=None, settings=None):
    """Leave-one-clip-out (``by="clip"``) or leave-one-subject-out (``by="subject"``) of a library made by
    ``library build-default`` from the clips of ``mocap_dir``.

    The library's clips are planned once (screen, cap); the full library is rebuilt with the library's
    settings (``budget`` replaces its budget; ``max_cycles_per_clip`` and ``max_mpjpe_m`` as the library
    was built with, build-default's defaults when None), and its samples are the cycles scored and their
    own sets.
    For each fold (one clip, or every clip of one subject) the library of the other clips is rebuilt
    from scratch: its warm-start reference is chosen again among the remaining cycles, and every other
    cycle is tuned from it. Each scored cycle of the left-out clips is then answered at its MEASURED
    site (the step length and height the gait analysis measured on the cycle, in leg lengths), and the
    MPJPE on that cycle is measured for the library's answer and two baselines: the fold library's mean
    parameter set, and the set of its sample nearest the measured site (normalised units).

    ``score``: subjects whose left-out cycles are scored (None: all), so settings can be chosen on
    other subjects than the ones reported. ``tuner``: a default_build.Tuner (shared cache).
    ``settings``: build settings to use instead of the library's (benches comparing builds: budget,
    seed, consistency, max_cycles_per_clip, max_mpjpe_m, and optionally neighbour_pass, warm_options and
    held_parameters); the library then only names the clips and is compared with the full rebuild. Returns
    {"by", "method", "settings", "full": {...}, "folds": [...], "cycles": [...], "summary": {...}}.
    """
    from ..native import _native
    from . import default_build as db

    if by not in FOLD_MODES:
        raise ValueError("by must be one of %s, not %r" % (", ".join(FOLD_MODES), by))
    say = say or (lambda text: None)
    tuner = tuner or db.Tuner()
    if settings is None:
        settings = build_settings(library, budget, max_cycles_per_clip, max_mpjpe_m)
    clip_names = sorted({s["provenance"]["clip"] for s in library.samples})
    if score is not None:
        # Every clip must have a subject to be scored or not, and every subject asked for must exist.
        score = {str(x) for x in score}
        subjects = {subject_of(clip) for clip in clip_names}
        unknown = sorted(score - subjects)
        if unknown:
            raise ValueError("--score-subjects: no clip of subject(s) %s in %s (its subjects: %s)"
                             % (", ".join(unknown), library.source, ", ".join(sorted(subjects))))
    paths = db.select_clips(mocap_dir, [os.path.basename(c) for c in clip_names])
    clips, entries = db.plan_cycles(paths, settings["max_cycles_per_clip"])
    names = [c["clip"] for c in clips]
    began, run_tuned0, run_reused0 = time.time(), tuner.tuned, tuner.reused
    full = _fold_build(clips, entries, names, settings, threads, tuner, frames_per_cycle)
    full_lib = lf.validate_library(full["doc"], "<full rebuild>")
    say("full rebuild: %d samples, reference %s, %.0f s (%d tuned, %d from the cache)"
        % (len(full_lib.samples), full["stats"]["reference"], time.time() - began, tuner.tuned - run_tuned0,
           tuner.reused - run_reused0))
    reproduced = _compare_with(library, full_lib)
    kept = {(e["clip"], e["start_frame"], e["end_frame"]): e for e in full["entries"] if e["decision"] == "kept"}
    own = {(s["provenance"]["clip"], s["provenance"]["cycle_start_frame"], s["provenance"]["cycle_end_frame"]): s
           for s in full_lib.samples}
    objectives = {}
    fits = {c["clip"]: c["fit"] for c in clips}
    groups = [(g, members) for g, members in _fold_groups(names, by)
              if any(k[0] in members for k in own)
              and (score is None or subject_of(members[0]) in score)]
    folds, cycles = [], []
    for n, (group, members) in enumerate(groups, 1):
        started, tuned0, reused0 = time.time(), tuner.tuned, tuner.reused
        rest = [c for c in names if c not in members]
        fold = {"left_out": group, "clips": members, "fold": n}
        say("fold %d/%d without %s: rebuilding from %d clips..." % (n, len(groups), group, len(rest)))
        if not rest:
            fold["skipped"] = "no other clip to build a library from"
            folds.append(fold)
            continue
        try:
            built = _fold_build(clips, entries, rest, settings, threads, tuner, frames_per_cycle)
        except ValueError as exc:
            fold["skipped"] = str(exc)
            folds.append(fold)
            say("fold %d/%d without %s: skipped: %s" % (n, len(groups), group, exc))
            continue
        fold_lib = lf.validate_library(built["doc"], "<fold without %s>" % group)
        mean = _mean_parameters(fold_lib)
        fold.update({"samples": len(fold_lib.samples), "reference": built["stats"]["reference"],
                     "cycles_tuned": built["stats"]["tuned"], "tuned": tuner.tuned - tuned0,
                     "reused": tuner.reused - reused0})
        rows = []
        for key in sorted(k for k in own if k[0] in members):
            entry, sample = kept[key], own[key]
            if key not in objectives:
                objectives[key] = _native.make_cycle_objective(fits[key[0]], entry["fit_cycle"],
                                                               frames_per_cycle=frames_per_cycle)
            objective = objectives[key]
            leg = entry["leg_length_m"]
            rel = (entry["step_length_m"] / leg, entry["step_height_m"] / leg)
            answer = fold_lib.query(rel[0], rel[1], method)
            nearest = _nearest_sample(fold_lib, rel)
            row = {"clip": key[0], "cycle": [key[1], key[2]], "subject": _subject_or_none(key[0]),
                   "fold": n, "measured_site_m": [entry["step_length_m"], entry["step_height_m"]],
                   "tuned_site_m": [sample["coordinates"]["step_length_rel"] * leg,
                                    sample["coordinates"]["step_height_rel"] * leg],
                   "outside_hull": bool(answer["outside_hull"]), "flags": list(answer["flags"]),
                   "blend_clips": sorted({fold_lib.sample_by_id(int(i))["provenance"]["clip"]
                                          for i in answer["sample_ids"]}),
                   "nearest_clip": nearest["provenance"]["clip"],
                   "own_mpjpe_m": _mpjpe(objective, None, sample["parameters"]),
                   "library_mpjpe_m": _mpjpe(objective, None, answer["parameters"]),
                   "mean_mpjpe_m": _mpjpe(objective, None, mean),
                   "nearest_mpjpe_m": _mpjpe(objective, None, nearest["parameters"])}
            for b in BASELINES:
                row[b + "_ratio"] = row[b + "_mpjpe_m"] / row["own_mpjpe_m"] if row["own_mpjpe_m"] > 0 else None
            rows.append(row)
        fold["cycles"] = len(rows)
        fold["seconds"] = time.time() - started
        for b in BASELINES:
            fold["median_%s_ratio" % b] = _median([r[b + "_ratio"] for r in rows])
        folds.append(fold)
        cycles.extend(rows)
        say("fold %d/%d without %s: %d samples, reference %s; %d cycles scored, median ratio library %.2f, "
            "mean set %.2f, nearest sample %.2f; %d tuned, %d from the cache, %.0f s"
            % (n, len(groups), group, fold["samples"], fold["reference"], len(rows),
               _or_nan(fold["median_library_ratio"]), _or_nan(fold["median_mean_ratio"]),
               _or_nan(fold["median_nearest_ratio"]), fold["tuned"], fold["reused"], fold["seconds"]))
    summary = {"folds": len(folds), "folds_skipped": sum(1 for f in folds if "skipped" in f),
               "cycles": len(cycles), "outside_hull": sum(1 for r in cycles if r["outside_hull"]),
               "median_own_mpjpe_m": _median([r["own_mpjpe_m"] for r in cycles]),
               "median_abs_site_difference_m": _median([abs(r["measured_site_m"][0] - r["tuned_site_m"][0])
                                                        for r in cycles]),
               "tuned": tuner.tuned - run_tuned0, "reused": tuner.reused - run_reused0,
               "seconds": time.time() - began}
    for b in BASELINES:
        summary["median_%s_mpjpe_m" % b] = _median([r[b + "_mpjpe_m"] for r in cycles])
        summary["median_%s_ratio" % b] = _median([r[b + "_ratio"] for r in cycles])
    return {"by": by, "method": method, "settings": settings, "score_subjects": sorted(score) if score else None,
            "full": {"samples": len(full_lib.samples), "reference": full["stats"]["reference"],
                     "reproduces_library": reproduced},
            "folds": folds, "cycles": cycles, "summary": summary}


def _subject_or_none(clip):
    try:
        return subject_of(clip)
    except ValueError:
        return None


def _or_nan(v):
    return float("nan") if v is None else v


def _compare_with(library, rebuilt):
    """Whether the rebuild has the library's samples (same cycles) and how far their values are apart."""
    def key(s):
        p = s["provenance"]
        return (os.path.basename(p["clip"]), p["cycle_start_frame"], p["cycle_end_frame"])

    mine = {key(s): s for s in library.samples}
    theirs = {key(s): s for s in rebuilt.samples}
    common = sorted(set(mine) & set(theirs))
    worst = 0.0
    for k in common:
        a, b = mine[k]["parameters"], theirs[k]["parameters"]
        worst = max([worst] + [abs(a[n] - b[n]) for n in a if n in b])
    return {"same_cycles": set(mine) == set(theirs), "library_only": len(set(mine) - set(theirs)),
            "rebuild_only": len(set(theirs) - set(mine)), "max_parameter_difference": worst}
