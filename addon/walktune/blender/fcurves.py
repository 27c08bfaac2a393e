"""The one place that creates Actions, F-curves and keys; everything is written in bulk.

Keys go in with ``keyframe_points.add(n)`` and ``foreach_set`` over flat arrays: one call per curve
and attribute instead of one Python call per key, which is what makes large clips import quickly.

Blender's Action API changed twice since 3.4, the version this add-on targets first:
- 4.4 introduced slotted (layered) actions: F-curves live in a channelbag of a keyframe strip of a
  layer, for one slot; an ID animated by the action names its slot (``AnimData.action_slot``, and
  ``NlaStrip.action_slot`` for a strip). ``Action.fcurves`` still works there but only as a legacy
  proxy for the first slot.
- 5.0 removed ``Action.fcurves`` and ``Action.groups``.
So the slotted path is taken whenever the running Blender has slots, and the legacy path otherwise;
nothing on the slotted path touches ``Action.fcurves``.
"""

import bpy
import numpy as np

# Enum values of Keyframe.interpolation, as foreach_set takes integers for enum properties.
_INTERPOLATION_VALUES = {"CONSTANT": 0, "LINEAR": 1, "BEZIER": 2}


def uses_slotted_actions():
    """True when this Blender stores F-curves in slots/layers/channelbags (4.4 and newer)."""
    # RNA properties are not Python attributes of the class (hasattr on bpy.types.Action is False
    # for them); its bl_rna lists them.
    return bpy.app.version >= (4, 4, 0) and "slots" in bpy.types.Action.bl_rna.properties


def bone_path_prefix(bone_name):
    """The data-path prefix of a pose bone's channels: ``pose.bones["name"]``."""
    return 'pose.bones["%s"]' % bpy.utils.escape_identifier(bone_name)


def path_is_of_bone(data_path, bone_name):
    """True when `data_path` animates a property of pose bone `bone_name` (or a custom property on it)."""
    prefix = bone_path_prefix(bone_name)
    return data_path.startswith(prefix) and data_path[len(prefix):len(prefix) + 1] in (".", "[")


# --- Slots and channelbags (4.4+) ------------------------------------------------------------------

def find_slot(action, identifier):
    """The slot of `action` with this identifier (e.g. "OBRig"), or None."""
    for slot in action.slots:
        if slot.identifier == identifier:
            return slot
    return None


def ensure_slot(action, id_block, identifier=None):
    """The slot of `action` that animates `id_block`, created when there is none (4.4+ only).

    Looked up in order: the slot with `identifier`; the slot `id_block` is animated through when the
    action is its active action; a slot for its ID type named after it; else a new one.
    """
    if identifier:
        slot = find_slot(action, identifier)
        if slot is not None:
            return slot
    anim = id_block.animation_data
    if anim is not None and anim.action == action and getattr(anim, "action_slot", None) is not None:
        return anim.action_slot
    for slot in action.slots:
        if slot.target_id_type in (id_block.id_type, "UNSPECIFIED") and slot.name_display == id_block.name:
            return slot
    return action.slots.new(id_type=id_block.id_type, name=id_block.name)


def find_channelbag(action, slot):
    """The channelbag holding `slot`'s F-curves in `action`, or None (4.4+ only)."""
    if slot is None:
        return None
    try:
        from bpy_extras import anim_utils

        get = getattr(anim_utils, "action_get_channelbag_for_slot", None)
    except ImportError:
        get = None
    if get is not None:
        return get(action, slot)
    for layer in action.layers:
        for strip in layer.strips:
            bag = strip.channelbag(slot)
            if bag is not None:
                return bag
    return None


def ensure_channelbag(action, slot):
    """The channelbag for `slot`, creating the layer, keyframe strip and channelbag as needed (4.4+)."""
    try:
        from bpy_extras import anim_utils

        ensure = getattr(anim_utils, "action_ensure_channelbag_for_slot", None)
    except ImportError:
        ensure = None
    if ensure is not None:
        return ensure(action, slot)
    layer = action.layers[0] if len(action.layers) else action.layers.new("Layer")
    strip = layer.strips[0] if len(layer.strips) else layer.strips.new(type='KEYFRAME')
    return strip.channelbag(slot, ensure=True)


def assign_action(id_block, action, slot=None):
    """Makes `action` the active action of `id_block` (through `slot` on 4.4+; None unassigns).

    Returns the slot used (None on the legacy path).
    """
    anim = id_block.animation_data or id_block.animation_data_create()
    if action is None:
        anim.action = None
        return None
    if not uses_slotted_actions():
        anim.action = action
        return None
    if slot is None:
        slot = ensure_slot(action, id_block)
    anim.action = action
    # Assigning the action may pick a slot by name on its own; make sure it is the one asked for.
    if getattr(anim, "action_slot", None) != slot:
        anim.action_slot = slot
    return slot


