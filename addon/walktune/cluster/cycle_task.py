"""One gait cycle's tune as a self-contained task: what a cluster worker (or the serial loop) runs.

A task refers to its clip by a ClipText - the BVH file's bytes, compressed, with their digest - and
not by a path, so workers need no file system shared with the client. The task itself is a plain dict
of numbers and names (cycle, seed, chain count, budget, start vector, held parameters, annealer
options), so Dask can keep it on the scheduler and run it again on another worker when one dies.

Determinism: the chain count is fixed by the client (never derived from the worker's thread count),
so a cycle tuned on any worker, with any number of threads, gives the parameters of the serial run bit
for bit; only ``fit.seconds`` and ``fit.threads`` tell them apart.

Nothing here imports Dask; the worker only needs walktune and its native module.
"""

import hashlib
import os
import threading
import zlib
from collections import OrderedDict

__all__ = ["ClipText", "make_task", "run_cycle_task", "round_to_digits", "software_id", "worker_threads"]

# Tuner threads on a worker when the task does not say: the CLI's own default cap.
MAX_WORKER_THREADS = 4
# Clips whose prepared fit (roles, FK, gait analysis) a process keeps, so the cycles of one clip that
# land on the same worker analyse it once.
_FIT_CACHE_SIZE = 4


class ClipText:
    """A BVH file's content for a task: ``name`` (the file name, as provenance records it), ``digest``
    (SHA-1 of the bytes) and the bytes themselves, zlib-compressed (a CMU take's text to about
    a third: 3.6 MB to 1.3 MB for the longest)."""

    __slots__ = ("name", "digest", "data")

    def __init__(self, name, raw):
        self.name = name
        self.digest = hashlib.sha1(raw).hexdigest()
        self.data = zlib.compress(raw, 6)

    @classmethod
    def from_file(cls, path):
        with open(path, "rb") as f:
            return cls(os.path.basename(os.fspath(path)), f.read())

    def raw(self):
        return zlib.decompress(self.data)

    def __getstate__(self):
        return (self.name, self.digest, self.data)

    def __setstate__(self, state):
        self.name, self.digest, self.data = state


def make_task(cycle, seed, chains, budget, frames_per_cycle, clip_options=None, preset="auto", threads=None,
              start=None, held=None, anneal_options=None, time_limit_seconds=0.0, significant_digits=None):
    """The description of one cycle's tune.

    ``chains`` must be a positive count (the client resolves 0 to what a serial run would use);
    ``threads`` None lets the worker choose (worker_threads); ``start`` None starts from the
    procedure's defaults; ``held`` maps parameter names to the values they are held at;
    ``significant_digits`` rounds the tuned values before their fit is measured.
    """
    if chains < 1:
        raise ValueError("make_task: chains must be fixed (>= 1) so every worker tunes alike, got %r" % chains)
    options = clip_options or {}
    return {
        "software": software_id(),
        "cycle": int(cycle),
        "seed": int(seed),
        "chains": int(chains),
        "budget": int(budget),
        "frames_per_cycle": int(frames_per_cycle),
        "clip_options": {"unit_scale": float(options.get("unit_scale", 0.0)),
                         "axis_forward": options.get("axis_forward", ""),
                         "axis_up": options.get("axis_up", "")},
        "preset": preset,
        "threads": None if threads is None else int(threads),
        "start": None if start is None else [float(v) for v in start],
        "held": dict(held or {}),
        "anneal_options": dict(anneal_options or {}),
        "time_limit_seconds": float(time_limit_seconds),
        "significant_digits": significant_digits,
    }


_software = []


def software_id():
    """walktune's version and a digest of the native parameter table: a worker whose build differs
    from the client's would tune other parameters, so it refuses the task instead."""
    if not _software:
        import json

        from .. import __version__
        from ..native import _native

        table = json.dumps([sorted(row.items()) for row in _native.param_table()], default=str)
        _software.append("walktune %s, parameter table %s" % (__version__, hashlib.sha1(table.encode()).hexdigest()[:12]))
    return _software[0]


def worker_threads():
    """Tuner threads for a task that does not fix them: this machine's cores shared by the tasks the
    Dask worker runs at once (its nthreads), at most MAX_WORKER_THREADS; outside a worker, all cores."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    slots = 1
    try:
        from distributed import get_worker

        slots = max(1, int(get_worker().nthreads))
    except (ImportError, ValueError, AttributeError):
        pass  # Not inside a Dask worker.
    return max(1, min(MAX_WORKER_THREADS, cores // slots))


def round_to_digits(x, digits, lower, upper):
    """``x`` rounded to ``digits`` significant digits, each value kept inside its bounds."""
    import numpy as np

    out = np.empty(len(x))
    for i, (v, lo, hi) in enumerate(zip(x, lower, upper)):
        out[i] = min(max(float("%.*g" % (digits, v)), lo), hi)
    return out


_fit_cache = OrderedDict()
_fit_lock = threading.Lock()


def prepared_fit(clip, clip_options, preset):
    """The clip imported and prepared for fitting, from this process's small cache."""
    from ..cli.common import load_clip_text
    from ..native import _native

    key = (clip.digest, clip.name, tuple(sorted(clip_options.items())), preset)
    with _fit_lock:
        if key in _fit_cache:
            _fit_cache.move_to_end(key)
            return _fit_cache[key]
    imported = load_clip_text(clip.raw(), clip.name, **clip_options)
    fit = _native.prepare_clip_fit(imported, preset)
    with _fit_lock:
        _fit_cache[key] = fit
        while len(_fit_cache) > _FIT_CACHE_SIZE:
            _fit_cache.popitem(last=False)
    return fit


def run_cycle_task(clip, task, progress=None):
    """Tunes the task's cycle of ``clip`` (a ClipText); returns {"doc": walktune.params document,
    "objective_before": f of the start, "stop": the annealer's stop reason, "interrupted": Ctrl-C}.

    ``progress`` receives the annealer's progress dicts (serial runs only; a worker has no terminal).
    """
    import numpy as np

    from ..cli.cmd_tune import param_set_document
    from ..native import _native

    if task["software"] != software_id():
        import socket

        from ..cli.common import CliError

        raise CliError("the worker on %s runs %s, the client %s: install the client's walktune build on every "
                       "worker" % (socket.gethostname(), software_id(), task["software"]))
    fit = prepared_fit(clip, task["clip_options"], task["preset"])
    objective = _native.make_cycle_objective(fit, task["cycle"], frames_per_cycle=task["frames_per_cycle"])
    for name, value in task["held"].items():
        objective.hold(name, value)
    start = objective.state.copy() if task["start"] is None else np.array(task["start"], dtype=float)
    before = objective(start)
    threads = task["threads"] or worker_threads()
    result = _native.anneal(objective, start, seed=task["seed"], threads=threads, chains=task["chains"],
                            max_evaluations=task["budget"], time_limit_seconds=task["time_limit_seconds"],
                            options=task["anneal_options"], progress=progress)
    x = result["best_x"]
    if task["significant_digits"]:
        x = round_to_digits(x, task["significant_digits"], objective.lower, objective.upper)
    doc = param_set_document(objective, x, result, task["seed"], threads, clip.name)
    return {"doc": doc, "objective_before": float(before), "stop": result["stop"],
            "interrupted": bool(result["interrupted"])}
