"""Where cycle tasks run: in this process one after another, or on a Dask cluster one task per cycle.

Both runners hand every finished cycle to ``on_result(job, result)`` in this (the client's) process,
which writes it: workers never write output files, so a worker killed mid-write cannot leave a partial
one, and they need no file system shared with the client. Results arrive in the order cycles finish.

Faults are Dask's: each task is kept on the scheduler with its inputs (the clip text travels as a task
of its own, not as scattered data), so when a worker dies the scheduler runs its tasks again on another
worker, recomputing the clip task too if its result lived on the dead worker. A task that takes down
``distributed.scheduler.allowed-failures`` workers (3) in a row is reported as an error.

Ctrl-C: the serial runner stops the running cycle (the annealer notices it) and reports it
interrupted; the Dask runner cancels what has not finished (a cycle already running on a remote worker
completes there and is discarded) and returns. Either way what finished has been handed over.
"""

import contextlib
import logging
import re
import signal
import uuid
import warnings

from .cycle_task import run_cycle_task

__all__ = ["Job", "SerialRunner", "DaskRunner", "check_runner_options", "open_runner", "DASK_MISSING"]

DASK_MISSING = ("Dask is not installed (Debian: apt-get install python3-distributed; or pip install "
                "distributed)")
# How long the client waits for a scheduler that does not answer before saying so.
CONNECT_TIMEOUT_S = 10


class Job:
    """One cycle to run: its ClipText, its task (cycle_task.make_task) and a label for messages."""

    __slots__ = ("clip", "task", "label", "extra")

    def __init__(self, clip, task, label, extra=None):
        self.clip = clip
        self.task = task
        self.label = label
        self.extra = extra


class SerialRunner:
    """Runs the cycles in this process, in order (what `tune` does without --scheduler/--workers)."""

    description = "this process"

    def run(self, jobs, on_result, on_progress=None):
        """Runs ``jobs``; True when Ctrl-C stopped the run (the interrupted cycle's result is still
        handed over, marked "interrupted", for the caller to keep or drop)."""
        for job in jobs:
            progress = None if on_progress is None else (lambda p, job=job: on_progress(job, p))
            result = run_cycle_task(job.clip, job.task, progress=progress)
            on_result(job, result)
            if result["interrupted"]:
                return True
        return False

    def close(self):
        pass


def _clip_of(clip):
    # The clip as a task result: the scheduler keeps this task, so it can be recomputed after a worker
    # holding its result dies (scattered data could not be).
    return clip


def _key_part(text):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text)[:60]


class DaskRunner:
    """Runs one task per cycle on a Dask cluster: an existing scheduler (``scheduler`` address) or a
    local cluster of ``workers`` processes on 127.0.0.1 started and stopped with this runner."""

    def __init__(self, scheduler=None, workers=None):
        try:
            import distributed
        except ImportError:
            raise _cli_error(DASK_MISSING) from None
        self._cluster = None
        # Dask suggests scattering task arguments above 1 MB (a long take's compressed text is), but
        # scattered data dies with its worker, while a task argument stays on the scheduler and lets
        # the clip be recomputed: the clip is sent once per clip, on purpose.
        warnings.filterwarnings("ignore", message="Large object of size .* detected in task graph")
        if scheduler is not None:
            self.description = "the Dask scheduler at %s" % scheduler
            try:
                self.client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
            except (OSError, TimeoutError, ValueError) as exc:
                raise _cli_error("--scheduler %s: cannot reach a Dask scheduler (%s)"
                                 % (scheduler, str(exc).splitlines()[0] if str(exc) else type(exc).__name__)) from None
        else:
            self.description = "a local Dask cluster of %d worker processes" % workers
            # The workers ignore Ctrl-C (a disposition inherited by the processes they are spawned as),
            # so the terminal's SIGINT reaches only this process, which cancels and stops them in order.
            restore = _ignore_sigint()
            try:
                self._cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                         host="127.0.0.1", dashboard_address=None,
                                                         silence_logs=logging.ERROR)
            finally:
                restore()
            self.client = distributed.Client(self._cluster, set_as_default=False)

    def run(self, jobs, on_result, on_progress=None):
        """Submits every job and hands results over as they finish; True when Ctrl-C stopped the run."""
        from distributed import as_completed

        try:
            from distributed.scheduler import KilledWorker
        except ImportError:
            from distributed import KilledWorker

        token = uuid.uuid4().hex[:10]
        clips = {}
        futures = {}
        for i, job in enumerate(jobs):
            clip_future = clips.get(job.clip.digest)
            if clip_future is None:
                clip_future = self.client.submit(_clip_of, job.clip, key="walktune-clip-%s-%s-%s" % (
                    _key_part(job.clip.name), job.clip.digest[:12], token))
                clips[job.clip.digest] = clip_future
            key = "walktune-cycle-%d-%s-%s" % (i, _key_part(job.label), token)
            futures[self.client.submit(run_cycle_task, clip_future, job.task, key=key)] = job
        pending = set(futures)
        try:
            for future in as_completed(list(futures), loop=self.client.loop):
                job = futures[future]
                try:
                    result = future.result()
                except KilledWorker:
                    raise _cli_error("%s: every worker that ran it died (the scheduler gave up after "
                                     "distributed.scheduler.allowed-failures attempts)" % job.label) from None
                pending.discard(future)
                future.release()
                on_result(job, result)
        except KeyboardInterrupt:
            self.client.cancel(list(pending) + list(clips.values()))
            return True
        except BaseException:
            self.client.cancel(list(pending) + list(clips.values()))
            raise
        return False

    def close(self):
        with contextlib.suppress(Exception):
            self.client.close()
        if self._cluster is not None:
            with contextlib.suppress(Exception):
                self._cluster.close()


def _ignore_sigint():
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # Not the main thread: nothing to change.
        return lambda: None
    return lambda: signal.signal(signal.SIGINT, previous)


def _cli_error(message):
    from ..cli.common import CliError

    return CliError(message)


def check_runner_options(scheduler=None, workers=None):
    """CliError for --scheduler / --workers values that cannot work, before any work is done."""
    if scheduler is not None and workers is not None:
        raise _cli_error("--scheduler and --workers exclude each other (--workers starts a local cluster)")
    if workers is not None and workers < 1:
        raise _cli_error("--workers: %d must be at least 1" % workers)
    if scheduler is not None and not scheduler.strip():
        raise _cli_error("--scheduler: the address is empty (e.g. tcp://HOST:8786)")


@contextlib.contextmanager
def open_runner(scheduler=None, workers=None):
    """The runner for the --scheduler / --workers options (neither: serial), closed on exit."""
    check_runner_options(scheduler, workers)
    runner = SerialRunner() if scheduler is None and workers is None else DaskRunner(scheduler, workers)
    try:
        yield runner
    finally:
        runner.close()
