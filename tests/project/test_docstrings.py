"""Every public function of articss carries a numpydoc docstring (python-control's habit):
a Parameters section that documents every argument, and a Returns section when it returns a
value. Public methods of public classes are held to the same rule, and every module, those of
subpackages included, has a docstring."""

import importlib
import inspect
import pkgutil
import re
import warnings

import pytest

import articss

# Every module, those of subpackages included (``cli.common``, ``report.page`` ...).
MODULES = sorted(
    m.name.removeprefix("articss.") for m in pkgutil.walk_packages(articss.__path__, "articss.")
    if not m.name.rsplit(".", 1)[-1].startswith("_")
)


def _import(name):
    with warnings.catch_warnings():  # deprecated aliases (articss.cli_vertical) are modules too
        warnings.simplefilter("ignore", FutureWarning)
        return importlib.import_module(f"articss.{name}")


def _public_callables():
    seen = set()
    for name in MODULES:
        mod = _import(name)
        for attr in getattr(mod, "__all__", []):
            obj = getattr(mod, attr)
            if getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj):
                items = [(f"{name}.{attr}", obj)]
            elif inspect.isclass(obj):
                items = [(f"{name}.{attr}.{k}", v) for k, v in vars(obj).items()
                         if not k.startswith("_") and inspect.isfunction(v)]
            else:
                items = []
            for key, func in items:
                if key not in seen:
                    seen.add(key)
                    yield key, func


FUNCS = list(_public_callables())


def _documented(doc: str) -> set[str]:
    """Argument names listed in the Parameters section (``a, b : float`` lists two)."""
    m = re.search(r"Parameters\n-+\n(.*?)(?=\n[A-Z][A-Za-z ]+\n-{3,}\n|\Z)", doc, re.S)
    names = set()
    for line in (m.group(1).splitlines() if m else []):
        if line and not line.startswith(" "):
            for part in line.split(" : ")[0].split(","):
                names.add(part.strip().lstrip("*"))
    return names


@pytest.mark.parametrize("name, func", FUNCS, ids=[n for n, _ in FUNCS])
def test_numpydoc_sections(name, func):
    doc = inspect.getdoc(func)
    assert doc, f"{name} has no docstring"
    params = [p.name for p in inspect.signature(func).parameters.values()
              if p.name not in ("self", "cls")]
    if params:
        assert "Parameters\n----------" in doc, f"{name}: no Parameters section"
        missing = [p for p in params if p not in _documented(doc)]
        assert not missing, f"{name}: arguments not documented: {missing}"
    src = inspect.getsource(func)
    signature_line = src.split(")", 1)[1].split(":", 1)[0] if ")" in src else ""
    if re.search(r"\breturn \S", src) and "-> None" not in signature_line:
        assert "Returns\n-------" in doc or "Yields\n------" in doc, f"{name}: no Returns section"


def test_every_module_is_documented():
    for name in MODULES:
        mod = _import(name)
        assert mod.__doc__ and len(mod.__doc__.strip()) > 20, f"articss.{name} has no docstring"
