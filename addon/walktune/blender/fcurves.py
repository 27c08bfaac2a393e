"""The one place that creates Actions, F-curves and keys; everything is written in bulk.

Keys go in with ``keyframe_points.add(n)`` and ``foreach_set`` over flat arrays: one call per curve
and attribute instead of one Python call per key, which is what makes large clips import quickly.

Blender's Action API changed twice since 3.4, the version this add-on targets first:
- 4.4 introduced slotted (layered) actions: F-curves live in a channelbag of a keyframe strip of a
  layer, for one slot; ``Action.fcurves`` still works there but only as a legacy proxy.
- 5.0 removed ``Action.fcurves``.
So the slotted path is taken whenever the running Blender has it, and the legacy path otherwise.
"""

import bpy
import numpy as np

# Enum values of Keyframe.interpolation, as foreach_set takes integers for enum properties.
_INTERPOLATION_VALUES = {"CONSTANT": 0, "LINEAR": 1, "BEZIER": 2}


def uses_slotted_actions():
    """True when this Blender stores F-curves in slots/layers/channelbags (4.4 and newer)."""
    return bpy.app.version >= (4, 4, 0) and hasattr(bpy.types.Action, "slots")


class ActionWriter:
    """Creates the F-curves of one new Action assigned to one ID (an object).

    Hides where F-curves live (the legacy ``action.fcurves`` or a slot's channelbag) from callers.
    """

    def __init__(self, id_block, action_name):
        self.id_block = id_block
        self.action = bpy.data.actions.new(name=action_name)
        self._groups = {}
        anim = id_block.animation_data or id_block.animation_data_create()
        if uses_slotted_actions():
            self._channelbag = self._ensure_channelbag(anim)
        else:
            anim.action = self.action
            self._channelbag = None

    def _ensure_channelbag(self, anim):
        action = self.action
        slot = action.slots.new(id_type=self.id_block.id_type, name=self.id_block.name)
        anim.action = action
        # Assigning the action may pick a slot automatically; make sure it is ours.
        if getattr(anim, "action_slot", None) != slot:
            anim.action_slot = slot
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

    def _group(self, name):
        group = self._groups.get(name)
        if group is None:
            groups = self._channelbag.groups if self._channelbag is not None else self.action.groups
            group = groups.new(name)
            self._groups[name] = group
        return group

    def _new_fcurve(self, data_path, index, group_name):
        if self._channelbag is None:
            return self.action.fcurves.new(data_path=data_path, index=index, action_group=group_name)
        try:
            # Documented since 4.5: creates the group when it does not exist yet.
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

        Returns the created F-curves, in index order.
        """
        times = np.asarray(times, dtype=np.float32).reshape(-1)
        values = np.asarray(values, dtype=np.float32)
        if values.ndim == 1:
            values = values[:, None]
        key_count = times.shape[0]
        if values.shape[0] != key_count:
            raise ValueError("%s: %d key times but %d key values" % (data_path, key_count, values.shape[0]))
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


def action_fcurves(id_block):
    """The F-curves of an ID's assigned action, for either Action API (empty when none)."""
    anim = id_block.animation_data
    if anim is None or anim.action is None:
        return []
    action = anim.action
    if uses_slotted_actions():
        slot = getattr(anim, "action_slot", None)
        for layer in action.layers:
            for strip in layer.strips:
                bag = strip.channelbag(slot) if slot is not None else None
                if bag is not None:
                    return list(bag.fcurves)
        return []
    return list(action.fcurves)
