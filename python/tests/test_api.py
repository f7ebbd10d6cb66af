"""The API as editors and help() see it: stubs that match the module, docstrings everywhere."""

import ast
import inspect
from pathlib import Path

import seismic
from seismic import _seismic


def stub_names():
    tree = ast.parse((Path(seismic.__file__).parent / "_seismic.pyi").read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    return names


def test_stubs_list_exactly_the_extension_modules_names():
    public = {n for n in dir(_seismic) if not n.startswith("_")} | {"__version__"}
    assert public == stub_names() - {"Progress", "History"}


def test_every_public_item_has_a_docstring():
    for name in seismic.__all__:
        item = getattr(seismic, name)
        assert inspect.getdoc(item), name
        if inspect.isclass(item):
            for member, value in vars(item).items():
                if not member.startswith("_") and callable(getattr(value, "__func__", value)):
                    assert inspect.getdoc(getattr(item, member)), f"{name}.{member}"
    assert (Path(seismic.__file__).parent / "py.typed").exists()
    assert "J1" in inspect.getdoc(seismic.sweep)
