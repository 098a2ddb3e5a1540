"""The numba decorators of every compiled kernel in one place.

* ``jit`` — ``numba.njit(cache=True, nogil=True)``: entry points called from Python;
* ``ijit`` — the same without a CPython wrapper: internal helpers (shorter cold compile);
* ``pjit`` — ``parallel=True`` kernels using ``prange``;
* ``jit_sig(signature)`` — an eagerly typed entry point (one compiled signature).

With ``NUMBA_DISABLE_JIT=1`` in the environment numba returns the plain Python functions,
so the same source runs uncompiled (debugging, coverage); the test suite runs a sample of
itself that way.

Every kernel's on-disk cache (``__pycache__/*.nbi`` index and ``*.nbc`` data files, or
under ``NUMBA_CACHE_DIR``) is read through :class:`RecoveringCache`: an entry that cannot
be read back (a truncated or corrupt file) is discarded and the kernel recompiled, with one
:class:`CacheRecoveredWarning` per process, instead of failing every call (docs/guarantees.md).
Processes that share the cache (pytest-xdist workers, Dask workers) read and write entries
under a file lock, so that two of them saving new signatures of one kernel at once cannot
give both the same data file.
"""

from __future__ import annotations

import contextlib
import os
import threading
import warnings

import numba as nb
from numba.core import typeinfer
from numba.core.caching import FunctionCache

HAVE_NUMBA = True
prange = nb.prange


class CacheRecoveredWarning(UserWarning):
    """A compiled kernel's cache entry was unreadable; it was discarded and recompiled."""


_warned = False


class _Depth(threading.local):
    value = 0


#: how deep this thread is in cache-locked sections (the lock is taken once per thread)
_lock_depth = _Depth()


class RecoveringCache(FunctionCache):
    """numba's per-function cache, which treats an unreadable entry as a cache miss.

    numba raises whatever unpickling a damaged index or data file raises (``EOFError`` for
    a truncated file) from every call of the kernel. Here the entry's index file is removed,
    so that numba compiles the kernel again and writes a fresh entry, and one
    :class:`CacheRecoveredWarning` names the file (once per process).
    """

    #: the lock file of a cache folder (one per folder, beside the index files)
    LOCK_NAME = "hexadyn-numba-cache.lock"

    @contextlib.contextmanager
    def _locked(self, exclusive: bool):
        """Hold the cache folder's lock: exclusive while saving an entry (numba reads the
        index, picks the first free data-file number and writes both), shared while
        loading one; no lock where the folder or ``fcntl`` (POSIX) is unavailable."""
        if _lock_depth.value:  # this thread holds it already (a nested load or save)
            yield
            return
        try:
            import fcntl

            fh = open(os.path.join(self._cache_path, self.LOCK_NAME), "a+b")
        except (ImportError, OSError):
            yield
            return
        with fh:
            try:
                fcntl.flock(fh, fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH)
            except OSError:  # a file system without locks
                pass
            _lock_depth.value += 1
            try:
                yield  # closing the file releases the lock
            finally:
                _lock_depth.value -= 1

    def save_overload(self, sig, data):
        with self._locked(exclusive=True):
            return super().save_overload(sig, data)

    def load_overload(self, sig, target_context):
        try:
            with self._locked(exclusive=False):
                return super().load_overload(sig, target_context)
        except Exception as exc:  # any damage of the files: recompile rather than fail
            index = self._cache_file._index_path
            try:
                os.remove(index)
            except OSError:
                pass
            global _warned
            if not _warned:
                _warned = True
                warnings.warn(
                    f"hexadyn: the compiled-kernel cache entry {index} was unreadable "
                    f"({type(exc).__name__}: {exc}); discarded it and recompiling "
                    "(said once per process)",
                    CacheRecoveredWarning,
                    stacklevel=2,
                )
            return None


def _compiler(signature=None, **options):
    """A decorator: ``numba.njit(**options)`` with a :class:`RecoveringCache`, compiled
    eagerly for ``signature`` when one is given (what ``numba.njit(signature)`` does)."""

    def decorate(func):
        disp = nb.njit(**options)(func)
        if not isinstance(disp, nb.core.dispatcher.Dispatcher):  # NUMBA_DISABLE_JIT=1
            return disp
        disp._cache = RecoveringCache(disp.py_func)  # what Dispatcher.enable_caching does
        if signature is not None:
            with typeinfer.register_dispatcher(disp):
                disp.compile(signature)
            disp.disable_compile()
        return disp

    return decorate


jit = _compiler(nogil=True)
ijit = _compiler(nogil=True, no_cpython_wrapper=True)
pjit = _compiler(parallel=True, nogil=True)


def jit_sig(signature):
    """``numba.njit(signature, cache=True, nogil=True)``, with the recovering cache."""
    return _compiler(signature, nogil=True)


__all__ = [
    "HAVE_NUMBA",
    "CacheRecoveredWarning",
    "RecoveringCache",
    "ijit",
    "jit",
    "jit_sig",
    "nb",
    "pjit",
    "prange",
]
