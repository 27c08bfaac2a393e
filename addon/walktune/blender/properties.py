"""Settings of walktune's sidebar, stored on the scene so they are saved with the file."""

import bpy
from bpy.props import BoolProperty, IntProperty, PointerProperty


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
