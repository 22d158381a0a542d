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
    (sub / f"{kernel_cache.WITNESS}.rhs-10.py311.nbi").write_bytes(b"")
    out = io.StringIO()
    assert kernel_cache.note_first_use(out) is False
    assert out.getvalue() == ""


def test_witness_is_a_compiled_module():
    import importlib

    mod = importlib.import_module(f"cryothermal.{kernel_cache.WITNESS}")
    assert hasattr(mod, "rhs")
