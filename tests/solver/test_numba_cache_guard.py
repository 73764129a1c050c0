"""The numba cache guard (solver/__init__.py): when the kernel modules change it drops this
package's cache entries wherever numba keeps them, a NUMBA_CACHE_DIR too (issue 38: entries
left there ran the old code of the modules a change had not touched)."""

from pathlib import Path

import numba
from numba.core.caching import _CacheLocator

import tirerr_cli.solver as solver

HERE = Path(solver.__file__).parent


def test_the_folder_under_numba_cache_dir_is_the_one_numba_uses(monkeypatch, tmp_path):
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    dirs = solver._numba_cache_dirs(HERE)
    assert dirs[0] == HERE / "__pycache__"
    # numba's own naming of the folder it caches a source file's functions in
    assert dirs[1] == tmp_path / _CacheLocator.get_suitable_cache_subpath(str(HERE / "hex8.py"))
    monkeypatch.setattr(numba.config, "CACHE_DIR", "")
    assert solver._numba_cache_dirs(HERE) == [HERE / "__pycache__"]


def test_stale_entries_under_numba_cache_dir_are_dropped_and_fresh_ones_kept(monkeypatch, tmp_path):
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    d = solver._numba_cache_dirs(HERE)[1]
    d.mkdir(parents=True)
    stale = [d / "hex8.hex_forces-222.py311.nbi", d / "hex8.hex_forces-222.py311.1.nbc"]
    for f in stale:
        f.write_bytes(b"compiled from other sources")
    (d / "tirerr_solver_sources.sha256").write_text("the digest of other sources")
    solver._numba_cache_guard()
    assert not any(f.exists() for f in stale)
    # the stamp is this checkout's now: what numba writes after it stays
    stale[0].write_bytes(b"compiled from these sources")
    solver._numba_cache_guard()
    assert stale[0].exists()
