"""fcurves' slotted-action path (Blender 4.4+, and 5.0 without Action.fcurves) against stand-ins of the
documented API: Action.slots/layers, ActionKeyframeStrip.channelbag(slot, ensure=...), channelbag
fcurves/groups, AnimData.action_slot, NlaStrip.action_slot, and the anim_utils channelbag helpers.

The Blender these tests run in (3.4) has only the legacy path, so the slotted branch is exercised on
fakes that implement exactly the documented calls and nothing else (no Action.fcurves, no
Action.groups: touching them fails as it does in 5.0)."""

import numpy as np
import pytest
from bpy_extras import anim_utils

from walktune.blender import fcurves


class FakeKeyframePoints:
    def __init__(self):
        self.co = np.zeros((0, 2), dtype=np.float32)
        self.interpolation = np.zeros(0, dtype=np.int32)

    def add(self, count):
        self.co = np.concatenate([self.co, np.zeros((count, 2), dtype=np.float32)])
        self.interpolation = np.concatenate([self.interpolation, np.zeros(count, dtype=np.int32)])

    def foreach_set(self, attribute, values):
        values = np.asarray(values)
        if attribute == "co":
            self.co[:] = values.reshape(-1, 2)
        elif attribute == "interpolation":
            self.interpolation[:] = values
        else:
            raise AttributeError(attribute)

    def __len__(self):
        return len(self.co)


class FakeFCurve:
    def __init__(self, data_path, index):
        self.data_path, self.array_index, self.group = data_path, index, None
        self.keyframe_points = FakeKeyframePoints()

    def update(self):
        pass


class FakeGroup:
    def __init__(self, bag, name):
        self._bag, self.name = bag, name

    @property
    def channels(self):
        return [c for c in self._bag.fcurves if c.group is self]


class FakeGroups:
    def __init__(self, bag):
        self._bag, self._items = bag, []

    def new(self, name):
        group = FakeGroup(self._bag, name)
        self._items.append(group)
        return group

    def get(self, name):
        return next((g for g in self._items if g.name == name), None)

    def remove(self, group):
        self._items.remove(group)

    def __iter__(self):
        return iter(list(self._items))

    def __len__(self):
        return len(self._items)


class FakeFCurves:
    def __init__(self, bag, takes_group_name):
        self._bag, self._items, self._takes_group_name = bag, [], takes_group_name

    def new(self, data_path, *, index=0, **options):
        # 4.4/4.5: new(data_path, *, index=0); 5.0: new(data_path, *, index=0, group_name='').
        if options and (not self._takes_group_name or set(options) != {"group_name"}):
            raise TypeError("new() got unexpected keyword arguments %s" % sorted(options))
        if any(c.data_path == data_path and c.array_index == index for c in self._items):
            raise RuntimeError("F-Curve '%s[%d]' already exists" % (data_path, index))
        curve = FakeFCurve(data_path, index)
        group_name = options.get("group_name", "")
        if group_name:
            curve.group = self._bag.groups.get(group_name) or self._bag.groups.new(group_name)
        self._items.append(curve)
        return curve

    def remove(self, curve):
        self._items.remove(curve)

    def __iter__(self):
        return iter(list(self._items))

    def __len__(self):
        return len(self._items)


class FakeChannelbag:
    def __init__(self, slot, takes_group_name):
        self.slot = slot
        self.fcurves = FakeFCurves(self, takes_group_name)
        self.groups = FakeGroups(self)


class FakeStrip:
    type = "KEYFRAME"

    def __init__(self, takes_group_name):
        self.bags, self._takes_group_name = [], takes_group_name

    def channelbag(self, slot, *, ensure=False):
        bag = next((b for b in self.bags if b.slot is slot), None)
        if bag is None and ensure:
            bag = FakeChannelbag(slot, self._takes_group_name)
            self.bags.append(bag)
        return bag


class FakeCollection(list):
    def __init__(self, make):
        super().__init__()
        self._make = make

    def new(self, *args, **kwargs):
        item = self._make(*args, **kwargs)
        self.append(item)
        return item


