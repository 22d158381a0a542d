"""Where numba keeps the compiled plant kernels, keyed so that a cache can never serve an old equation.

numba's own cache checks the source file of the compiled function only: a kernel that
calls a function of another module keeps its machine code when that other module
changes, and so computes with the old equation.  This module replaces numba's choice of
cache folder, for the functions of this package only, by one keyed on the *contents* of
the function's module and of every module of the package it imports, directly or not
(:func:`dependency_hash`), and on the versions of numba, llvmlite and Python.  A change
of any source a compiled function depends on therefore lands in a new folder: nothing
stale is read, and the old folder is simply not used again.  Keyed on contents, not on
paths, the cache is shared by every copy of the same sources (an editable tree, an
installed wheel, an FMU's host).

Folder: ``$CRYOTHERMAL_KERNEL_CACHE`` if set, else ``$NUMBA_CACHE_DIR/cryothermal`` if
that is set, else ``$XDG_CACHE_HOME/cryothermal/kernels`` (``~/.cache`` by default); a
folder that cannot be written falls back to numba's own locators.
:func:`install` must run before the first ``@njit(cache=True)`` of the package
(:mod:`cryothermal.properties.kernels` does it).

The first use of a fresh cache compiles the kernels; :func:`announce` says so where it
happens (command line, Python API, FMU), and ``cryothermal warm-up`` does it ahead.

A built wheel carries them (:data:`BUNDLED`: ``setup.py`` runs ``cryothermal warm-up`` into
it, for numba's ``generic`` CPU, i.e. any x86-64): an installed wheel then compiles for that
CPU too (numba's ``NUMBA_CPU_NAME`` set to ``generic`` unless the user has set it; a
compiled right-hand side and a stationary point are as fast as the host build's,
``benchmarks/README.md``), and :func:`install` copies the carried folders of the current
sources into the user's cache, so nothing compiles at the first use.  A tree without them
(a checkout, an editable install) compiles for the host CPU, as numba does by default.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
from functools import cache
from pathlib import Path

#: the package's root folder
ROOT = Path(__file__).resolve().parent
PACKAGE = ROOT.name
#: the kernels a built wheel carries, compiled for numba's generic CPU (``setup.py``)
BUNDLED = ROOT / "_kernels"
#: kernels every computing command calls, whose cache entries stand for all of them
#: (module names inside the package)
WITNESSES = ("plant.osh_kernel", "plant.compressor_kernel", "plant.evaporator_kernel",
             "wiring_kernel")
NOTE = ("cryothermal: first use: compiling the plant's numba kernels once (about {} of CPU on "
        "a 2-core machine); later runs load them from the cache")

#: the module-level imports ``from .x import a, b`` / ``from .x import (a, b)`` / ``import
#: cryothermal.x`` (at column 0: an import inside a function runs after the module is compiled
#: against and cannot change what a kernel captured; the package has no other intra-package
#: imports below module level)
_FROM = re.compile(r"^from[ \t]+(\.+)([\w.]*)[ \t]+import[ \t]+(?:\(([^)]*)\)|([^\n#]*))", re.M)
_ABS = re.compile(r"^(?:from|import)[ \t]+" + PACKAGE + r"\.([\w.]+)", re.M)


def base_dir() -> Path:
    """The folder under which the kernels' caches live (see the module's text)."""
    if os.environ.get("CRYOTHERMAL_KERNEL_CACHE"):
        return Path(os.environ["CRYOTHERMAL_KERNEL_CACHE"])
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"]) / PACKAGE
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / PACKAGE / "kernels"


def _module_file(name: str) -> Path | None:
    """The source file of module `name` of the package ("plant.osh"), or None."""
    p = ROOT.joinpath(*name.split("."))
    if p.with_suffix(".py").is_file():
        return p.with_suffix(".py")
    if (p / "__init__.py").is_file():
        return p / "__init__.py"
    return None


def _imports(name: str, text: str) -> set[str]:
    """The package's modules that module `name` (its source `text`) imports."""
    f = _module_file(name)
    here = name.split(".") if f is not None and f.name == "__init__.py" else name.split(".")[:-1]
    bases = list(_ABS.findall(text))
    for dots, mod, grouped, plain in _FROM.findall(text):
        up = here[:len(here) - (len(dots) - 1)]
        base = ".".join([*up, *mod.split(".")] if mod else up)
        bases.append(base)
        for item in (grouped or plain).split(","):
            words = item.split()
            if words:
                bases.append(f"{base}.{words[0]}" if base else words[0])
    out = set()
    for b in bases:
        parts = b.split(".")
        # the module itself and every package on its way (their __init__ runs)
        for k in range(1, len(parts) + 1):
            m = ".".join(parts[:k])
            if m and _module_file(m) is not None:
                out.add(m)
    out.discard(name)
    return out


