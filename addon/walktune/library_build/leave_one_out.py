"""Leave-one-out validation of a gait library (``walktune library validate``).

Each sample is held out, the library of the other samples is queried at its site, and the answer is
compared with the held-out sample:

- parameter error: |interpolated - own| / (upper - lower) per dependent parameter (the parameter's
  range in the native table), averaged over the dependent parameters; the independent step length
  and step height are the query itself and are left out of the mean;
- motion error, when the sample's clip is found: the MPJPE of the interpolated set on the sample's
  own MoCap cycle, next to the MPJPE of the sample's own tuned set on that cycle (the tuner's fit,
  re-measured with the same objective).

The summary holds the medians and the acceptance figure median(LOO MPJPE) / median(own MPJPE).
"""

import math
import statistics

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
