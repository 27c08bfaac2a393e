"""Tuned parameter sets of an armature, stored on the object so they are saved in the .blend.

One JSON string in ``obj["walktune_tuned"]``:
    {"format": "walktune.tuned_sets", "version": 1,
     "sets": [{"cycle": 3, "serial": 1, "stop": "budget", "worst_joint": "LeftToeBase", "duration_s": 1.1,
               "params": {...a walktune.params v1 document...}}, ...]}
one entry per tuned gait cycle (re-tuning a cycle replaces its entry). Each ``params`` document is
validated by walktune.io.params_file when stored and when read back, so a hand-edited property is
reported with the field that is wrong instead of breaking the panel.
"""

import json

PROPERTY = "walktune_tuned"
FORMAT = "walktune.tuned_sets"
VERSION = 1


class TunedSetsError(ValueError):
    """The stored property is not a valid tuned-sets document; the message names the field."""


def load(obj):
    """The stored entries of `obj` (a list, sorted by cycle); [] when none. Raises TunedSetsError."""
    from ..io.params_file import validate_params_document
    from ..io.json_util import FormatError

    text = obj.get(PROPERTY) if obj is not None else None
    if text is None:
        return []
    source = "%s[%r]" % (obj.name, PROPERTY)
    if not isinstance(text, str):
        raise TunedSetsError("%s: expected a JSON string, found %s" % (source, type(text).__name__))
    try:
        doc = json.loads(text)
    except ValueError as exc:
        raise TunedSetsError("%s: not JSON (%s)" % (source, exc)) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise TunedSetsError("%s: format: expected %r" % (source, FORMAT))
    if doc.get("version") != VERSION:
        raise TunedSetsError("%s: version: %r is not supported (expected %d)" % (source, doc.get("version"), VERSION))
    sets = doc.get("sets")
    if not isinstance(sets, list):
        raise TunedSetsError("%s: sets: expected a list" % source)
    out = []
    for i, entry in enumerate(sets):
        field = "sets[%d]" % i
        if not isinstance(entry, dict) or not isinstance(entry.get("cycle"), int) or entry["cycle"] < 0:
            raise TunedSetsError("%s: %s.cycle: expected a cycle index >= 0" % (source, field))
        try:
            params = validate_params_document(entry.get("params"), "%s: %s.params" % (source, field))
        except FormatError as exc:
            raise TunedSetsError(str(exc)) from None
        if "fit" not in params or "provenance" not in params:
            raise TunedSetsError("%s: %s.params: a tuned set needs its fit and provenance" % (source, field))
        clean = dict(entry)
        clean["params"] = params
        out.append(clean)
    return sorted(out, key=lambda e: e["cycle"])


def load_or_empty(obj):
    """Like load() but [] for an invalid property (for drawing; operators use load())."""
    try:
        return load(obj)
    except TunedSetsError:
        return []


def store(obj, entry):
    """Adds or replaces (same cycle) one entry on `obj`; returns the entries now stored."""
    from ..io.params_file import validate_params_document

    entry = dict(entry)
    entry["params"] = validate_params_document(entry["params"], "new tuned set")
    old = load(obj)
    # The serial orders entries by when they were tuned, so "the last tuned set" survives re-tuning.
    entry["serial"] = 1 + max((int(e.get("serial", 0)) for e in old), default=0)
    entries = [e for e in old if e["cycle"] != entry["cycle"]] + [entry]
    entries.sort(key=lambda e: e["cycle"])
    obj[PROPERTY] = json.dumps({"format": FORMAT, "version": VERSION, "sets": entries}, separators=(",", ":"))
    return entries


def find(obj, cycle):
    """The stored entry of `cycle` (the last tuned one when cycle < 0), or None."""
    entries = load(obj)
    if not entries:
        return None
    if cycle < 0:
        return max(entries, key=lambda e: int(e.get("serial", 0)))
    for entry in entries:
        if entry["cycle"] == cycle:
            return entry
    return None


def armatures_with_sets(objects):
    """Armature objects among `objects` that carry tuned sets, by name."""
    return sorted((o for o in objects if o.type == 'ARMATURE' and PROPERTY in o), key=lambda o: o.name)
