"""One tuning run of one gait cycle, on a worker thread: the part of walktune.tune that needs no bpy.

The native annealer releases the GIL while it runs, so a ``threading.Thread`` keeps Blender's UI
responsive; the thread only writes plain attributes under a lock (progress, result, error) and never
touches Blender data. The operator polls them from a window-manager timer and stores the result from
the main thread, which is the only thread allowed to write datablocks.
"""

import os
import threading
import time

# Frames a MoCap cycle is resampled to for the objective (the CLI's default, see cli/cmd_tune.py).
FRAMES_PER_CYCLE = 60


class TuneFailed(Exception):
    """The cycle cannot be tuned (missing clip file, no gait cycles, ...); the message is one line."""


def _native():
    try:
        from ..native import _native
    except ImportError as exc:
        raise TuneFailed(str(exc)) from None
    return _native


def load_source_clip(info):
    """Re-reads the BVH an armature was imported from, with the unit scale and axes used then.

    The .blend keeps the analysis but not the motion in the core's form, so tuning and preview read
    the file again; a moved file is the user's to fix, so the message says which path was expected.
    """
    native = _native()
    path = info.get("source") or ""
    if not path or not os.path.isfile(path):
        raise TuneFailed("the clip %r this armature was imported from is not at %s any more; re-import it"
                         % (info.get("name", "?"), path or "(no path stored)"))
    try:
        raw = native.read_bvh(path)
        return native.import_clip(raw, unit_scale=float(info.get("unit_scale", 0.0)),
                                  axis_forward=info.get("axis_forward", "-Z"), axis_up=info.get("axis_up", "Y"))
    except native.Error as exc:
        raise TuneFailed(str(exc)) from None


class TuneJob:
    """Tunes one cycle of a clip; ``start()`` runs it on a thread, ``run()`` on the caller's thread.

    Progress (evaluations, budget, best objective, best MPJPE, seconds) is readable at any time from
    ``snapshot()``; ``cancel()`` stops the annealer, which still returns the best set found so far.
    """

    def __init__(self, clip, cycle, budget, seed, threads, clip_name, frames_per_cycle=FRAMES_PER_CYCLE):
        native = _native()
        if budget < 1:
            raise TuneFailed("the budget must be at least one evaluation, got %d" % budget)
        if threads < 1:
            raise TuneFailed("threads must be at least 1, got %d" % threads)
        if seed < 0:
            raise TuneFailed("the seed must not be negative, got %d" % seed)
        try:
            self.fit = native.prepare_clip_fit(clip)
        except native.Error as exc:
            raise TuneFailed(str(exc)) from None
        count = len(self.fit.cycles)
        if count == 0:
            raise TuneFailed("%s has no complete gait cycle to tune" % clip_name)
        if cycle < 0:
            cycle = native.default_cycle(self.fit)
        if cycle >= count:
            raise TuneFailed("%s has %d gait cycles (0..%d), there is no cycle %d"
                             % (clip_name, count, count - 1, cycle))
        self.cycle = cycle
        self.budget = int(budget)
        self.seed = int(seed)
        self.threads = int(threads)
        self.clip_name = clip_name
        self.objective = native.make_cycle_objective(self.fit, cycle, frames_per_cycle=frames_per_cycle)
        self.start_x = self.objective.state.copy()
        self.cancel_flag = native.CancelFlag()
        self._lock = threading.Lock()
        self._progress = {"evaluations": 0, "budget": self.budget, "best_f": float("nan"),
                          "best_mpjpe_m": float("nan"), "seconds": 0.0}
        self._listeners = []
        self.result = None
        self.document = None
        self.error = None
        self.started_at = None
        self._thread = None

    def add_listener(self, callback):
        """Calls ``callback(progress dict)`` on each progress report, on the annealer's thread."""
        self._listeners.append(callback)

    def _on_progress(self, progress):
        with self._lock:
            self._progress = dict(progress)
        for callback in self._listeners:
            callback(dict(progress))

    def snapshot(self):
        with self._lock:
            return dict(self._progress)

    def cancel(self):
        self.cancel_flag.set()

    @property
    def cancelled(self):
        return self.cancel_flag.is_set()

    def run(self):
        """Anneals on this thread; sets ``result`` and ``document``, or ``error`` (never raises)."""
        native = _native()
        self.started_at = time.perf_counter()
        try:
            result = native.anneal(self.objective, self.start_x, seed=self.seed, threads=self.threads,
                                   max_evaluations=self.budget, progress=self._on_progress,
                                   progress_hz=10.0, cancel=self.cancel_flag)
            self.document = self._document(result)
            self.result = result
        except Exception as exc:  # Reported by the operator on the main thread.
            self.error = "%s: %s" % (type(exc).__name__, exc) if not isinstance(exc, TuneFailed) else str(exc)

    def start(self):
        self._thread = threading.Thread(target=self.run, name="walktune-tune", daemon=True)
        self._thread.start()

    def is_alive(self):
        return self._thread is not None and self._thread.is_alive()

    def join(self, timeout=None):
        if self._thread is not None:
            self._thread.join(timeout)

    def _document(self, result):
        from ..cli.cmd_tune import param_set_document

        doc = param_set_document(self.objective, result["best_x"], result, self.seed, self.threads,
                                 self.clip_name)
        report = self.objective.report()
        # Beyond the file format: what the panel shows and the batch prints about this run.
        self.summary = {
            "cycle": self.cycle,
            "stop": result["stop"],
            "worst_joint": report.get("worst_joint", ""),
            "duration_s": float(self.objective.target_info["duration_s"]),
        }
        return doc
