"""The package's rules, read from its source with ``ast`` (nothing is imported): layers, cycles, private
names, module length and pyproject's package list. tests/test_architecture.py runs them on spacedyn/ and
on small synthetic trees (so that each check is seen to fail).

Every import counts: at module level, inside functions and classes, under ``if TYPE_CHECKING:``.
"""

from __future__ import annotations

import ast
import functools
from dataclasses import dataclass, field
from pathlib import Path

#: the layer folders of the package, lowest first; the last two are the interfaces (neither imports the other)
LAYERS = (("core",), ("model",), ("algorithms",), ("backends",), ("numeric",), ("applications",),
          ("cli", "exercises"))
MAX_LINES = 800


@dataclass
class Module:
    name: str               # dotted, e.g. spacedyn.numeric.fixed (a package is its folder's name)
    path: Path
    text: str
    tree: ast.Module
    is_package: bool
    #: (target module, imported name or None, line): a ``from M import x`` of a module x targets M.x
    imports: list = field(default_factory=list)


def modules(package: Path) -> dict[str, Module]:
    """Every module under the folder ``package`` (its name is the folder's), parsed, with its imports
    (read once per folder and test session: the checks only read them)."""
    return _modules(Path(package).resolve())


@functools.lru_cache(maxsize=None)
def _modules(package: Path) -> dict[str, Module]:
    found = {}
    for path in sorted(package.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        parts = path.relative_to(package.parent).with_suffix("").parts
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        text = path.read_text(encoding="utf-8")
        found[".".join(parts)] = Module(".".join(parts), path, text, ast.parse(text, str(path)), is_package)
    root = package.name
    for module in found.values():
        for node in ast.walk(module.tree):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if _inside(alias.name, root):
                        module.imports.append((_known(alias.name, found), None, node.lineno))
            elif isinstance(node, ast.ImportFrom):
                source = _absolute(module, node)
                if not _inside(source, root):
                    continue
                for alias in node.names:
                    full = f"{source}.{alias.name}"
                    if full in found:
                        module.imports.append((full, None, node.lineno))
                    else:
                        module.imports.append((_known(source, found), alias.name, node.lineno))
    return found


def _inside(name: str, root: str) -> bool:
    return name == root or name.startswith(root + ".")


def _known(name: str, found: dict) -> str:
    """The longest prefix of ``name`` that is a module of the tree (``name`` itself when none is)."""
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        if ".".join(parts[:k]) in found:
            return ".".join(parts[:k])
    return name


def _absolute(module: Module, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = module.name.split(".")
    if not module.is_package:
        base = base[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def layer(name: str) -> int | None:
    """The layer of a module (0 = core, ...), or None for the façade (the package itself, __main__ and
    the top-level modules, which only re-export) and for a folder that is in no layer."""
    parts = name.split(".")
    if len(parts) < 2:
        return None
    for k, folders in enumerate(LAYERS):
        if parts[1] in folders:
            return k
    return None


def _is_facade(name: str, found: dict) -> bool:
    parts = name.split(".")
    module = found.get(name)
    return len(parts) == 1 or (len(parts) == 2 and module is not None and not module.is_package)


def layer_violations(package: Path) -> list[str]:
    """Imports from a higher layer or from the façade, between cli and exercises, and modules in a folder
    that is in no layer."""
    found = modules(package)
    problems = []
    for name, module in sorted(found.items()):
        if _is_facade(name, found):
            continue
        own = layer(name)
        if own is None:
            problems.append(f"{name}: its folder is in no layer {LAYERS}")
            continue
        for target, imported, line in module.imports:
            what = f"{name}:{line} imports {target}" + (f".{imported}" if imported else "")
            if _is_facade(target, found):
                problems.append(f"{what} (the façade, which only re-exports)")
            elif layer(target) is None:
                problems.append(f"{what} (a folder in no layer)")
            elif layer(target) > own:
                problems.append(f"{what} (layer {layer(target)} above its own {own})")
            elif layer(target) == own and target.split(".")[1] != name.split(".")[1]:
                problems.append(f"{what} (the interfaces {' and '.join(LAYERS[own])} never import each other)")
    return problems


def cycles(package: Path) -> list[list[str]]:
    """Every import circle, as the sorted modules of each strongly connected component."""
    found = modules(package)
    graph = {name: sorted({t for t, _, _ in m.imports if t in found and t != name}) for name, m in found.items()}
    index, low, stack, on_stack, components = {}, {}, [], set(), []

    def visit(start):  # Tarjan's algorithm, iterative (no recursion limit on a long chain)
        work = [(start, iter(graph[start]))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            v, children = work[-1]
            for w in children:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(graph[w])))
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    component = []
                    while True:
                        w = stack.pop()
                        on_stack.discard(w)
                        component.append(w)
                        if w == v:
                            break
                    if len(component) > 1:
                        components.append(sorted(component))

    for name in sorted(graph):
        if name not in index:
            visit(name)
    return sorted(components)


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_imports(package: Path) -> list[str]:
    """``from m import _x`` of another module of the package, and ``m._x`` on an imported module ``m``."""
    found = modules(package)
    root = Path(package).name
    problems = []
    for name, module in sorted(found.items()):
        for target, imported, line in module.imports:
            last = target.rsplit(".", 1)[-1] if imported is None else imported
            if target != name and _private(last) and (imported is not None or target in found):
                problems.append(f"{name}:{line} imports {target}" + (f".{imported}" if imported else ""))
        bound = {}  # local name -> module of the package it is bound to
        for node in ast.walk(module.tree):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if _inside(alias.name, root):
                        if alias.asname:
                            bound[alias.asname] = _known(alias.name, found)
                        else:
                            bound[alias.name.split(".")[0]] = alias.name.split(".")[0]
            elif isinstance(node, ast.ImportFrom):
                source = _absolute(module, node)
                for alias in node.names:
                    if _inside(source, root) and f"{source}.{alias.name}" in found:
                        bound[alias.asname or alias.name] = f"{source}.{alias.name}"
        for node in ast.walk(module.tree):
            if isinstance(node, ast.Attribute) and _private(node.attr):
                owner = _module_of(node.value, bound, found)
                if owner is not None and owner != name:
                    problems.append(f"{name}:{node.lineno} uses {owner}.{node.attr}")
    return problems


def _module_of(node, bound: dict, found: dict) -> str | None:
    """The module of the package that the expression ``node`` (a name or a dotted attribute) refers to."""
    if isinstance(node, ast.Name):
        return bound.get(node.id)
    if isinstance(node, ast.Attribute):
        owner = _module_of(node.value, bound, found)
        if owner is not None and f"{owner}.{node.attr}" in found:
            return f"{owner}.{node.attr}"
    return None


def long_modules(package: Path, limit: int = MAX_LINES) -> list[str]:
    return [f"{name}: {len(m.text.splitlines())} lines" for name, m in sorted(modules(package).items())
            if len(m.text.splitlines()) > limit]


def package_list_problems(pyproject: Path, package: str = "spacedyn") -> list[str]:
    """Packages of the folder ``package`` (next to ``pyproject``) missing from ``[tool.setuptools] packages``,
    and listed packages whose folder (or ``package-dir`` entry) does not exist."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    pyproject = Path(pyproject)
    setuptools = tomllib.loads(pyproject.read_text(encoding="utf-8"))["tool"]["setuptools"]
    listed = list(setuptools.get("packages", []))
    folders = setuptools.get("package-dir", {})
    root = pyproject.parent
    present = {".".join(d.relative_to(root).parts) for d in [root / package, *(root / package).rglob("*")]
               if d.is_dir() and d.name != "__pycache__" and any(d.glob("*.py"))}
    problems = [f"{name}: a package folder missing from [tool.setuptools] packages" for name in sorted(present)
                if name not in listed]
    for name in listed:
        folder = root / folders[name] if name in folders else root.joinpath(*name.split("."))
        if not folder.is_dir():
            problems.append(f"{name}: listed in [tool.setuptools] packages, but {folder.relative_to(root)}/ "
                            "does not exist")
    duplicates = sorted({name for name in listed if listed.count(name) > 1})
    problems += [f"{name}: listed twice in [tool.setuptools] packages" for name in duplicates]
    return problems
