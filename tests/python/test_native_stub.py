"""addon/walktune/_native.pyi names every public attribute of the compiled module, and nothing that is
gone: module-level names, and the public members of each class."""

import ast
import os

from conftest import ADDON_DIR

STUB = os.path.join(ADDON_DIR, "walktune", "_native.pyi")
# Typing helpers of the stub itself (aliases and TypedDicts of returned dicts), not module attributes.
STUB_ONLY_TYPES = {"PathLike", "FloatArray", "IntArray"}


def _stub():
    tree = ast.parse(open(STUB, encoding="utf-8").read(), STUB)
    names, classes, typed = set(), {}, set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.ClassDef):
            bases = {getattr(b, "id", None) for b in node.bases}
            if "TypedDict" in bases:
                typed.add(node.name)
                continue
            names.add(node.name)
            classes[node.name] = {n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))}
            classes[node.name] |= {n.target.id for n in node.body
                                   if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)}
        elif isinstance(node, (ast.AnnAssign, ast.Assign)):
            targets = [node.target] if isinstance(node, ast.AnnAssign) else node.targets
            for t in targets:
                if isinstance(t, ast.Name):
                    value = getattr(node, "value", None)
                    if isinstance(value, ast.Call) and getattr(value.func, "id", None) == "TypedDict":
                        typed.add(t.id)
                    else:
                        names.add(t.id)
    return names - STUB_ONLY_TYPES, classes


def _public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def test_stub_names_every_public_module_attribute_and_nothing_else(native):
    names, _ = _stub()
    module = _public(native) | {"__version__"}
    assert sorted(module - names) == [], "attributes of _native missing from _native.pyi"
    assert sorted(names - module) == [], "names in _native.pyi that _native does not have"


def test_stub_classes_name_every_public_member_and_nothing_else(native):
    _, classes = _stub()
    for name, members in classes.items():
        cls = getattr(native, name)
        if issubclass(cls, BaseException):
            # The error's fields are set on each instance; what it inherits from ValueError is not its own.
            own = _public(cls("what", "f.bvh", 3, "message")) - _public(ValueError("what"))
        else:
            own = _public(cls)
        assert sorted(own - members) == [], "%s: members missing from _native.pyi" % name
        assert sorted(members - own - {"__init__", "__call__"}) == [], "%s: members in _native.pyi that are gone" % name
