"""Exact discretisation of a continuous linear system for an input held over the tick (zero-order hold).

The matrix exponential of the augmented system, computed as ``scipy.signal.cont2discrete(...,
method="zoh")`` computes it (the same ``scipy.linalg.expm`` of the same matrix, so the same bits),
without importing scipy.signal: that import costs about 0.5 s of CPU in every node process, and
only the nodes that design filters need the rest of it (the ES supervisor's Butterworth
band-passes, python-control's forming filters in the turbulence node).
"""
from __future__ import annotations

import numpy as np

__all__ = ["zoh"]


def zoh(A, B, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(Ad, Bd) of x' = A x + B u for u held over ``dt`` [s]: expm(dt [[A, B], [0, 0]]) split.

    A : (n, n); B : (n, m); returns Ad (n, n), Bd (n, m).
    """
    from scipy.linalg import expm
    A, B = np.atleast_2d(A), np.atleast_2d(B)
    n, m = A.shape[0], B.shape[1]
    em = np.vstack((np.hstack((A, B)), np.zeros((m, n + m))))
    ms = expm(dt * em)[:n, :]
    return ms[:, :n], ms[:, n:]
