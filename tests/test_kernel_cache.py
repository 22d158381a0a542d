"""The first-run note of the compiled kernels: printed when numba's cache lacks them, not after."""

import io

from cryothermal import kernel_cache


def test_note_printed_without_cache_and_not_with_it(tmp_path, monkeypatch):
    monkeypatch.setattr(kernel_cache, "_cache_dirs", lambda: [tmp_path / "missing", tmp_path])
    out = io.StringIO()
    assert kernel_cache.note_first_use(out) is True
    assert "compiling" in out.getvalue()
    sub = tmp_path / "deep" / "folder"
    sub.mkdir(parents=True)
    for _, mod in kernel_cache.WITNESSES:
        (sub / f"{mod}.solve-10.py311.nbi").write_bytes(b"")
    out = io.StringIO()
    assert kernel_cache.note_first_use(out) is False
    assert out.getvalue() == ""


def test_witnesses_are_compiled_modules():
    import importlib

    for sub, name in kernel_cache.WITNESSES:
        mod = importlib.import_module(f"cryothermal.{sub}.{name}")
        assert any(hasattr(f, "py_func") for f in vars(mod).values())   # numba dispatchers


def test_announced_once_and_only_when_asked(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(kernel_cache, "_cache_dirs", lambda: [tmp_path])
    monkeypatch.setattr(kernel_cache, "ANNOUNCE", [False])
    monkeypatch.setattr(kernel_cache, "_SAID", [False])
    kernel_cache.announce()
    assert capsys.readouterr().err == ""          # the Python API: silent
    kernel_cache.ANNOUNCE[0] = True               # the command line
    kernel_cache.announce()
    kernel_cache.announce()
    assert capsys.readouterr().err.count("compiling") == 1
