"""Settings of walktune's sidebar, stored on the scene so they are saved with the file."""

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, PointerProperty


class WalktuneMocapPanelSettings(bpy.types.PropertyGroup):
    """How much of an imported clip's gait analysis the MoCap panel lists."""

    show_steps: BoolProperty(
        name="Steps",
        description="List every step of the analysed walk (foot, frame, length, height)",
        default=True,
    )
    show_cycles: BoolProperty(
        name="Gait Cycles",
        description="List the gait cycles (heel strike to heel strike of the same foot)",
        default=False,
    )
    max_rows: IntProperty(
        name="Rows",
        description="Most rows shown per list; long clips have hundreds of steps",
        default=12, min=1, soft_max=100,
    )


CLASSES = (WalktuneMocapPanelSettings,)

# Pointer properties added to Blender types at registration, as (type, attribute, property).
POINTERS = (
    (bpy.types.Scene, "walktune_mocap_panel",
     lambda: PointerProperty(type=WalktuneMocapPanelSettings, name="walktune MoCap Panel")),
)


def _cycle_items(_self, context):
    # Dynamic enum items must stay referenced from Python while Blender shows them, or the labels
    # turn to garbage (a documented EnumProperty caveat); _cycle_items.cache holds the last list.
    from . import clip_info

    obj = getattr(context, "active_object", None) if context is not None else None
    info = clip_info.load(obj) if obj is not None and obj.type == 'ARMATURE' else None
    cycles = ((info or {}).get("gait") or {}).get("cycles") or []
    items = [("-1", "Steadiest Cycle", "The gait cycle whose last pose repeats its first most closely (not starting, stopping or turning)", 0)]
    for index, cycle in enumerate(cycles):
        start = clip_info.scene_frame(info, cycle["start_frame"])
        end = clip_info.scene_frame(info, cycle["end_frame"])
        items.append((str(index), "Cycle %d: %s, %g-%g" % (index, cycle.get("foot", "?"), start, end),
                      "Tune gait cycle %d: heel strike to heel strike of the %s foot, frames %g to %g"
                      % (index, cycle.get("foot", "?"), start, end),
                      index + 1))
    _cycle_items.cache = items
    return items


_cycle_items.cache = []


class WalktuneTuneSettings(bpy.types.PropertyGroup):
    """What the Tune panel passes to walktune.tune; 0 means "the add-on preference"."""

    cycle: EnumProperty(
        name="Cycle",
        description="Gait cycle of the active armature's clip to tune (from its stored gait analysis)",
        items=_cycle_items,
    )
    all_cycles: BoolProperty(
        name="All Cycles",
        description="Tune every gait cycle of the clip, one parameter set each (the library's samples)",
        default=False,
    )
    budget: IntProperty(
        name="Budget",
        description="Objective evaluations per cycle; 0 uses the add-on preference",
        default=0, min=0, soft_max=200000,
    )
    seed: IntProperty(
        name="Seed",
        description="Random seed of the annealer; the same seed gives the same parameters",
        default=1, min=0,
    )
    threads: IntProperty(
        name="Threads",
        description="Threads running the annealing chains; 0 uses the add-on preference",
        default=0, min=0, max=64,
    )
    preview_cycles: IntProperty(
        name="Preview Cycles",
        description="Gait cycles of the tuned walk that Preview keys",
        default=4, min=1, max=100,
    )


class WalktuneLibrarySettings(bpy.types.PropertyGroup):
    """The scene's gait library: a Text datablock holding the walktune.library JSON."""

    text: PointerProperty(
        type=bpy.types.Text,
        name="Library Text",
        description="Text datablock holding the scene's gait library (walktune.library JSON)",
    )
    selected_only: BoolProperty(
        name="Selected Only",
        description="Build the library from the tuned sets of the selected armatures only",
        default=False,
    )


CLASSES = CLASSES + (WalktuneTuneSettings, WalktuneLibrarySettings)

POINTERS = POINTERS + (
    (bpy.types.Scene, "walktune_tune",
     lambda: PointerProperty(type=WalktuneTuneSettings, name="walktune Tune Settings")),
    (bpy.types.Scene, "walktune_library",
     lambda: PointerProperty(type=WalktuneLibrarySettings, name="walktune Gait Library")),
)
