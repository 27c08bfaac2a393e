"""walktune's Blender layer: the only package that imports bpy.

Registration of every operator, panel and property lives in ``registration``; the rest of walktune
never imports this package, so it stays usable outside Blender.
"""
