"""The one place that decides how sailsim's kernels are compiled.

Every kernel goes through :func:`jit`: numba ``njit`` (nopython mode), compiled code cached on
disk (``__pycache__`` next to the module) so that only the first run on a machine pays the
compile time. Set ``SAILSIM_DISABLE_JIT=1`` to run the kernels as plain Python (debugging,
coverage); results are the same, only slower.
"""

from __future__ import annotations

import os

import numba

DISABLED = os.environ.get("SAILSIM_DISABLE_JIT", "") not in ("", "0")

# njit is nopython mode. fastmath only allows reassociation (vectorised reductions) and fused
# multiply-add: results change at rounding level, while inf/NaN keep IEEE semantics so that
# the kernels' non-finite checks still work.
_OPTIONS = {
    "cache": True,
    "nogil": True,
    "fastmath": {"reassoc", "contract"},
    "error_model": "numpy",
}


def jit(func=None, **overrides):
    """``@jit`` or ``@jit(inline="always")``: compile ``func`` with sailsim's options."""
    options = {**_OPTIONS, **overrides}

    def wrap(f):
        return f if DISABLED else numba.njit(**options)(f)

    return wrap if func is None else wrap(func)
