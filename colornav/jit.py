"""Choosing between the compiled (numba) kernels and the NumPy reference, and the jit decorator.

`World(..., kernel=...)` and `EdgeGrid(..., kernel=...)` take "numba" or "numpy"; `None` reads the
environment variable `COLORNAV_KERNEL` (default "numba"). The brain reads the same variable. numba
is a core dependency; without it the default falls back to "numpy". Both kernels give the same
results (tests/world/test_kernels.py); "numpy" is the readable reference and the test oracle.
"""

from __future__ import annotations

import functools
import importlib.util
import os
import sys
from collections.abc import Callable
from typing import Any, TypeVar, cast

KERNELS = ("numba", "numpy")
ENV_VAR = "COLORNAV_KERNEL"
HAVE_NUMBA = importlib.util.find_spec("numba") is not None

F = TypeVar("F", bound=Callable[..., Any])


class _Lazy:
    """A kernel not compiled yet. numba itself (about 0.3 s and 60 MB to import) is imported only
    when the first kernel of a module is called, so commands that never step a world or a brain
    (validate, show, plot) do not pay for it."""

    def __init__(self, f: Callable[..., Any], inline: bool = False) -> None:
        functools.update_wrapper(self, f)
        self.f = f
        self.inline = inline
        self.dispatcher: Any = None

    def __call__(self, *args: Any) -> Any:
        if self.dispatcher is None:
            _compile_module(self.f.__module__)
        if self.dispatcher is None:  # no longer a module attribute (e.g. monkeypatched away)
            self.dispatcher = _njit(self.f, self.inline)
        return self.dispatcher(*args)


def _njit(f: Callable[..., Any], inline: bool) -> Any:
    from numba import njit

    return njit(
        cache=True, error_model="numpy", nogil=True, inline="always" if inline else "never"
    )(f)


def _compile_module(name: str) -> None:
    """Replace every lazy kernel of module `name` by its numba dispatcher (in the module too, so
    kernels calling kernels, and callers going through the module, reach numba directly)."""
    module = sys.modules[name]
    # Kernels that call another module's kernels need those compiled first (numba resolves the
    # callee when it compiles the caller): such a module lists them in JIT_DEPENDS.
    for dep in getattr(module, "JIT_DEPENDS", ()):
        importlib.import_module(dep)
        _compile_module(dep)
    for attr, obj in list(vars(module).items()):
        if isinstance(obj, _Lazy):
            # A lazy kernel already compiled can still be a module attribute: put back by a
            # monkeypatch that replaced it before the module compiled (numba cannot type it).
            if obj.dispatcher is None:
                obj.dispatcher = _njit(obj.f, obj.inline)
            setattr(module, attr, obj.dispatcher)


def jit(f: F) -> F:
    """`numba.njit(cache=True, error_model="numpy", nogil=True)`, compiled at first call; `f`
    itself without numba.

    `cache=True`: the compile (seconds) is paid once per machine and stored in `__pycache__`.
    `error_model="numpy"`: IEEE division (inf, nan) as in NumPy instead of exceptions. No
    `fastmath`: every operation rounds as NumPy's does, which keeps the kernels bit-identical.
    """
    if not HAVE_NUMBA:  # pragma: no cover
        return f
    return cast(F, _Lazy(f))


def jit_inline(f: F) -> F:
    """`jit` for a small helper that numba inlines into its callers (`inline="always"`): a call
    that passes arrays to a separate compiled function costs reference counting, which is more
    than a short helper's own work."""
    if not HAVE_NUMBA:  # pragma: no cover
        return f
    return cast(F, _Lazy(f, inline=True))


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
