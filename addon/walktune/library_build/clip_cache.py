"""Finding a library sample's MoCap clip and preparing each clip and cycle objective once."""

import os


class ClipCache:
    """Resolves ``provenance.clip`` to a file and keeps the prepared ClipFit and cycle objectives.

    A clip is looked up as given (absolute, or relative to the working folder or to ``base_dir``, the
    library file's folder), then by its file name in each of ``mocap_dirs``. A clip that is not found
    is remembered as missing, so a library of 100 samples from an absent clip costs one lookup.
    """

    def __init__(self, mocap_dirs=(), base_dir=None, frames_per_cycle=60, preset="auto"):
        self.mocap_dirs = [os.fspath(d) for d in mocap_dirs]
        self.base_dir = base_dir
        self.frames_per_cycle = frames_per_cycle
        self.preset = preset
        self._fits = {}
        self._objectives = {}

    def resolve(self, clip):
        candidates = [clip]
        if self.base_dir and not os.path.isabs(clip):
            candidates.append(os.path.join(self.base_dir, clip))
        candidates += [os.path.join(d, os.path.basename(clip)) for d in self.mocap_dirs]
        for path in candidates:
            if os.path.isfile(path):
                return path
        return None

    def fit(self, clip):
        """The ClipFit of a clip named in a provenance, or None when the file is not found."""
        if clip not in self._fits:
            path = self.resolve(clip)
            if path is None:
                self._fits[clip] = None
            else:
                from ..cli.common import load_clip
                from ..native import _native

                self._fits[clip] = _native.prepare_clip_fit(load_clip(path), self.preset)
        return self._fits[clip]

    def objective(self, clip, start_frame, end_frame):
        """The cycle objective of the cycle with these frames, or (None, reason) when unavailable."""
        key = (clip, start_frame, end_frame)
        if key not in self._objectives:
            fit = self.fit(clip)
            if fit is None:
                self._objectives[key] = (None, "clip not found")
            else:
                from ..native import _native

                index = next((i for i, c in enumerate(fit.cycles)
                              if c["start_frame"] == start_frame and c["end_frame"] == end_frame), None)
                if index is None:
                    self._objectives[key] = (None, "the clip's gait analysis has no cycle %d..%d"
                                             % (start_frame, end_frame))
                else:
                    self._objectives[key] = (_native.make_cycle_objective(
                        fit, index, frames_per_cycle=self.frames_per_cycle), None)
        return self._objectives[key]
