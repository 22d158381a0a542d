"""The kernel cache: keyed on every source a kernel depends on, so it never serves an old equation."""

import io
import math
import os
import pickle
import shutil
import subprocess
import sys
import textwrap

import pytest

from cryothermal import kernel_cache

ROOT = kernel_cache.ROOT


def _copy_package(tmp_path):
    dest = tmp_path / "pkg" / "cryothermal"
    shutil.copytree(ROOT, dest, ignore=shutil.ignore_patterns("__pycache__"))
    return dest


def _hashes(pkg_parent, names):
    code = ("import json, sys; from cryothermal import kernel_cache as k; "
            f"print(json.dumps({{n: k.dependency_hash(n) for n in {list(names)!r}}}))")
    env = dict(os.environ, PYTHONPATH=str(pkg_parent))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True)
    import json
    return json.loads(out.stdout)


def test_the_key_follows_the_sources_a_kernel_imports(tmp_path):
    """Editing osh_wall.py moves the keys of the OSH and everything that calls it, not the
    engine's; the same sources elsewhere on disk have the same keys (a copy shares the cache)."""
    names = ["plant.osh_wall", "plant.osh_kernel", "o2_line_kernel", "wiring_kernel",
             "plant.engine_kernel", "properties.kernels"]
    pkg = _copy_package(tmp_path)
    before = _hashes(pkg.parent, names)
    assert before == {n: kernel_cache.dependency_hash(n) for n in names}
    wall = pkg / "plant" / "osh_wall.py"
    wall.write_text(wall.read_text() + "\n# an edit\n")
    after = _hashes(pkg.parent, names)
    moved = {n for n in names if after[n] != before[n]}
    assert moved == {"plant.osh_wall", "plant.osh_kernel", "o2_line_kernel", "wiring_kernel"}


def test_dependencies_seen_through_every_import_form():
    deps = kernel_cache._node("wiring_kernel")[1]
    # "from .plant import co2_vessel_kernel as VK", "from . import o2_line_kernel as OL",
    # "from .properties.kernels import njit"
    assert {"plant.co2_vessel_kernel", "o2_line_kernel", "properties.kernels", "plant",
            "properties"} <= deps
    assert "kernel_cache" in kernel_cache._node("properties.kernels")[1]


def test_witnesses_are_compiled_modules():
    import importlib

    for name in kernel_cache.WITNESSES:
        mod = importlib.import_module(f"cryothermal.{name}")
        assert any(hasattr(f, "py_func") for f in vars(mod).values())   # numba dispatchers


def test_kernels_are_cached_in_their_keyed_folders(model, max_point):
    from cryothermal.plant import osh_kernel
    path = osh_kernel.solve.stats.cache_path
    assert path == str(kernel_cache.cache_dir("plant.osh_kernel"))
    assert kernel_cache.cached()


def test_warm_cache_is_silent_and_announced_once(model, max_point, monkeypatch):
    monkeypatch.setattr(kernel_cache, "_SAID", [False])
    out = io.StringIO()
    assert kernel_cache.warm_up(stream=out, progress="always") == 0
    assert out.getvalue() == ""
    monkeypatch.setattr(kernel_cache, "cached", lambda: False)
    calls = []
    monkeypatch.setattr(kernel_cache, "warm_up", lambda *a, **k: calls.append(1))
    monkeypatch.setattr(kernel_cache, "_SAID", [False])
    kernel_cache.announce()
    kernel_cache.announce()
    assert calls == [1]


_RHS = textwrap.dedent("""
    import pickle, sys
    import cryothermal as ct
    from cryothermal.wiring_kernel import CompiledRHS
    x, u = pickle.load(open(sys.argv[1], "rb"))
    model = ct.CryothermalModel(ct.design_case(), "tables")
    y = CompiledRHS.for_model(model)(x, u, None)[0]
    a = model.evaluate(x, u)
    print(repr(float(y[5])), repr(float(a["dxdt"][5])), repr(float(a["C_rc"])))
""")


def _dn_c(pkg, state):
    env = dict(os.environ, PYTHONPATH=str(pkg.parent))
    script = pkg.parent / "rhs.py"
    script.write_text(_RHS)
    out = subprocess.run([sys.executable, str(script), str(state)], env=env, capture_output=True,
                         text=True, timeout=3600)
    assert out.returncode == 0, out.stderr[-2000:]
    return [float(v) for v in out.stdout.split()]


def test_an_edited_block_kernel_reaches_the_whole_right_hand_side(tmp_path, params, max_point):
    """The stale-cache case: the compressor's shaft work x1.01 in its kernel only.  A run of the
    unedited copy first (as a user's earlier run), then the edit: the compiled right-hand
    side must see the new shaft torque, C_rc x1.01, in dn_c/dt = 60/(2 pi J_c) (C_mc - C_rc)."""
    pkg = _copy_package(tmp_path)
    state = tmp_path / "state.pickle"
    state.write_bytes(pickle.dumps((max_point.x, max_point.inputs)))
    dn0, dn0_py, C_rc = _dn_c(pkg, state)
    assert dn0 == pytest.approx(dn0_py, abs=1e-9)
    kern = pkg / "plant" / "compressor_kernel.py"
    text = kern.read_text()
    line = "    P_shaft = m_de * ((h_2 - h_in) + (h_out - h_ic)) / eta_mech\n"
    assert text.count(line) == 1
    kern.write_text(text.replace(line, line.rstrip("\n") + " * 1.01\n"))
    dn1, _, _ = _dn_c(pkg, state)
    expected = dn0 - 60.0 / (2.0 * math.pi * params.compressor.J_c) * 0.01 * C_rc
    assert abs(dn1 - expected) <= 1e-9 * abs(expected - dn0)


def test_a_wheels_kernels_seed_the_users_cache(tmp_path, monkeypatch):
    """The folders a wheel carries (setup.py) are copied into a cold user cache when they hold
    the current sources' kernels; another version's folder is not, nor a folder already there."""
    monkeypatch.setenv("CRYOTHERMAL_KERNEL_CACHE", str(tmp_path / "user"))
    bundled = tmp_path / "bundled"
    mod = "plant.osh_kernel"
    current = bundled / mod / kernel_cache.dependency_hash(mod)
    current.mkdir(parents=True)
    (current / "solve-1.py311.nbi").write_bytes(b"index")
    stale = bundled / "plant.compressor_kernel" / "0123456789abcdef0123"
    stale.mkdir(parents=True)
    (stale / "step-1.py311.nbi").write_bytes(b"old")
    (bundled / "not_a_module").mkdir()
    assert kernel_cache.seed(bundled) == 1
    copied = kernel_cache.cache_dir(mod) / "solve-1.py311.nbi"
    assert copied.read_bytes() == b"index"
    assert not kernel_cache.cache_dir("plant.compressor_kernel").exists()
    copied.write_bytes(b"the user's own")
    assert kernel_cache.seed(bundled) == 0  # a folder there is never overwritten
    assert copied.read_bytes() == b"the user's own"


def test_a_source_tree_compiles_for_the_host_cpu():
    """Only a package that carries kernels switches numba to its generic CPU."""
    code = ("import os, cryothermal.properties.kernels, cryothermal.kernel_cache as k; "
            "print(k.BUNDLED.is_dir(), os.environ.get('NUMBA_CPU_NAME'))")
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_CPU")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         check=True).stdout.split()
    assert out == ["False", "None"]
