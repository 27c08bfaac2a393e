"""Small generated parameter sets for the library tests (no tuner needed); helpers only, no tests.

Parameter names and bounds come from the native table (``_native.param_table``). Each value is an
affine function of the sample's site in leg lengths, so any interpolation inside the hull must
reproduce it exactly.
"""

import json
import os


def parameter_table():
    """(name, lower, upper) per parameter of the native table."""
    from walktune.native import _native

    return [(row["name"], row["lower"], row["upper"]) for row in _native.param_table()]


def parameter_names():
    return [row[0] for row in parameter_table()]


def affine_value(k, x_rel, y_rel):
    """Parameter k of a sample at (x_rel, y_rel) leg lengths: affine in the site and, for sites of
    walks (x in 0.5..1, y in 0.05..0.2), inside the parameter's bounds."""
    _, lower, upper = parameter_table()[k]
    fraction = 0.25 + 0.2 * x_rel + (0.5 if k % 2 else -0.5) * y_rel + 0.001 * (k % 7)
    return lower + (upper - lower) * fraction


def params_doc(names, step_length_m, step_height_m, leg_length_m, clip="clip_a", start=10, end=130):
    x, y = step_length_m / leg_length_m, step_height_m / leg_length_m
    values = {n: affine_value(k, x, y) for k, n in enumerate(names)}
    values["step_length"] = x
    values["step_height"] = y
    return {
        "format": "walktune.params",
        "version": 1,
        "parameters": values,
        "coordinates": {"step_length_m": step_length_m, "step_height_m": step_height_m},
        "fit": {"objective": 12.5, "mpjpe_m": 0.021, "max_joint_error_m": 0.05, "evaluations": 20000,
                "seconds": 3.5, "seed": 1, "threads": 2},
        "provenance": {"clip": clip, "cycle_start_frame": start, "cycle_end_frame": end,
                       "leg_length_m": leg_length_m},
    }


# (step length m, step height m, leg length m, clip): two subjects, a few cycles each.
SITES = [
    (0.62, 0.090, 0.85, "cmu_02_01_walk"),
    (0.70, 0.110, 0.85, "cmu_02_01_walk"),
    (0.55, 0.130, 0.85, "cmu_02_02_walk"),
    (0.75, 0.075, 0.90, "cmu_05_01_walk"),
    (0.80, 0.120, 0.90, "cmu_05_01_walk"),
    (0.66, 0.100, 0.90, "cmu_07_01_walk"),
    (0.58, 0.070, 0.90, "cmu_07_01_walk"),
]


def write_params_dir(folder, names=None, sites=SITES):
    names = names or parameter_names()
    os.makedirs(folder, exist_ok=True)
    paths = []
    for i, (length, height, leg, clip) in enumerate(sites):
        path = os.path.join(str(folder), "cycle_%02d.json" % i)
        with open(path, "w") as f:
            json.dump(params_doc(names, length, height, leg, clip, 10 + 100 * i, 130 + 100 * i), f)
        paths.append(path)
    return paths
