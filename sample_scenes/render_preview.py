"""Renders a preview of a baked path walk with Workbench: frames, a contact sheet and a strobe picture.

    blender -b BAKED.blend --python-exit-code 1 --python sample_scenes/render_preview.py -- OUTDIR \
        [--rig walker] [--frames 6] [--strobe 9] [--percent 100]

Writes into OUTDIR: frame_NNNN.png (the scene at `--frames` frames spread over the baked walk),
contact_sheet.png (those frames in a grid) and strobe.png (the walker at `--strobe` frames over one
picture of the scene, the earlier ones fainter: the walk along the path at a glance, like the paper's
Fig. 3). The frame range is the one the bake recorded on the rig. Files are written to a temporary
name and renamed.
"""

import argparse
import os
import sys

import bpy
import numpy as np


class PreviewError(Exception):
    """The file holds no baked walk to preview; the message says what is missing."""


def _arguments(argv):
    parser = argparse.ArgumentParser(prog="render_preview.py")
    parser.add_argument("outdir")
    parser.add_argument("--rig", default="walker", help="the baked rig (default walker)")
    parser.add_argument("--frames", type=int, default=6, help="frames of the contact sheet (default 6)")
    parser.add_argument("--strobe", type=int, default=9, help="poses in the strobe picture (default 9)")
    parser.add_argument("--percent", type=int, default=100, help="render size in percent (default 100)")
    args = parser.parse_args(argv)
    if args.frames < 1 or args.strobe < 2 or not 1 <= args.percent <= 100:
        parser.error("--frames must be >= 1, --strobe >= 2 and --percent 1-100")
    return args


def _baked_range(rig_name):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon"))
    from walktune.blender import walk_props

    rig = bpy.data.objects.get(rig_name)
    if rig is None:
        raise PreviewError("no object %r in %s" % (rig_name, bpy.data.filepath or "the scene"))
    bake = walk_props.stored_bake(rig)
    if bake is None:
        raise PreviewError("%r has no walk baked by walktune (run the bake first)" % rig_name)
    first = int(bake["frame_start"])
    return first, first + int(bake["frame_count"]) - 1


def _spread(first, last, count):
    return sorted({int(round(f)) for f in np.linspace(first, last, count)})


def _render(path, transparent=False):
    scene = bpy.context.scene
    scene.render.film_transparent = transparent
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'RGBA'
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    return _read(path)


def _read(path):
    image = bpy.data.images.load(path, check_existing=False)
    try:
        width, height = image.size
        pixels = np.empty(width * height * 4, dtype=np.float32)
        image.pixels.foreach_get(pixels)
    finally:
        bpy.data.images.remove(image)
    return pixels.reshape(height, width, 4)


def _write(path, pixels):
    height, width = pixels.shape[:2]
    image = bpy.data.images.new(os.path.basename(path), width, height, alpha=False)
    settings = bpy.context.scene.render.image_settings
    settings.file_format, settings.color_mode, settings.color_depth, settings.compression = 'PNG', 'RGB', '8', 100
    try:
        image.pixels.foreach_set(np.ascontiguousarray(pixels, dtype=np.float32).ravel())
        tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
        # save_render writes with the scene's output settings: 8-bit RGB, best compression.
        image.save_render(tmp, scene=bpy.context.scene)
        os.replace(tmp, path)
    finally:
        bpy.data.images.remove(image)
    print("render_preview: wrote %s" % path, flush=True)


def _walker_objects(rig_name):
    # What moves with the rig: the rig itself and everything parented to it (the mannequin).
    rig = bpy.data.objects[rig_name]
    return [rig] + [o for o in bpy.data.objects if o.parent == rig]


def contact_sheet(images, columns=3):
    rows = -(-len(images) // columns)
    height, width = images[0].shape[:2]
    sheet = np.ones((rows * height, columns * width, 4), dtype=np.float32)
    for k, img in enumerate(images):
        # Image rows run bottom-up in Blender; the first frame goes top left.
        r, c = rows - 1 - k // columns, k % columns
        sheet[r * height:(r + 1) * height, c * width:(c + 1) * width] = img
    return sheet


def strobe(background, layers):
    out = background.copy()
    for k, layer in enumerate(layers):
        # Earlier poses fainter so the direction of travel reads at a glance.
        opacity = 0.35 + 0.65 * k / max(1, len(layers) - 1)
        alpha = layer[..., 3:4] * opacity
        out[..., :3] = layer[..., :3] * alpha + out[..., :3] * (1.0 - alpha)
    out[..., 3] = 1.0
    return out


def main(argv):
    args = _arguments(argv)
    outdir = os.path.abspath(args.outdir)
    os.makedirs(outdir, exist_ok=True)
    first, last = _baked_range(args.rig)
    scene = bpy.context.scene
    scene.render.resolution_percentage = args.percent
    scene.render.dither_intensity = 0.0  # Dither noise would triple the PNGs' size.
    scratch = os.path.join(outdir, ".render_scratch.png")

    frames = []
    for frame in _spread(first, last, args.frames):
        scene.frame_set(frame)
        frames.append(_render(scratch))
        _write(os.path.join(outdir, "frame_%04d.png" % frame), frames[-1])
    _write(os.path.join(outdir, "contact_sheet.png"), contact_sheet(frames))

    walker = _walker_objects(args.rig)
    others = [o for o in scene.objects if o not in walker and not o.hide_render]
    for obj in walker:
        obj.hide_render = True
    scene.frame_set(first)
    background = _render(scratch)
    for obj in walker:
        obj.hide_render = False
    for obj in others:
        obj.hide_render = True
    layers = []
    for frame in _spread(first, last, args.strobe):
        scene.frame_set(frame)
        layers.append(_render(scratch, transparent=True))
    for obj in others:
        obj.hide_render = False
    _write(os.path.join(outdir, "strobe.png"), strobe(background, layers))
    os.remove(scratch)
    return 0


if __name__ == "__main__":
    try:
        code = main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
    except PreviewError as exc:
        print("render_preview: %s" % exc, file=sys.stderr)
        code = 1
    sys.exit(code)
