"""The package's surface: every public name documented (help() explains it), and the stubs of
_core naming everything the compiled module has, so that an editor completes all of it."""
import ast
import inspect
from pathlib import Path

import fingerforge as ff
from fingerforge import _core


def test_every_public_function_and_class_has_a_docstring():
    for name in ff.__all__:
        obj = getattr(ff, name)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert inspect.getdoc(obj), name
            for attr, member in vars(obj).items():
                if not attr.startswith("_") and isinstance(member, property):
                    assert member.__doc__, f"{name}.{attr}"


def test_the_stubs_name_everything_the_module_has():
    stub = ast.parse((Path(ff.__file__).parent / "_core.pyi").read_text())
    names = set()
    for node in stub.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    public = {n for n in dir(_core) if not n.startswith("__")}
    assert public <= names, sorted(public - names)
    part = next(n for n in stub.body if isinstance(n, ast.ClassDef) and n.name == "Part")
    stub_props = {f.name for f in part.body if isinstance(f, ast.FunctionDef)}
    assert {n for n in dir(_core.Part) if not n.startswith("_")} <= stub_props
    assert (Path(ff.__file__).parent / "py.typed").exists()