@cache
def _node(name: str) -> tuple[bytes, frozenset]:
    """Module `name`'s source bytes and the package's modules it imports."""
    f = _module_file(name)
    if f is None:
        return b"", frozenset()
    data = f.read_bytes()
    return data, frozenset(_imports(name, data.decode("utf-8", "replace")))


def dependency_hash(name: str) -> str:
    """A hash of module `name`'s source and of every package module it imports, transitively,
    with the numba, llvmlite and Python versions: the key of its compiled code.

    This module itself is left out: it decides where code is cached, not what is compiled.
    """
    import llvmlite
    import numba
    seen, todo = set(), [name]
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo.extend(_node(m)[1] - {"kernel_cache"})
    h = hashlib.sha256(f"numba {numba.__version__} llvmlite {llvmlite.__version__} "
                       f"python {sys.version}".encode())
    for m in sorted(seen):
        h.update(m.encode() + b"\0" + _node(m)[0] + b"\0")
    return h.hexdigest()[:20]


def module_name(py_file: str | os.PathLike) -> str | None:
    """The package module of source file `py_file`, or None when it is not the package's."""
    try:
        rel = Path(py_file).resolve().relative_to(ROOT)
    except ValueError:
        return None
    rel = rel.with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def cache_dir(name: str) -> Path:
    """The cache folder of the compiled functions of module `name` ("plant.osh_kernel")."""
    return base_dir() / name / dependency_hash(name)


def install() -> None:
    """Put the package's locator first in numba's list (once); a no-op without numba.

    With the kernels a wheel carries (:data:`BUNDLED`), numba compiles for its generic CPU
    (the carried kernels' target) and the carried folders of the current sources seed the
    user's cache (:func:`seed`)."""
    portable = BUNDLED.is_dir() and "NUMBA_CPU_NAME" not in os.environ
    if portable:
        os.environ["NUMBA_CPU_NAME"] = "generic"
        os.environ.setdefault("NUMBA_CPU_FEATURES", "")
    try:
        from numba.core import caching, config
    except ImportError:  # pragma: no cover - numba is a dependency
        return
    if portable and config.CPU_NAME != "generic":
        config.reload_config()  # numba imported before the package: read the two again
    cls = _locator_class(caching)
    if cls not in caching.CacheImpl._locator_classes:
        caching.CacheImpl._locator_classes.insert(0, cls)
        seed()


def seed(bundled: Path = BUNDLED) -> int:
    """Copy the folders of `bundled` (a cache of :func:`bundle`'s layout) that hold the current
    sources' kernels into the user's cache where it lacks them; the number copied.

    Folders of other sources (another version's) are left: their hash is not the current one.
    A cache that cannot be written is left as it is (the kernels then compile as usual)."""
    import shutil
    n = 0
    for mod in (sorted(bundled.iterdir()) if bundled.is_dir() else ()):
        if _module_file(mod.name) is None:
            continue
        src, dest = mod / dependency_hash(mod.name), cache_dir(mod.name)
        if src.is_dir() and not dest.exists():
            try:
                shutil.copytree(src, dest)
            except OSError:
                shutil.rmtree(dest, ignore_errors=True)
                return n
            n += 1
    return n


@cache
def _locator_class(caching):
    class PlantCacheLocator(caching._CacheLocator):
        """numba cache locator of the package's kernels: a folder per module and dependency hash."""

        def __init__(self, py_func, py_file, name):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            self._path = str(cache_dir(name))
            self._stamp = dependency_hash(name)

        def get_cache_path(self):
            return self._path

        def get_source_stamp(self):
            return self._stamp

        def get_disambiguator(self):
            return str(self._lineno)

        @classmethod
        def from_function(cls, py_func, py_file):
            name = module_name(py_file)
            if name is None:
                return None
            self = cls(py_func, py_file, name)
            try:
                self.ensure_cache_path()
            except OSError:
                return None
            return self

    return PlantCacheLocator


#: the folder of an FMU's resources that carries the kernels' cache (:func:`bundle`)
BUNDLE = "cryothermal_kernel_cache"


def bundle(dest: str | os.PathLike) -> Path:
    """Copy the cache folders of the current sources into `dest`/:data:`BUNDLE` (an FMU's
    resources): its host then loads the kernels instead of compiling them (:func:`use_bundle`)."""
    import shutil
    out = Path(dest) / BUNDLE
    base = base_dir()
    for mod in (base.iterdir() if base.is_dir() else ()):
        src = cache_dir(mod.name) if _module_file(mod.name) is not None else None
        if src is not None and src.is_dir():
            shutil.copytree(src, out / mod.name / src.name, dirs_exist_ok=True)
    return out