def assign_strip_slot(strip, action, id_block, slot=None):
    """Points an NLA strip at the slot of `action` that animates `id_block` (4.4+; no-op before)."""
    if not uses_slotted_actions() or not hasattr(strip, "action_slot"):
        return
    if slot is None:
        slot = ensure_slot(action, id_block)
    if strip.action_slot != slot:
        strip.action_slot = slot


# --- Reading and removing curves -------------------------------------------------------------------

def _curve_collection(action, slot):
    """The collection F-curves of `slot` are created in and removed from, or None when there is none."""
    if not uses_slotted_actions():
        return action.fcurves
    bag = find_channelbag(action, slot)
    return bag.fcurves if bag is not None else None


def _group_collection(action, slot):
    if not uses_slotted_actions():
        return action.groups
    bag = find_channelbag(action, slot)
    return bag.groups if bag is not None else None


def action_curves(action, slot=None):
    """Every F-curve of `action` for `slot` (the slot is ignored before 4.4)."""
    curves = _curve_collection(action, slot)
    return list(curves) if curves is not None else []


def bone_curves(action, bone_name, slot=None):
    """The F-curves of `action` (for `slot`) that animate pose bone `bone_name`."""
    return [c for c in action_curves(action, slot) if path_is_of_bone(c.data_path, bone_name)]


def remove_curves(action, curves, slot=None):
    """Removes `curves` (F-curves of `action` for `slot`), then the groups they leave empty.

    Returns the number removed.
    """
    collection = _curve_collection(action, slot)
    if collection is None:
        return 0
    touched = set()
    removed = 0
    for curve in list(curves):
        if curve.group is not None:
            touched.add(curve.group.name)
        collection.remove(curve)
        removed += 1
    groups = _group_collection(action, slot)
    if groups is not None:
        for name in touched:
            group = groups.get(name)
            if group is not None and len(group.channels) == 0:
                groups.remove(group)
    return removed


def remove_paths(action, paths, slot=None):
    """Removes the F-curves of `action` whose (data_path, array_index) is in `paths`; returns the count."""
    wanted = set(paths)
    doomed = [c for c in action_curves(action, slot) if (c.data_path, c.array_index) in wanted]
    return remove_curves(action, doomed, slot)


def action_fcurves(id_block):
    """The F-curves of an ID's assigned action, for either Action API (empty when none)."""
    anim = id_block.animation_data
    if anim is None or anim.action is None:
        return []
    if uses_slotted_actions():
        slot = getattr(anim, "action_slot", None)
        return action_curves(anim.action, slot) if slot is not None else []
    return list(anim.action.fcurves)


# --- Writing ---------------------------------------------------------------------------------------

