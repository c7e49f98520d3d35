"""The committed _core.pyi names exactly what the compiled module exports."""

import ast
import inspect
from pathlib import Path

import treevo
from treevo import _core

STUB = Path(treevo.__file__).with_name("_core.pyi")


def public(names):
    return {n for n in names if not n.startswith("_")}


def stub_names():
    tree = ast.parse(STUB.read_text())
    classes = {}
    functions = set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = public(
                item.name if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)) else item.target.id
                for item in node.body
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef))
                or (isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name))
            )
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, public(functions)


def test_stub_is_shipped_with_py_typed():
    assert STUB.is_file()
    assert STUB.with_name("py.typed").is_file()


def test_stub_classes_and_members_match_the_module():
    classes, functions = stub_names()
    module_classes = {n for n, v in vars(_core).items() if inspect.isclass(v) and not n.startswith("_")}
    module_functions = {n for n, v in vars(_core).items() if callable(v) and not inspect.isclass(v)}
    assert set(classes) == module_classes
    assert functions == public(module_functions)
    for name, members in classes.items():
        cls = getattr(_core, name)
        assert members == public(vars(cls)), f"{name}: regenerate the stub (see README)"
