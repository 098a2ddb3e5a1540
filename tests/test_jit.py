"""The compiled kernels' cache survives damaged files (hexadyn._jit.RecoveringCache)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"

# hexadyn._jit loaded by itself (importing the package would compile every kernel anew
# into the empty cache folder)
KERNEL = textwrap.dedent(
    f"""
    import importlib.util

    spec = importlib.util.spec_from_file_location("hexadyn_jit", {str(SRC / "hexadyn" / "_jit.py")!r})
    _jit = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(_jit)
    jit, jit_sig, nb = _jit.jit, _jit.jit_sig, _jit.nb

    @jit
    def twice(x):
        return 2.0 * x

    @jit_sig(nb.float64(nb.float64))
    def thrice(x):
        return 3.0 * x
    """
)

RUN = "import kernel_mod; print(kernel_mod.twice(1.5), kernel_mod.thrice(1.5))"


def _run(folder: Path, cache: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(folder))
    env.pop("NUMBA_DISABLE_JIT", None)
    return subprocess.run(
        [sys.executable, "-c", RUN], env=env, capture_output=True, text=True, timeout=300
    )


@pytest.mark.parametrize("damaged", ["nbi", "nbc"])
def test_a_truncated_cache_file_is_discarded_and_recompiled(tmp_path, damaged):
    (tmp_path / "kernel_mod.py").write_text(KERNEL)
    cache = tmp_path / "cache"
    first = _run(tmp_path, cache)
    assert first.returncode == 0, first.stderr
    assert first.stdout.split() == ["3.0", "4.5"]
    files = sorted(cache.rglob(f"*.{damaged}"))
    assert len(files) == 2  # one entry per kernel
    for f in files:  # cut every entry mid-file, as a full disk or a killed copy leaves it
        f.write_bytes(f.read_bytes()[: max(1, f.stat().st_size // 3)])
    second = _run(tmp_path, cache)
    assert second.returncode == 0, second.stderr
    assert second.stdout.split() == ["3.0", "4.5"]
    assert second.stderr.count("CacheRecoveredWarning") == 1  # said once, not per kernel
    assert "was unreadable" in second.stderr and "recompiling" in second.stderr
    third = _run(tmp_path, cache)  # the fresh entries load silently
    assert third.returncode == 0 and third.stdout.split() == ["3.0", "4.5"]
    assert "CacheRecoveredWarning" not in third.stderr


@pytest.mark.skipif(sys.platform == "win32", reason="the cache lock uses fcntl (POSIX)")
def test_a_new_entry_is_saved_only_under_the_cache_lock(tmp_path):
    """Another process reading the cache folder (its shared lock, emulated by a thread's
    own flock) lets a kernel look up its entry but keeps the freshly compiled kernel from
    writing one until it lets go: two processes can then not pick the same data file for
    two signatures of one kernel, nor read an index whose data file is not written yet."""
    import fcntl
    import importlib.util
    import threading
    import time

    from hexadyn._jit import RecoveringCache

    if os.environ.get("NUMBA_DISABLE_JIT") == "1":
        pytest.skip("nothing is compiled without the JIT")
    name = f"locked_kernel_{os.getpid()}"
    (tmp_path / f"{name}.py").write_text(
        "from hexadyn._jit import jit\n\n@jit\ndef twice(x):\n    return 2.0 * x\n"
    )
    spec = importlib.util.spec_from_file_location(name, tmp_path / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    disp = mod.twice
    folder = Path(disp._cache._cache_path)
    holder = open(folder / RecoveringCache.LOCK_NAME, "a+b")
    fcntl.flock(holder, fcntl.LOCK_SH)  # "the other process" is reading
    result = []
    caller = threading.Thread(target=lambda: result.append(disp(1.5)))
    caller.start()
    try:
        deadline = time.monotonic() + 120
        while not disp.overloads and time.monotonic() < deadline:  # compiled, then saved
            time.sleep(0.02)
        assert disp.overloads, "the kernel did not compile"
        time.sleep(0.3)
        assert caller.is_alive() and not list(folder.glob(f"{name}*.nbi"))  # waits to save
    finally:
        holder.close()  # lets go
    caller.join(60)
    assert result == [3.0]
    assert len(list(folder.glob(f"{name}*.nbi"))) == 1
