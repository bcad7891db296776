"""Every third-party module the repository imports is declared in pyproject.toml, so a fresh
environment (`pip install -e .[test,bench]` into a new venv, as .ci/run does) has it: a package
that is only here because something else pulled it in, or because it was installed by hand,
fails this test. The map from import name to distribution comes from the installed metadata."""
from __future__ import annotations

import ast
import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SOURCE_FOLDERS = ("protocol", "emulator", "groundstation", "fuzz", "tests", "scripts", "sim")


def declared_distributions(pyproject: dict) -> set[str]:
    project = pyproject["project"]
    specs = list(project.get("dependencies", []))
    for group in project.get("optional-dependencies", {}).values():
        specs += group
    specs += pyproject.get("build-system", {}).get("requires", [])
    return {normalise(re.match(r"[A-Za-z0-9._-]+", spec).group(0)) for spec in specs}


def normalise(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def imported_top_modules(path: Path):
    """(module, line) of each absolute import in a file, its top-level name only."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name.partition(".")[0], node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.partition(".")[0], node.lineno


def own_modules() -> set[str]:
    names = {path.name for path in REPO.iterdir() if path.is_dir() and not path.name.startswith(".")}
    names |= {path.stem for path in REPO.glob("*.py")}
    # the tests' own modules and folders, imported relative to their rootdir (`import hil`)
    names |= {path.stem for path in (REPO / "tests").rglob("*.py")}
    names |= {path.name for path in (REPO / "tests").rglob("*") if path.is_dir()}
    return names


def python_files():
    for folder in SOURCE_FOLDERS:
        if (REPO / folder).is_dir():
            yield from sorted((REPO / folder).rglob("*.py"))
    yield from sorted(REPO.glob("*.py"))


def undeclared_imports(files=None) -> list[str]:
    declared = declared_distributions(tomllib.loads((REPO / "pyproject.toml").read_text()))
    providers = metadata.packages_distributions()
    own = own_modules()
    problems = {}
    for path in python_files() if files is None else files:
        for module, line in imported_top_modules(path):
            if module in sys.stdlib_module_names or module in own or module == "__future__":
                continue
            dists = {normalise(dist) for dist in providers.get(module, ())}
            if dists & declared:
                continue
            where = f"{path.relative_to(REPO) if path.is_relative_to(REPO) else path}:{line}"
            what = ", ".join(sorted(dists)) or "not installed in this environment"
            problems.setdefault(module, f"{where}: import {module} ({what}) is not declared in "
                                        f"pyproject.toml")
    return sorted(problems.values())


def test_every_third_party_import_is_declared():
    assert undeclared_imports() == []


def test_the_check_sees_an_undeclared_import(tmp_path):
    """The check itself: a module that imports a package pyproject.toml does not name is found."""
    stray = tmp_path / "probe.py"
    stray.write_text("import os\nimport markdown_it  # arrives only through textual\n")
    problems = undeclared_imports([stray])
    assert problems == [f"{stray}:2: import markdown_it (markdown-it-py) is not declared in "
                        f"pyproject.toml"]


def test_declared_names_are_normalised():
    pyproject = {"project": {"dependencies": ["PySerial_Thing>=3.5,<4"],
                             "optional-dependencies": {"x": ["a.b[extra]>=1"]}},
                 "build-system": {"requires": ["setuptools>=64"]}}
    assert declared_distributions(pyproject) == {"pyserial-thing", "a-b", "setuptools"}