class FakeSlot:
    def __init__(self, id_type, name):
        self.target_id_type, self.name_display, self.identifier = id_type, name, id_type[:2] + name


class FakeLayer:
    def __init__(self, name, takes_group_name):
        self.name = name
        self.strips = FakeCollection(lambda type='KEYFRAME': FakeStrip(takes_group_name))


class FakeAction:
    """A 5.0 Action as documented: slots and layers, no fcurves, no groups."""

    def __init__(self, name="Walk", takes_group_name=True):
        self.name = name
        self.slots = FakeCollection(lambda id_type, name: FakeSlot(id_type, name))
        self.layers = FakeCollection(lambda name: FakeLayer(name, takes_group_name))


class FakeAnimData:
    def __init__(self):
        self.action, self.action_slot = None, None


class FakeID:
    id_type = "OBJECT"

    def __init__(self, name="Rig"):
        self.name, self.animation_data = name, None

    def animation_data_create(self):
        self.animation_data = FakeAnimData()
        return self.animation_data


class FakeNlaStrip:
    def __init__(self, action):
        self.action, self.action_slot = action, None


@pytest.fixture
def slotted(monkeypatch):
    """Takes fcurves' slotted path, with anim_utils without its channelbag helpers (the fallback)."""
    monkeypatch.setattr(fcurves, "uses_slotted_actions", lambda: True)
    monkeypatch.setattr(anim_utils, "action_ensure_channelbag_for_slot", None, raising=False)
    monkeypatch.setattr(anim_utils, "action_get_channelbag_for_slot", None, raising=False)


@pytest.mark.parametrize("takes_group_name", [True, False], ids=["5.0 fcurves.new", "4.4 fcurves.new"])
def test_writer_keys_a_channelbag_of_a_slot_for_the_id_and_assigns_both(slotted, takes_group_name):
    rig, action = FakeID(), FakeAction(takes_group_name=takes_group_name)
    writer = fcurves.ActionWriter(rig, action=action)
    assert [s.identifier for s in action.slots] == ["OBRig"] and writer.slot is action.slots[0]
    assert rig.animation_data.action is action and rig.animation_data.action_slot is writer.slot
    assert len(action.layers) == 1 and len(action.layers[0].strips) == 1

    path = fcurves.bone_path_prefix("thigh.L") + ".rotation_quaternion"
    times = np.array([1.0, 2.0, 3.0])
    values = np.array([[1, 0, 0, 0], [0.9, 0.1, 0, 0], [0.8, 0.2, 0, 0]])
    curves = writer.add_curves(path, times, values, "thigh.L", collapse_constant=True)
    assert [c.array_index for c in curves] == [0, 1, 2, 3]
    np.testing.assert_allclose(curves[0].keyframe_points.co, [[1, 1], [2, 0.9], [3, 0.8]], rtol=1e-6)
    assert len(curves[2].keyframe_points) == 1   # a still component: one key
    assert {c.group.name for c in curves} == {"thigh.L"}
    bag = action.layers[0].strips[0].bags[0]
    assert len(bag.groups) == 1 and len(bag.fcurves) == 4
    assert fcurves.action_fcurves(rig) == curves


def test_writing_into_an_existing_action_reuses_its_slot_and_does_not_assign(slotted):
    rig, action = FakeID(), FakeAction()
    first = fcurves.ActionWriter(rig, action=action)
    first.add_curves('pose.bones["a"].location', [1.0], [[0, 0, 0]], "a")
    other = FakeID("Other")
    second = fcurves.ActionWriter(other, action=action, assign=False)
    assert second.slot is not first.slot and other.animation_data is None
    again = fcurves.ActionWriter(rig, action=action, assign=False, slot=fcurves.find_slot(action, "OBRig"))
    assert again.slot is first.slot
    assert len(action.slots) == 2 and len(action.layers[0].strips[0].bags) == 2


