"""The package's structure: no import circle, the core's layers import only downwards, no rclpy in the core,
no core file above 300 lines, no folder with more than 20 % of the code."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "hydraulic_loading"
# the core's layers, lowest first: a module imports only from its own layer or a lower one
CORE_LAYERS = [("schema",), ("params",), ("fatigue",), ("bench", "control"), ("validation",), ("config",), ("analysis",),
               ("stages", "loop")]
SIBLINGS_APART = {("bench", "control"), ("control", "bench")}  # the bench's physics and the controllers


def _modules() -> dict[str, Path]:
    out = {}
    for path in PKG.rglob("*.py"):
        name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        out[name.removesuffix(".__init__")] = path
    return out


def _imports(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                found.add(sub if sub in known else target)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
    return {m for m in found if m in known and m != name}


GRAPH = {name: _imports(name, path, _modules()) for name, path in _modules().items()}


def _cycles() -> list[list[str]]:
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in GRAPH[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(comp)

    for v in GRAPH:
        if v not in index:
            visit(v)
    return out


def _layer(module: str) -> tuple[int, str] | None:
    parts = module.split(".")
    if parts[:2] != ["hydraulic_loading", "core"] or len(parts) < 3:
        return None
    for rank, names in enumerate(CORE_LAYERS):
        if parts[2] in names:
            return rank, parts[2]
    raise AssertionError(f"{module} is in no layer of the core: add it to CORE_LAYERS")


def test_no_import_circle():
    assert not _cycles()


def test_the_core_imports_only_downwards_and_no_ros():
    wrong = []
    for module, deps in GRAPH.items():
        here = _layer(module)
        if here is None:
            continue
        for dep in deps:
            there = _layer(dep)
            if there is None:
                wrong.append(f"{module} -> {dep} (outside the core)")
            elif there[0] > here[0] or (here[1], there[1]) in SIBLINGS_APART:
                wrong.append(f"{module} -> {dep}")
        for node in ast.walk(ast.parse(_modules()[module].read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            wrong += [f"{module} imports {n}" for n in names if n.split(".")[0] in ("rclpy", "rosidl_runtime_py")]
    assert not wrong


def test_files_and_folders_stay_small():
    sizes = {p: len(p.read_text().splitlines()) for p in PKG.rglob("*.py")}
    total = sum(sizes.values())
    big = [f"{p.relative_to(ROOT)} {n}" for p, n in sizes.items() if n > 300]
    folders: dict[Path, int] = {}
    for p, n in sizes.items():
        folders[p.parent] = folders.get(p.parent, 0) + n
    heavy = [f"{d.relative_to(ROOT)} {100 * n / total:.0f} %" for d, n in folders.items() if n > 0.2 * total]
    assert not big and not heavy


def test_no_circle_between_the_packages():
    """Folders import one another one way only (bags does not import analysis, realtime not runs, ...)."""

    def folder(module: str) -> str:  # a top-level folder or module; in the core, its layer's folder or module
        parts = module.split(".")[1:]
        return ".".join(parts[:2]) if parts[:1] == ["core"] else (parts[0] if parts else "")

    edges: dict[str, set[str]] = {}
    for module, deps in GRAPH.items():
        for dep in deps:
            a, b = folder(module), folder(dep)
            if a and b and a != b:
                edges.setdefault(a, set()).add(b)

    def reach(start: str) -> set[str]:
        seen, todo = set(), [start]
        while todo:
            for nxt in edges.get(todo.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        return seen

    assert not sorted({tuple(sorted((a, b))) for a in edges for b in edges[a] if a in reach(b)})
