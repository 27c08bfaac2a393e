"""Whether every text a panel draws fits the width Blender gives it, or would be cut ("Gait Cy...").

Blender's Python API does not say when it elides a label, so the panels' draw functions are run with
FitLayout in place of their UILayout: it passes every call on to the real layout (when there is one,
in a window) and keeps the tree of rows, columns, boxes and splits with each label, button and field
in it. `overflows` then shares the panel's width out as Blender's layout does (a column gives each
item its whole width, a row shares it in proportion to what each item needs, a split by its factor,
a box less its margins) and measures each text with blf in the interface font at the UI scale.

The margins are in widget units (20 px at UI scale 1), measured on Blender 3.4's sidebar under Xvfb:
a label in a panel cuts its text when it is wider than the region less 2.8 units (171 of 229 px at
UI scale 1.04); a label with an icon in a box, 1.6 units before that (138 px).
"""

import os

# The region's width less the panel's layout width: the tab strip and the panel's margins.
PANEL_MARGIN_U = 2.0
# A box's inner margins, both sides together.
BOX_MARGIN_U = 0.6
# Text inset of a label or button, both sides together; a field with a name and a value has it twice.
TEXT_PAD_U = 0.8
ICON_U = 1.0
# Space between the items of a row that is not aligned.
ROW_GAP_U = 0.2
# Width of an icon-only button, the checkbox of a boolean, a dropdown's arrow.
ICON_BUTTON_U = 1.0
# A UIList row is the layout's width less the +/- column beside the list and the list's own margins.
LIST_MARGIN_U = 1.8
# Kept free beyond what a text measures: blf measures a few pixels less for some texts than the
# window draws them, so the check errs towards "cut".
SAFETY_PX = 4.0
# The interface font's size in points at UI scale 1.
FONT_POINTS = 11.0
# Blender's default sidebar width, in pixels at UI scale 1 (View3D's UI_SIDEBAR_PANEL_WIDTH).
DEFAULT_SIDEBAR_PX = 220

_font = {"id": None}


def _font_id():
    import blf
    import bpy

    if _font["id"] is None:
        # Loaded from Blender's own data files: in blender -b no font is loaded, and blf measures 0.
        # The interface font: Inter from Blender 4.0, DejaVu Sans before.
        fonts = os.path.join(bpy.utils.system_resource('DATAFILES'), "fonts")
        paths = [os.path.join(fonts, name) for name in ("Inter.woff2", "DejaVuSans.woff2")]
        path = next((p for p in paths if os.path.isfile(p)), None)
        loaded = blf.load(path) if path is not None else -1
        _font["id"] = loaded if loaded >= 0 else 0
    return _font["id"]


def text_width(text, scale):
    """Width in pixels of `text` in the interface font at UI scale `scale`."""
    import blf

    font = _font_id()
    blf.size(font, FONT_POINTS * scale)
    width = blf.dimensions(font, text)[0]
    if text.strip() and width <= 0:
        # A check that measured nothing would pass every panel.
        raise RuntimeError("blf measured %r as 0 px wide: no interface font is loaded" % text)
    return width


class Leaf:
    """One label, button or field: its text(s) and what it needs beyond them, in widget units."""

    def __init__(self, kind, texts, extra_u, where):
        self.kind, self.texts, self.extra_u, self.where = kind, texts, extra_u, where

    def need(self, scale):
        return sum(text_width(t, scale) for t in self.texts) + self.extra_u * 20.0 * scale


class Node:
    def __init__(self, kind, align=False, factor=0.5, columns=0, margin_u=0.0):
        self.kind, self.align, self.factor, self.columns, self.margin_u = kind, align, factor, columns, margin_u
        self.children = []

    def need(self, scale):
        needs = [c.need(scale) for c in self.children]
        if not needs:
            return 0.0
        margin = self.margin_u * 20.0 * scale
        if self.kind == "row":
            gaps = 0.0 if self.align else ROW_GAP_U * 20.0 * scale * (len(needs) - 1)
            return sum(needs) + gaps + margin
        if self.kind == "grid":
            return max(needs) * max(1, self.columns) + margin
        return max(needs) + margin


def _rna_name(data, name):
    try:
        return data.bl_rna.properties[name].name
    except (AttributeError, KeyError):
        return name


def _prop_leaf(data, name, kwargs, where):
    """The texts a `layout.prop` field shows and its extra width, by the property's type."""
    text = kwargs.get("text")
    label = _rna_name(data, name) if text is None else text
    try:
        prop = data.bl_rna.properties[name]
        kind = prop.type
    except (AttributeError, KeyError):
        return Leaf("prop", [label], TEXT_PAD_U, where)
    value = getattr(data, name, None)
    icon = kwargs.get("icon", 'NONE') not in ('NONE', None)
    if kind == 'BOOLEAN':
        if kwargs.get("toggle") or icon and not label:
            return Leaf("toggle", [label], TEXT_PAD_U + (ICON_U if icon else 0.0), where)
        return Leaf("checkbox", [label], TEXT_PAD_U + ICON_BUTTON_U, where)
    if kind in ('INT', 'FLOAT'):
        if kind == 'INT':
            shown = "%d" % value
        else:
            shown = "%.*f" % (prop.precision, value) + (" m" if prop.unit == 'LENGTH' else "")
        texts = [label, shown] if label else [shown]
        return Leaf("number", texts, 2 * TEXT_PAD_U, where)
    if kind == 'ENUM':
        items = {item.identifier: item.name for item in prop.enum_items}
        shown = items.get(value, str(value))
        texts = ([label] if label else []) + [shown]
        return Leaf("enum", texts, len(texts) * TEXT_PAD_U + ICON_BUTTON_U, where)
    # Pointers, strings, paths: the name must fit; the value is the user's (a long file name is elided).
    return Leaf("field", [label] if label else [], TEXT_PAD_U + ICON_BUTTON_U, where)


