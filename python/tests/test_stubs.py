"""The shipped stubs match the modules' public names."""

from __future__ import annotations

import ast
import pathlib

import spacearm
from spacearm import _spacearm

PACKAGE = pathlib.Path(spacearm.__file__).parent


def _stub_names(path: pathlib.Path) -> set:
    tree = ast.parse(path.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return {n for n in names if not n.startswith("_") or n == "__version__"}


def test_py_typed_and_stubs_are_shipped():
    assert (PACKAGE / "py.typed").is_file()
    assert (PACKAGE / "_spacearm.pyi").is_file()


def test_native_stub_matches_the_extension_module():
    public = {n for n in dir(_spacearm) if not n.startswith("_") or n == "__version__"}
    assert _stub_names(PACKAGE / "_spacearm.pyi") == public


def test_package_exports_what_all_says():
    for name in spacearm.__all__:
        assert hasattr(spacearm, name), name
        obj = getattr(spacearm, name)
        if callable(obj):
            assert obj.__doc__, f"{name} has no docstring"


def test_every_public_method_has_a_docstring():
    for cls in (
        spacearm.Results,
        spacearm.Run,
        spacearm.Stop,
        spacearm.SweepResult,
        spacearm.TuneResult,
        spacearm.TuneValidation,
        spacearm.Model,
    ):
        assert cls.__doc__, cls
        for name, member in vars(cls).items():
            if name.startswith("_") or not (callable(member) or isinstance(member, property)):
                continue
            assert getattr(member, "__doc__", None), f"{cls.__name__}.{name}"
