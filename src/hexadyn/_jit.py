"""The numba decorators of every compiled module in one place, with a fallback that keeps
the modules importable without numba (doctest collection, the numpy path); the compiled
functions are never called then.

* ``jit`` — ``numba.njit(cache=True, nogil=True)``: entry points called from Python;
* ``ijit`` — the same without a CPython wrapper: internal helpers (shorter cold compile);
* ``pjit`` — ``parallel=True`` kernels using ``prange``;
* ``jit_sig(signature)`` — an eagerly typed entry point (one compiled signature).
"""

from __future__ import annotations

try:
    import numba as nb

    HAVE_NUMBA = True
    jit = nb.njit(cache=True, nogil=True)
    ijit = nb.njit(cache=True, nogil=True, no_cpython_wrapper=True)
    pjit = nb.njit(cache=True, parallel=True, nogil=True)
    prange = nb.prange

    def jit_sig(signature):
        return nb.njit(signature, cache=True, nogil=True)

except ImportError:  # importable without numba; never called then
    nb = None
    HAVE_NUMBA = False

    def jit(f):
        return f

    ijit = pjit = jit
    prange = range

    def jit_sig(signature):
        return jit


__all__ = ["HAVE_NUMBA", "ijit", "jit", "jit_sig", "nb", "pjit", "prange"]
