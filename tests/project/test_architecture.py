"""The package's structure, as ``docs/architecture.md`` declares it.

* the layer order: a module imports only from its own layer or from the layers before it
  (the list is read from the ``layers`` block of ``docs/architecture.md``);
* no import cycles;
* no module uses another module's ``_private`` names, by import or by attribute
  (``module._x``, and ``obj._x`` on an object whose private attribute its own module does not
  define);
* ``docs/architecture.md`` names every module;
* modules stay within the size at which they usually hold two things.

Imports are read from the source (``ast``), including imports inside functions and under
``TYPE_CHECKING``, so a lazy import cannot hide an upward arrow or a cycle. The checks are
functions of a source tree, so a planted violation in a scratch tree shows that they fail.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src" / "articss"
DOC = ROOT / "docs" / "architecture.md"

# Private attributes of other libraries' objects that are their public API (namedtuple).
_PUBLIC_UNDERSCORE = {"_replace", "_asdict", "_fields", "_make", "_field_defaults"}


def modules(src: Path) -> dict[str, tuple[Path, bool]]:
    """``{dotted name: (path, is_package)}`` of every module under ``src`` (the package dir)."""
    out = {}
    for p in sorted(src.rglob("*.py")):
        parts = list(p.relative_to(src.parent).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        out[".".join(parts)] = (p, is_pkg)
    return out


def _resolve(mod: str, is_pkg: bool, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(mods, mod: str):
    """(target module, imported names) of every import in ``mod``, top-level or lazy."""
    path, is_pkg = mods[mod]
    root = mod.split(".")[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = _resolve(mod, is_pkg, node)
            if target.split(".")[0] != root:
                continue
            names = [a.name for a in node.names]
            # "from . import x" imports the submodule x
            subs = [f"{target}.{n}" for n in names if f"{target}.{n}" in mods]
            for s in subs:
                yield s, []
            rest = [n for n in names if f"{target}.{n}" not in mods]
            if rest or not subs:
                yield target, rest
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == root:
                    yield a.name, []


def graph(mods) -> dict[str, set[str]]:
    g = {m: set() for m in mods}
    for m in mods:
        for target, _ in imports(mods, m):
            # importing a.b.c means importing its parents too; the edge that matters is the
            # module itself (a package __init__ importing its own submodules is no cycle)
            if target in mods and target != m and not target.startswith(m + "."):
                g[m].add(target)
    return g


def cycles(g) -> list[list[str]]:
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in g[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in g:
        if v not in index:
            strong(v)
    return out


def declared_layers(doc: Path = DOC) -> list[list[str]]:
    """The ``layers`` block of the architecture document: one layer a line, bottom first,
    ``name: member member ...`` (members are top-level modules or subpackages)."""
    text = doc.read_text(encoding="utf-8")
    m = re.search(r"```layers\n(.*?)```", text, re.S)
    assert m, f"{doc} has no ```layers block"
    return [line.split(":", 1)[1].split() for line in m.group(1).splitlines()
            if line.strip() and not line.lstrip().startswith("#")]


def _room(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def upward_imports(mods, layers) -> list[str]:
    """Imports that go from a layer to a later one (the package root is exempt: it is the
    public face and may gather from every layer)."""
    rank = {name: i for i, layer in enumerate(layers) for name in layer}
    bad = []
    for m in mods:
        a = _room(m)
        if a == "__init__":
            continue
        for target, names in imports(mods, m):
            b = _room(target)
            if b == "__init__" and set(names) <= {"__version__"}:
                continue  # a constant, not a layer
            if b == "__init__":
                bad.append(f"{m} imports the package root")
            elif rank.get(b, -1) > rank.get(a, len(layers)):
                bad.append(f"{m} -> {target}")
    return sorted(set(bad))


def unranked(mods, layers) -> list[str]:
    ranked = {name for layer in layers for name in layer}
    return sorted({_room(m) for m in mods} - ranked - {"__init__"})


def private_imports(mods) -> list[str]:
    bad = []
    for m in mods:
        for target, names in imports(mods, m):
            for n in names:
                if n.startswith("_") and not n.startswith("__") and target != m:
                    bad.append(f"{m} imports {target}.{n}")
    return bad


def private_reaches(mods) -> list[str]:
    """``x._name`` where ``x`` is not ``self``/``cls`` and ``_name`` is not defined in the
    module itself: a reach into another module's module or object."""
    bad = []
    for m, (path, _) in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        own = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                own.add(node.name)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                own.add(node.attr)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                own.add(node.id)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                own.add(node.target.id)
            elif (isinstance(node, ast.Call) and node.args[1:]
                  and isinstance(node.args[1], ast.Constant)
                  and getattr(node.func, "attr", getattr(node.func, "id", "")) in (
                      "__setattr__", "setattr")):
                own.add(node.args[1].value)
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and node.attr.startswith("_")
                    and not node.attr.startswith("__") and node.attr not in own
                    and node.attr not in _PUBLIC_UNDERSCORE
                    and not (isinstance(node.value, ast.Name)
                             and node.value.id in ("self", "cls"))):
                bad.append(f"{m}:{node.lineno}: {ast.unparse(node)}")
    return bad