def use_bundle(folder: str | os.PathLike) -> bool:
    """Use the bundled cache `folder` (:func:`bundle`) when the user's cache is cold and no
    folder was chosen by ``CRYOTHERMAL_KERNEL_CACHE``; call it before the kernels are imported.
    Returns whether it did."""
    folder = Path(folder)
    if os.environ.get("CRYOTHERMAL_KERNEL_CACHE") or not folder.is_dir() or cached():
        return False
    os.environ["CRYOTHERMAL_KERNEL_CACHE"] = str(folder)
    return True


def cached() -> bool:
    """True when every module of :data:`WITNESSES` has compiled code in its cache folder."""
    return all(next(cache_dir(m).glob("*.nbi"), None) is not None for m in WITNESSES)


#: False switches the first-use compile off where it would start by itself (a model built
#: on the tables with a cold cache); ``cryothermal warm-up`` and :func:`warm_up` still run it
ANNOUNCE = [True]
_SAID = [False]
#: what a cold compile takes on a 2-core machine, as the note says it: 80 s for a cold
#: ``cryothermal warm-up``, 80-95 s of CPU for a first point or report (``benchmarks/README.md``)
ESTIMATE = "90 s"


def warm_up(progress: bool | str | None = None, stream=None, force: bool = False) -> int:
    """Compile every kernel of a stationary point and of the integrators' right-hand side.

    Runs the design case's maximum-power point, the compiled right-hand side and a time
    series row on the property tables, which compiles (or loads from the cache) every
    kernel those paths call.  A cold cache is announced on `stream` (stderr) with
    :data:`NOTE` and, on a terminal or in Jupyter (`progress` "auto"), a bar counting the
    functions compiled.

    Parameters
    ----------
    progress : bool or {"auto", "always", "never"}, optional
        Draw the bar (default "auto": only on a terminal or in a notebook).
    stream : file, optional
        Where the note and the bar go (stderr).
    force : bool
        Run even when the cache is already warm (loads what is cached).

    Returns
    -------
    int
        The number of functions compiled (0 when everything came from the cache).
    """
    import time

    stream = stream or sys.stderr
    _SAID[0] = True
    if cached() and not force:
        return 0
    from numba.core import event

    from .progress import ProgressBar
    cold = not cached()
    if cold:
        print(NOTE.format(ESTIMATE), file=stream, flush=True)
    bar = ProgressBar(EXPECTED_FUNCTIONS, "compiling kernels", progress if cold else False, stream)
    count = [0]

    class Counter(event.Listener):
        """Counts the functions numba compiles (a cache hit is no compile event)."""

        def on_start(self, ev):
            pass

        def on_end(self, ev):
            count[0] += 1
            bar.update()

    listener = Counter()
    t0 = time.perf_counter()
    event.register("numba:compile", listener)
    try:
        _run_kernels()
    finally:
        event.unregister("numba:compile", listener)
        bar.close()
    if count[0]:
        print(f"cryothermal: compiled {count[0]} kernel functions in "
              f"{time.perf_counter() - t0:.0f} s (cached in {base_dir()})", file=stream, flush=True)
    return count[0]


#: the bar's total: a cold :func:`warm_up` of this version compiled 299 functions (numba
#: 0.68.1); another count only makes the bar end short of or past its total
EXPECTED_FUNCTIONS = 299


def _run_kernels() -> None:
    """The design case's maximum-power point, right-hand side and one row on the tables."""
    from . import design_case
    from .model import CryothermalModel
    from .o2_line import WARM_KEYS
    from .solvers.stationary import solve_stationary
    from .studies.design_points import operating_range
    from .wiring_kernel import CompiledRHS

    params = design_case()
    model = CryothermalModel(params, "tables")
    d = operating_range(params)["max_power"]
    r = solve_stationary(model, d["n"], d["C_r"])
    a = model.evaluate(r.x, r.inputs)
    warm = {k: a[k] for k in WARM_KEYS}
    rhs = CompiledRHS.for_model(model)
    if rhs is not None:
        rhs(r.x, r.inputs, warm)
        rhs.auxiliaries(model, r.x, r.inputs, warm)


def announce() -> None:
    """The first-use compile, announced, once a process (unless :data:`ANNOUNCE` is off).

    Called when a model is built on the property tables, i.e. just before the kernels are
    first needed, so a command refused for a bad input before that never compiles or
    prints anything.  With a warm cache it costs one look at the cache folders.
    """
    if ANNOUNCE[0] and not _SAID[0]:
        _SAID[0] = True
        warm_up()
