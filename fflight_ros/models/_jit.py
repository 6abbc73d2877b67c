"""Optional numba compilation of the hot numeric kernels.

The rigid-body derivative runs four times per tick per aircraft; in plain Python its
~200 float operations cost ~10 us, compiled ~0.1 us. Kernels are compiled (cached on
disk) when numba imports and ``FFLIGHT_JIT`` is not ``0``; otherwise they run as the
plain Python they are written in, with identical results. No fastmath: results stay
bit-for-bit reproducible.
"""
from __future__ import annotations

import os

try:
    import numba
except ImportError:  # pragma: no cover - numba is pinned; this keeps the code usable without it
    numba = None

__all__ = ["ENABLED", "njit"]

ENABLED = numba is not None and os.environ.get("FFLIGHT_JIT", "1") != "0"


def njit(fn):
    """Compile ``fn`` in nopython mode (cached) if the JIT is enabled, else return it unchanged."""
    if not ENABLED:
        return fn
    return numba.njit(cache=True, nogil=True)(fn)
