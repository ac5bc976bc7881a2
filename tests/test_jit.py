"""colornav.jit: lazy kernels become numba dispatchers in their module, monkeypatching aside."""

from __future__ import annotations

import importlib
import sys
import types
from pathlib import Path

import pytest

from colornav import jit as cj

pytest.importorskip("numba")

CALLEE = "from colornav.jit import jit\n@jit\ndef double(x):\n    return 2.0 * x\n"
CALLER = (
    "from colornav.jit import jit\n"
    "import colornav_test_jit_callee as a\n"
    "JIT_DEPENDS = ('colornav_test_jit_callee',)\n"
    "@jit\n"
    "def quad(x):\n"
    "    return a.double(a.double(x))\n"
)


def _modules(folder: Path) -> tuple[types.ModuleType, types.ModuleType]:
    """Two modules (real files: numba caches beside them), a kernel and a caller in another
    module going through the module attribute, as fastloop calls `compiled_contact.apply`."""
    (folder / "colornav_test_jit_callee.py").write_text(CALLEE)
    (folder / "colornav_test_jit_caller.py").write_text(CALLER)
    sys.path.insert(0, str(folder))
    try:
        a = importlib.import_module("colornav_test_jit_callee")
        return a, importlib.import_module("colornav_test_jit_caller")
    finally:
        sys.path.remove(str(folder))


def test_a_kernel_monkeypatched_before_its_module_compiled_is_a_dispatcher_again(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # The order that broke tests/run/test_contact_spans.py after test_compiled_contact.py in one
    # process: a test wraps a kernel before anything compiled its module; undoing the patch put
    # the lazy object back, which a caller compiled later could not type.
    a, b = _modules(tmp_path)
    try:
        real = a.double
        with monkeypatch.context() as mp:
            mp.setattr(a, "double", lambda x: real(x))
            assert a.double(3.0) == 6.0  # compiles the callee's module, `double` still patched
        assert isinstance(a.double, cj._Lazy)  # what the undo put back
        assert b.quad(1.5) == 6.0  # compiling the caller compiles its JIT_DEPENDS again
        assert not isinstance(a.double, cj._Lazy)
    finally:
        for name in ("colornav_test_jit_callee", "colornav_test_jit_caller"):
            sys.modules.pop(name, None)
