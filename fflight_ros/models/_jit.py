"""Optional numba compilation of the hot numeric kernels.

The rigid-body derivative runs four times per tick per aircraft; in plain Python its
~200 float operations cost ~10 us, compiled ~0.1 us. Kernels are compiled (cached on
disk) when numba is installed and ``FFLIGHT_JIT`` is not ``0``; otherwise they run as the
plain Python they are written in, with identical results. No fastmath: results stay
bit-for-bit reproducible.

numba is imported when a kernel is first called, not when a module defining one is imported:
a process that only moves messages (the clock, the recorder, the state link, the launcher,
`fflight report`) never pays its import (about 0.3 s of CPU). Until then a kernel is a
stand-in; the first call of any kernel makes every kernel defined so far a numba dispatcher and
puts it in place of its stand-in in every fflight_ros module, so that a kernel calling another
is compiled against the dispatcher. Kernels defined after that are dispatchers from the start.

A small equation that Python code calls per tick as well as kernels is :func:`jitable`: Python
calls it as the plain function it is (a dispatcher's call would cost more than its arithmetic),
a kernel compiles it in (numba's ``register_jitable``), so the equation has one source.
"""
from __future__ import annotations

import importlib.util
import os
import sys
import threading

__all__ = ["ENABLED", "njit", "jitable", "uncalled_kernels"]

ENABLED = importlib.util.find_spec("numba") is not None and os.environ.get("FFLIGHT_JIT", "1") != "0"

_numba = None               # the numba module, once a kernel has been called
_pending: list = []         # stand-ins made before that
_plain: list = []           # jitable functions registered before that
_kernels: list = []         # every kernel: (qualified name, stand-in or dispatcher)
_lock = threading.Lock()


class _Kernel:
    """A kernel's stand-in until numba is imported; called, it makes every kernel a dispatcher."""

    def __init__(self, fn):
        self.__name__, self.__doc__, self.__wrapped__ = fn.__name__, fn.__doc__, fn
        self.dispatcher = None

    def __call__(self, *args, **kwargs):
        if self.dispatcher is None:
            _compile_all()
        return self.dispatcher(*args, **kwargs)


def _compile_all() -> None:
    global _numba
    with _lock:
        if _numba is not None:
            return
        import numba
        from numba.extending import register_jitable
        for fn in _plain:
            register_jitable(fn)
        _plain.clear()
        for kernel in _pending:
            kernel.dispatcher = numba.njit(cache=True, nogil=True)(kernel.__wrapped__)
        _pending.clear()
        for name, module in list(sys.modules.items()):
            if name.split(".", 1)[0] == "fflight_ros":
                space = vars(module)
                for attr, value in list(space.items()):
                    if type(value) is _Kernel:
                        space[attr] = value.dispatcher
        _numba = numba


def njit(fn):
    """Compile ``fn`` in nopython mode (cached) if the JIT is enabled, else return it unchanged."""
    if not ENABLED:
        return fn
    with _lock:
        if _numba is None:
            kernel = _Kernel(fn)
            _pending.append(kernel)
        else:
            kernel = _numba.njit(cache=True, nogil=True)(fn)
        _kernels.append((f"{fn.__module__}.{fn.__name__}", kernel))
        return kernel


def uncalled_kernels() -> list[str]:
    """The kernels (module.name) not called in this process so far, directly or from another kernel: a
    dispatcher without a compiled signature, or a stand-in never compiled. Empty when the JIT is off."""
    out = []
    for name, kernel in _kernels:
        dispatcher = kernel.dispatcher if type(kernel) is _Kernel else kernel
        if dispatcher is None or not dispatcher.signatures:
            out.append(name)
    return out


def jitable(fn):
    """``fn`` itself for Python callers; a kernel calling it compiles it in (when the JIT is enabled)."""
    if not ENABLED:
        return fn
    with _lock:
        if _numba is None:
            _plain.append(fn)
            return fn
    from numba.extending import register_jitable
    return register_jitable(fn)
