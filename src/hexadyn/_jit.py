"""The numba decorators of every compiled kernel in one place.

* ``jit`` — ``numba.njit(cache=True, nogil=True)``: entry points called from Python;
* ``ijit`` — the same without a CPython wrapper: internal helpers (shorter cold compile);
* ``pjit`` — ``parallel=True`` kernels using ``prange``;
* ``jit_sig(signature)`` — an eagerly typed entry point (one compiled signature).

With ``NUMBA_DISABLE_JIT=1`` in the environment numba returns the plain Python functions,
so the same source runs uncompiled (debugging, coverage); the test suite runs a sample of
itself that way.
"""

from __future__ import annotations

import numba as nb

HAVE_NUMBA = True
jit = nb.njit(cache=True, nogil=True)
ijit = nb.njit(cache=True, nogil=True, no_cpython_wrapper=True)
pjit = nb.njit(cache=True, parallel=True, nogil=True)
prange = nb.prange


def jit_sig(signature):
    """``numba.njit(signature, cache=True, nogil=True)``."""
    return nb.njit(signature, cache=True, nogil=True)


__all__ = ["HAVE_NUMBA", "ijit", "jit", "jit_sig", "nb", "pjit", "prange"]