class ActionWriter:
    """Creates F-curves in one Action for one ID (an object) and writes their keys in bulk.

    With `action` None a new Action named `action_name` is created; otherwise curves are added to
    `action`. With `assign` the action becomes the ID's active action. On 4.4+ the curves go into the
    channelbag of the action's slot for the ID (`slot`: given, else found or created, see
    ensure_slot). Hides where F-curves live (the legacy ``action.fcurves`` or a slot's channelbag)
    from callers.
    """

    def __init__(self, id_block, action_name=None, action=None, assign=True, slot=None):
        self.id_block = id_block
        if action is None:
            if not action_name:
                raise ValueError("ActionWriter needs an action or a name for a new one")
            action = bpy.data.actions.new(name=action_name)
        self.action = action
        self._groups = {}
        self.slot = None
        if uses_slotted_actions():
            self.slot = slot if slot is not None else ensure_slot(action, id_block)
            self._channelbag = ensure_channelbag(action, self.slot)
        else:
            self._channelbag = None
        if assign:
            assign_action(id_block, action, self.slot)

    def _group(self, name):
        group = self._groups.get(name)
        if group is None:
            groups = self._channelbag.groups if self._channelbag is not None else self.action.groups
            group = groups.get(name) or groups.new(name)
            self._groups[name] = group
        return group

    def _new_fcurve(self, data_path, index, group_name):
        if self._channelbag is None:
            return self.action.fcurves.new(data_path=data_path, index=index, action_group=group_name)
        try:
            # 5.0 documents group_name here (it creates the group when it does not exist yet);
            # 4.4 and 4.5 take only the path and index, so the group is set on the curve instead.
            return self._channelbag.fcurves.new(data_path, index=index, group_name=group_name)
        except TypeError:
            fcurve = self._channelbag.fcurves.new(data_path, index=index)
            if group_name:
                fcurve.group = self._group(group_name)
            return fcurve

    def add_curves(self, data_path, times, values, group_name="", interpolation="LINEAR",
                   collapse_constant=False):
        """Adds one F-curve per column of `values` (n keys x k components) at frames `times` (n).

        With `collapse_constant`, a column whose values are all equal (as stored, in single
        precision) gets one key at the first time: it evaluates to the same value on every frame.
        `values` with one row is keyed once, at the first time.

        Returns the created F-curves, in index order.
        """
        times = np.asarray(times, dtype=np.float32).reshape(-1)
        values = np.asarray(values, dtype=np.float32)
        if values.ndim == 1:
            values = values[:, None]
        if values.shape[0] == 1 and times.shape[0] > 1:
            times = times[:1]
        key_count = times.shape[0]
        if values.shape[0] != key_count:
            raise ValueError("%s: %d key times but %d key values" % (data_path, key_count, values.shape[0]))
        if interpolation not in _INTERPOLATION_VALUES:
            raise ValueError("%s: unknown interpolation %r (expected one of %s)" % (
                data_path, interpolation, ", ".join(_INTERPOLATION_VALUES)))
        interpolation_value = _INTERPOLATION_VALUES[interpolation]
        modes = np.full(key_count, interpolation_value, dtype=np.int32)
        coords = np.empty(2 * key_count, dtype=np.float32)
        coords[0::2] = times
        curves = []
        for index in range(values.shape[1]):
            fcurve = self._new_fcurve(data_path, index, group_name)
            points = fcurve.keyframe_points
            column = values[:, index]
            if collapse_constant and key_count > 1 and np.all(column == column[0]):
                points.add(1)
                points.foreach_set("co", np.array([times[0], column[0]], dtype=np.float32))
                points.foreach_set("interpolation", modes[:1])
                curves.append(fcurve)
                continue
            points.add(key_count)
            coords[1::2] = column
            points.foreach_set("co", coords)
            points.foreach_set("interpolation", modes)
            # Bezier keys need their handles computed from the new keys (they start at the origin
            # after add()); linear and constant keys evaluate without them, and Blender recomputes
            # handles itself whenever keys are edited, so the pass is skipped for them (the bundled
            # importer skips it too). Keys are written in time order, so nothing needs sorting.
            if interpolation == "BEZIER":
                fcurve.update()
            curves.append(fcurve)
        return curves


def check_channels(channels, frame_count, source="channels"):
    """Validates a channel list: (data_path, component_count, group_name, values (F or 1, n)) entries.

    Returns them with values as float arrays; raises ValueError naming the entry that is wrong.
    """
    checked = []
    seen = set()
    for number, entry in enumerate(channels):
        try:
            data_path, count, group_name, values = entry
        except (TypeError, ValueError):
            raise ValueError("%s[%d]: expected (data_path, component_count, group_name, values)" % (
                source, number)) from None
        if not isinstance(data_path, str) or not data_path:
            raise ValueError("%s[%d]: data_path must be a non-empty string" % (source, number))
        if not isinstance(count, (int, np.integer)) or count < 1:
            raise ValueError("%s[%d] %s: component count must be a positive integer, not %r" % (
                source, number, data_path, count))
        if not isinstance(group_name, str):
            raise ValueError("%s[%d] %s: group name must be a string" % (source, number, data_path))
        values = np.asarray(values, dtype=np.float64)
        if values.ndim == 1 and count == 1:
            values = values[:, None]
        if values.ndim != 2 or values.shape[1] != count or values.shape[0] not in (1, frame_count):
            raise ValueError("%s[%d] %s: values of shape %s, expected (%d, %d) or (1, %d)" % (
                source, number, data_path, values.shape, frame_count, count, count))
        if not np.all(np.isfinite(values)):
            raise ValueError("%s[%d] %s: values are not all finite" % (source, number, data_path))
        for index in range(int(count)):
            if (data_path, index) in seen:
                raise ValueError("%s[%d] %s[%d] is listed twice" % (source, number, data_path, index))
            seen.add((data_path, index))
        checked.append((data_path, int(count), group_name, values))
    return checked


def write_channels(writer, channels, times, interpolation="LINEAR", collapse_constant=True, progress=None):
    """Writes a checked channel list (see check_channels) through `writer` at frames `times`.

    `progress(done, total)` is called after each channel. Returns the created F-curves.
    """
    curves = []
    total = len(channels)
    for done, (data_path, _count, group_name, values) in enumerate(channels, start=1):
        curves.extend(writer.add_curves(data_path, times, values, group_name, interpolation=interpolation,
                                        collapse_constant=collapse_constant))
        if progress is not None:
            progress(done, total)
    return curves