MODS = modules(SRC)
LAYERS = declared_layers()


# Upward imports still allowed (none since the trade-off helpers moved to studies/). Exact,
# so a new one fails.
_KNOWN_UPWARD: list[str] = []


def test_layer_order():
    assert upward_imports(MODS, LAYERS) == _KNOWN_UPWARD


def test_every_room_has_a_layer():
    assert unranked(MODS, LAYERS) == []


def test_no_import_cycles():
    assert cycles(graph(MODS)) == []


def test_no_private_names_across_modules():
    assert private_imports(MODS) == []


def test_no_private_attribute_reaches():
    assert private_reaches(MODS) == []


def test_architecture_names_every_module():
    text = DOC.read_text(encoding="utf-8")
    missing = [m for m in MODS if m.count(".") >= 1
               and m.removeprefix("articss.") not in text and f"`{m}`" not in text]
    assert missing == []


def test_at_most_about_fifteen_rooms():
    """A reader finds an analysis from the top-level list: a few foundations and one
    subpackage per purpose."""
    rooms = {_room(m) for m in MODS}
    assert len(rooms) <= 20, sorted(rooms)


@pytest.mark.parametrize("mod", sorted(MODS))
def test_module_size(mod):
    """A module past ~800 lines usually holds two things: split it along the seam."""
    n = len(MODS[mod][0].read_text(encoding="utf-8").splitlines())
    assert n <= 850, f"{mod} has {n} lines"


# -- the checks fail on planted violations ---------------------------------------------------
def _tree(tmp_path, files: dict[str, str]) -> dict:
    for rel, text in files.items():
        p = tmp_path / "pkg" / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return modules(tmp_path / "pkg")


_LAYERS = [["base"], ["low"], ["high"]]


def test_a_planted_upward_import_is_caught(tmp_path):
    mods = _tree(tmp_path, {
        "__init__.py": "", "base.py": "", "low/__init__.py": "",
        "low/a.py": "def f():\n    from ..high.b import g  # lazy: still an arrow\n",
        "high/__init__.py": "", "high/b.py": "from ..low.a import f\nfrom .. import base\n",
    })
    assert upward_imports(mods, _LAYERS) == ["pkg.low.a -> pkg.high.b"]
    assert cycles(graph(mods)) == [["pkg.high.b", "pkg.low.a"]]


def test_a_planted_private_reach_is_caught(tmp_path):
    mods = _tree(tmp_path, {
        "__init__.py": "", "base.py": "class S:\n    def _band(self):\n        return 1\n",
        "low/__init__.py": "",
        "low/a.py": ("from ..base import _hidden\n\n"
                     "def f(spectrum):\n    return spectrum._band()\n"),
    })
    assert private_reaches(mods) == ["pkg.low.a:4: spectrum._band"]
    assert private_imports(mods) == ["pkg.low.a imports pkg.base._hidden"]


def test_a_room_outside_the_layers_is_caught(tmp_path):
    mods = _tree(tmp_path, {"__init__.py": "", "base.py": "", "stray.py": ""})
    assert unranked(mods, _LAYERS) == ["stray"]