def test_bone_curves_and_removal_stay_in_the_slot_and_drop_empty_groups(slotted):
    rig, action = FakeID(), FakeAction(takes_group_name=False)
    writer = fcurves.ActionWriter(rig, action=action)
    writer.add_curves(fcurves.bone_path_prefix("foot.L") + ".rotation_quaternion", [1.0, 2.0], np.ones((2, 4)), "foot.L")
    writer.add_curves(fcurves.bone_path_prefix("foot.L") + '["IK_FK"]', [1.0], [[1.0]], "foot.L")
    writer.add_curves(fcurves.bone_path_prefix("foot.L.001") + ".location", [1.0], [[0, 0, 0]], "foot.L.001")
    slot = writer.slot
    assert len(fcurves.bone_curves(action, "foot.L", slot)) == 5
    assert len(fcurves.bone_curves(action, "foot.L.001", slot)) == 3
    removed = fcurves.remove_paths(action, {(fcurves.bone_path_prefix("foot.L.001") + ".location", i)
                                            for i in range(3)}, slot)
    assert removed == 3
    bag = action.layers[0].strips[0].bags[0]
    assert [g.name for g in bag.groups] == ["foot.L"]
    assert fcurves.remove_curves(action, fcurves.bone_curves(action, "foot.L", slot), slot) == 5
    assert len(bag.fcurves) == 0 and len(bag.groups) == 0
    # A slot with no channelbag has no curves to find or remove.
    lonely = action.slots.new("OBJECT", "Lonely")
    assert fcurves.action_curves(action, lonely) == [] and fcurves.remove_paths(action, {("x", 0)}, lonely) == 0


def test_ensure_slot_finds_by_identifier_then_assignment_then_name(slotted):
    rig, action = FakeID(), FakeAction()
    named = action.slots.new("OBJECT", "Rig")
    assert fcurves.ensure_slot(action, rig) is named
    chosen = action.slots.new("OBJECT", "Chosen")
    assert fcurves.ensure_slot(action, rig, identifier="OBChosen") is chosen
    rig.animation_data_create()
    fcurves.assign_action(rig, action, chosen)
    assert fcurves.ensure_slot(action, rig) is chosen
    fcurves.assign_action(rig, None)
    assert rig.animation_data.action is None
    assert fcurves.ensure_slot(action, FakeID("New")).identifier == "OBNew"


def test_anim_utils_channelbag_helpers_are_used_when_present(slotted, monkeypatch):
    calls = []

    def ensure(action, slot):
        calls.append(("ensure", slot.identifier))
        strip = FakeStrip(True)
        return strip.channelbag(slot, ensure=True)

    def get(action, slot):
        calls.append(("get", slot.identifier))
        return None

    monkeypatch.setattr(anim_utils, "action_ensure_channelbag_for_slot", ensure, raising=False)
    monkeypatch.setattr(anim_utils, "action_get_channelbag_for_slot", get, raising=False)
    rig, action = FakeID(), FakeAction()
    writer = fcurves.ActionWriter(rig, action=action)
    assert calls == [("ensure", "OBRig")] and len(action.layers) == 0
    assert fcurves.action_curves(action, writer.slot) == [] and calls[-1] == ("get", "OBRig")


def test_nla_strips_get_the_slot_of_their_action(slotted):
    rig, action = FakeID(), FakeAction()
    slot = fcurves.ActionWriter(rig, action=action, assign=False).slot
    strip = FakeNlaStrip(action)
    fcurves.assign_strip_slot(strip, action, rig)
    assert strip.action_slot is slot


def test_bone_paths_match_whole_names_only():
    prefix = fcurves.bone_path_prefix('arm"L')
    assert prefix == 'pose.bones["arm\\"L"]'
    assert fcurves.path_is_of_bone(prefix + ".location", 'arm"L')
    assert fcurves.path_is_of_bone('pose.bones["arm"]["ik"]', "arm")
    assert not fcurves.path_is_of_bone('pose.bones["arm.001"].location', "arm")
    assert not fcurves.path_is_of_bone('pose.bones["ar"].location', "arm")
