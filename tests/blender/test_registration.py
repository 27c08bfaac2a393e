"""The add-on registers every class of every module and offers the importer in File > Import."""

import bpy

from walktune.blender import registration


def test_every_module_class_is_registered():
    for module in registration.MODULES:
        for cls in module.CLASSES:
            assert cls.is_registered, cls.__name__


def test_import_menu_entry():
    from walktune.blender import import_bvh

    draw_funcs = bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()
    assert import_bvh.menu_func_import in draw_funcs


def test_unregister_then_register_again():
    from walktune.blender.import_bvh import WALKTUNE_OT_import_bvh

    registration.unregister()
    try:
        assert not WALKTUNE_OT_import_bvh.is_registered
        assert not hasattr(bpy.types.Scene, "walktune_mocap_panel")
    finally:
        registration.register()
    assert hasattr(bpy.types.Scene, "walktune_mocap_panel")
    assert bpy.ops.walktune.import_bvh.get_rna_type().identifier == "WALKTUNE_OT_import_bvh"
