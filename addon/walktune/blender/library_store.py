"""The scene's gait library, kept in the .blend as a Text datablock holding the library JSON.

``scene.walktune_library.text`` points at the Text, so the library is saved and reopened with the
file, can be read in the Text Editor, and a pointer (not a name) survives renaming. The document is
a ``walktune.library`` v1 file exactly as walktune.io.library_file writes it, so Save Library writes
the Text's document unchanged and Load Library validates a file before it replaces the Text.
"""

import json

import bpy

from . import tuned_sets

TEXT_NAME = "walktune_library.json"

# Parsed document per Text, re-parsed only when its content changes: panels redraw often.
_cache = {}


def text_of(scene):
    settings = getattr(scene, "walktune_library", None)
    return settings.text if settings is not None else None


def document(scene):
    """The scene library's document (a dict), or None when the scene has none or it is not JSON."""
    text = text_of(scene)
    if text is None:
        return None
    body = text.as_string()
    cached = _cache.get(text.name_full)
    if cached is not None and cached[0] == body:
        return cached[1]
    try:
        doc = json.loads(body)
    except ValueError:
        doc = None
    if not isinstance(doc, dict) or doc.get("format") != "walktune.library":
        doc = None
    _cache[text.name_full] = (body, doc)
    return doc


def validated(scene):
    """The scene library as a validated GaitLibrary; raises FormatError naming the Text and field."""
    from ..io.json_util import FormatError, loads_json
    from ..io.library_file import validate_library

    text = text_of(scene)
    if text is None:
        raise FormatError("", "", "the scene has no gait library; build or load one")
    source = "Text %r" % text.name
    return validate_library(loads_json(text.as_string(), source), source)


def set_document(scene, doc):
    """Stores `doc` in the scene's library Text (created on first use); returns the Text."""
    text = text_of(scene)
    if text is None:
        text = bpy.data.texts.new(TEXT_NAME)
        scene.walktune_library.text = text
    text.from_string(json.dumps(doc, indent=1, sort_keys=False) + "\n")
    return text


def summary(doc):
    """(sample count, (min, max) step length m, (min, max) step height m); ranges None when empty."""
    samples = (doc or {}).get("samples") or []
    if not samples:
        return 0, None, None
    lengths = [s["coordinates"]["step_length_m"] for s in samples]
    heights = [s["coordinates"]["step_height_m"] for s in samples]
    return len(samples), (min(lengths), max(lengths)), (min(heights), max(heights))


def _key(sample):
    # One gait cycle of one clip is one sample: re-adding a re-tuned cycle replaces it.
    prov = sample["provenance"]
    return prov["clip"], int(prov["cycle_start_frame"]), int(prov["cycle_end_frame"])


def samples_of(objects):
    """Library samples (ids unset) from the tuned sets of the armatures among `objects`."""
    from ..io.library_file import sample_from_params

    out = []
    for obj in tuned_sets.armatures_with_sets(objects):
        for entry in tuned_sets.load(obj):
            out.append(sample_from_params(entry["params"], 0))
    return out


def merged(existing, new):
    """`existing` samples with `new` ones added (a new one replaces an existing one of the same cycle),
    renumbered 0..n-1 in that order."""
    by_key = {}
    for sample in list(existing) + list(new):
        by_key[_key(sample)] = sample
    out = []
    for i, sample in enumerate(by_key.values()):
        sample = dict(sample)
        sample["id"] = i
        out.append(sample)
    return out


def build(samples):
    from ..io.library_file import build_library

    return build_library(samples)