class FitLayout:
    """Stands in for a UILayout: records what is put in it and passes every call on to `real`
    (a bpy.types.UILayout, or None to only record)."""

    def __init__(self, real=None, node=None, where="panel"):
        object.__setattr__(self, "_real", real)
        object.__setattr__(self, "_node", node if node is not None else Node("column"))
        object.__setattr__(self, "_where", where)

    def __setattr__(self, name, value):
        if self._real is not None:
            setattr(self._real, name, value)

    def __getattr__(self, name):
        if self._real is None:
            raise AttributeError(name)
        return getattr(self._real, name)

    def _sub(self, method, node, args, kwargs):
        real = getattr(self._real, method)(*args, **kwargs) if self._real is not None else None
        self._node.children.append(node)
        return FitLayout(real, node, self._where)

    def row(self, *args, **kwargs):
        return self._sub("row", Node("row", align=kwargs.get("align", False)), args, kwargs)

    def column(self, *args, **kwargs):
        return self._sub("column", Node("column"), args, kwargs)

    def box(self, *args, **kwargs):
        return self._sub("box", Node("column", margin_u=BOX_MARGIN_U), args, kwargs)

    def split(self, *args, **kwargs):
        return self._sub("split", Node("split", factor=kwargs.get("factor", 0.0)), args, kwargs)

    def grid_flow(self, *args, **kwargs):
        return self._sub("grid_flow", Node("grid", columns=kwargs.get("columns", 0)), args, kwargs)

    def _leaf(self, leaf, method, args, kwargs):
        self._node.children.append(leaf)
        if self._real is not None:
            return getattr(self._real, method)(*args, **kwargs)
        return _Sink()

    def label(self, *args, **kwargs):
        text = kwargs.get("text", args[0] if args else "")
        icon = kwargs.get("icon", 'NONE') not in ('NONE', None)
        return self._leaf(Leaf("label", [text], (TEXT_PAD_U if text else 0.0) + (ICON_U if icon else 0.0),
                               self._where), "label", args, kwargs)

    def operator(self, idname, *args, **kwargs):
        text = kwargs.get("text")
        if text is None:
            text = _operator_label(idname)
        icon = kwargs.get("icon", 'NONE') not in ('NONE', None)
        extra = (TEXT_PAD_U if text else 0.0) + (ICON_U if icon else 0.0)
        if not text:
            extra = ICON_BUTTON_U
        return self._leaf(Leaf("operator", [text], extra, self._where), "operator", (idname,) + args, kwargs)

    def prop(self, data, name, *args, **kwargs):
        return self._leaf(_prop_leaf(data, name, kwargs, self._where), "prop", (data, name) + args, kwargs)

    def template_list(self, *args, **kwargs):
        # Its rows are drawn by the UIList's draw_item, which the caller checks on its own.
        return self._leaf(Leaf("list", [], ICON_BUTTON_U * 4, self._where), "template_list", args, kwargs)

    def separator(self, *args, **kwargs):
        if self._real is not None:
            return self._real.separator(*args, **kwargs)
        return None


class _Sink:
    """What a recorded operator or prop hands back without a real layout: takes any attribute."""

    def __setattr__(self, name, value):
        pass


def _operator_label(idname):
    import bpy

    module, _, name = idname.partition(".")
    try:
        return getattr(getattr(bpy.ops, module), name).get_rna_type().name
    except (AttributeError, KeyError):
        return idname


def layout_width(region_width, scale):
    """The panel layout's width in pixels in a sidebar region `region_width` wide."""
    return region_width - PANEL_MARGIN_U * 20.0 * scale


def overflows(layout, width, scale):
    """[(where, texts, needed px, given px)] of every item of FitLayout `layout` that would be cut
    in `width` pixels of layout at UI scale `scale`."""
    out = []
    _share(layout._node, width, scale, out)
    return out


def _share(item, width, scale, out):
    if isinstance(item, Leaf):
        need = item.need(scale)
        if need + SAFETY_PX * scale > width:
            out.append((item.where, item.texts, round(need, 1), round(width, 1)))
        return
    inner = width - item.margin_u * 20.0 * scale
    children = item.children
    if not children:
        return
    if item.kind == "column":
        for child in children:
            _share(child, inner, scale, out)
    elif item.kind == "grid":
        for child in children:
            _share(child, inner / max(1, item.columns), scale, out)
    elif item.kind == "split":
        first = inner * item.factor if item.factor > 0 else inner / len(children)
        rest = (inner - first) / max(1, len(children) - 1)
        for k, child in enumerate(children):
            _share(child, first if k == 0 else rest, scale, out)
    else:  # A row: each item's share in proportion to its need (Blender's ui_litem_layout_row).
        gaps = 0.0 if item.align else ROW_GAP_U * 20.0 * scale * (len(children) - 1)
        needs = [max(c.need(scale), 1.0) for c in children]
        total = sum(needs)
        room = inner - gaps
        for child, need in zip(children, needs):
            _share(child, room * need / total if total > room else max(need, room * need / total), scale, out)


def check_panel(draw, context, real_layout=None, where="panel", width=None, scale=None):
    """Runs `draw(layout, context)` into a FitLayout over `real_layout`; returns its overflows at
    the context's region width and UI scale (or the ones given)."""
    if scale is None:
        scale = context.preferences.system.ui_scale or 1.0
    if width is None:
        region = getattr(context, "region", None)
        region_width = region.width if region is not None and region.type == 'UI' else DEFAULT_SIDEBAR_PX * scale
        width = layout_width(region_width, scale)
    layout = FitLayout(real_layout, where=where)
    draw(layout, context)
    return overflows(layout, width, scale)
