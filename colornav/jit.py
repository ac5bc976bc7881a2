"""Choosing between the compiled (numba) kernels and the NumPy reference, and the jit decorator.

`World(..., kernel=...)` and `EdgeGrid(..., kernel=...)` take "numba" or "numpy"; `None` reads the
environment variable `COLORNAV_KERNEL` (default "numba"). The brain reads the same variable. numba
is a core dependency; without it the default falls back to "numpy". Both kernels give the same
results (tests/test_fastpath.py); "numpy" is the readable reference and the test oracle.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeVar, cast

KERNELS = ("numba", "numpy")
ENV_VAR = "COLORNAV_KERNEL"

try:
    from numba import njit

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - numba is a core dependency
    HAVE_NUMBA = False

F = TypeVar("F", bound=Callable[..., Any])


def jit(f: F) -> F:
    """`numba.njit(cache=True, error_model="numpy", nogil=True)`, or `f` itself without numba.

    `cache=True`: the compile (seconds) is paid once per machine and stored in `__pycache__`.
    `error_model="numpy"`: IEEE division (inf, nan) as in NumPy instead of exceptions. No
    `fastmath`: every operation rounds as NumPy's does, which keeps the kernels bit-identical.
    """
    if not HAVE_NUMBA:  # pragma: no cover
        return f
    return cast(F, njit(cache=True, error_model="numpy", nogil=True)(f))


def resolve_kernel(kernel: str | None) -> str:
    """The kernel to use: `kernel` if given, else $COLORNAV_KERNEL, else "numba" (or "numpy"
    when numba is not installed). ValueError for an unknown name or numba asked for but missing."""
    source = "kernel"
    if kernel is None:
        env = os.environ.get(ENV_VAR, "").strip().lower()
        if not env:
            return "numba" if HAVE_NUMBA else "numpy"
        kernel, source = env, ENV_VAR
    if kernel not in KERNELS:
        raise ValueError(f"{source}: unknown kernel {kernel!r}; choose one of {', '.join(KERNELS)}")
    if kernel == "numba" and not HAVE_NUMBA:
        raise ValueError(f"{source}: kernel 'numba' asked for but numba is not installed")
    return kernel
