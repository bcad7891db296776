"""The sketch's layers have no circle (issue 15): the modules of arduino/micromouse (x.h and x.cpp
are module x) include each other without a cycle, and the protocol handler (link) never names the
app: it reaches it only through the LinkHandlers the app registers at link_init (link.h)."""
from __future__ import annotations

import re
from pathlib import Path

SKETCH = Path(__file__).resolve().parent.parent / "arduino" / "micromouse"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)\.h"', re.MULTILINE)
COMMENT = re.compile(r"/\*.*?\*/|//[^\n]*", re.DOTALL)


def module_includes() -> dict[str, set[str]]:
    """Module -> the sketch modules it includes (its .h, .cpp and .ino files together)."""
    graph: dict[str, set[str]] = {}
    for path in sorted(SKETCH.iterdir()):
        if path.suffix in (".h", ".cpp", ".ino"):
            included = set(INCLUDE.findall(path.read_text()))
            graph.setdefault(path.stem, set()).update(included - {path.stem})
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}  # 1 on the path, 2 done
    path: list[str] = []

    def visit(module: str) -> list[str] | None:
        state[module] = 1
        path.append(module)
        for other in sorted(graph.get(module, ())):
            if state.get(other) == 1:
                return path[path.index(other):] + [other]
            if other not in state:
                found = visit(other)
                if found:
                    return found
        path.pop()
        state[module] = 2
        return None

    for module in sorted(graph):
        if module not in state:
            found = visit(module)
            if found:
                return found
    return None


def test_the_sketch_modules_include_each_other_without_a_cycle():
    graph = module_includes()
    assert {"app", "link", "controller", "floodfill"} <= set(graph), sorted(graph)
    cycle = find_cycle(graph)
    assert cycle is None, "include cycle: " + " -> ".join(cycle)


def test_the_link_never_names_the_app():
    for name in ("link.h", "link.cpp"):
        code = COMMENT.sub("", (SKETCH / name).read_text())
        assert "app.h" not in code, f"{name} includes the app"
        named = sorted(set(re.findall(r"\bapp_\w+", code)))
        assert not named, f"{name} names the app: {named}"
    # the app registers its handlers and calls the link
    app = COMMENT.sub("", (SKETCH / "app.cpp").read_text())
    assert re.search(r"\blink_init\(\{", app), "app.cpp registers no LinkHandlers at link_init"
