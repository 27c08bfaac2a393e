"""Which cycles `walktune tune CLIPS_OR_DIRS... -o OUTDIR` tunes, under what names, and which of them a
previous run already finished.

Each tuned cycle goes to ``OUTDIR/<clip file stem>_cycle<K>.json`` (K: the cycle's index in the
clip's gait analysis), so a name depends only on the clip and the cycle. A re-run keeps an existing
file when the parameter-set loader accepts it and it records the same clip, cycle frames, seed and
(without --time-limit) evaluation count as the run would; any other file in its place - truncated,
corrupt, from another clip or other settings - is tuned again and replaced. Settings the file does not
record (--init, --chains, --frames-per-cycle) are not compared: use a fresh folder to change them.
"""

import os

from ..cli.common import CliError

__all__ = ["find_clips", "output_name", "check_existing"]


def find_clips(inputs):
    """The clips of the inputs: files as given, folders' .bvh files sorted; errors name the input."""
    clips = []
    for item in inputs:
        if os.path.isdir(item):
            found = sorted(os.path.join(item, n) for n in os.listdir(item)
                           if n.lower().endswith(".bvh") and os.path.isfile(os.path.join(item, n)))
            if not found:
                raise CliError("%s: the folder holds no .bvh files" % item)
            clips.extend(found)
        elif os.path.isfile(item):
            clips.append(item)
        else:
            raise FileNotFoundError(2, "No such file or directory", item)
    seen = {}
    for path in clips:
        stem = os.path.splitext(os.path.basename(path))[0]
        if stem in seen and os.path.abspath(seen[stem]) != os.path.abspath(path):
            raise CliError("%s and %s: two clips named %s would write the same output files; rename one"
                           % (seen[stem], path, stem))
        seen[stem] = path
    unique = []
    for path in clips:
        if path not in unique:
            unique.append(path)
    return unique


def output_name(clip_name, cycle):
    return "%s_cycle%d.json" % (os.path.splitext(clip_name)[0], cycle)


def check_existing(path, clip_name, start_frame, end_frame, seed, budget=None):
    """(True, "") when ``path`` holds this cycle's finished tune; else (False, why it is redone) - why
    is "" when there is no file."""
    from ..io import params_file
    from ..io.json_util import FormatError

    if not os.path.exists(path):
        return False, ""
    try:
        doc = params_file.read_params(path)
    except (FormatError, OSError, ValueError) as exc:
        return False, "not a valid parameter set (%s)" % str(exc).splitlines()[0]
    prov, fit = doc.get("provenance"), doc.get("fit")
    if prov is None or fit is None:
        return False, "it records no %s" % ("provenance" if prov is None else "fit")
    if prov["clip"] != clip_name:
        return False, "it was tuned on %s" % prov["clip"]
    if (prov["cycle_start_frame"], prov["cycle_end_frame"]) != (start_frame, end_frame):
        return False, "it holds frames %d-%d, not %d-%d" % (prov["cycle_start_frame"], prov["cycle_end_frame"],
                                                            start_frame, end_frame)
    if fit["seed"] != seed:
        return False, "it was tuned with seed %d" % fit["seed"]
    if budget is not None and fit["evaluations"] != budget:
        return False, "it was tuned with %d evaluations, not %d" % (fit["evaluations"], budget)
    return True, ""
