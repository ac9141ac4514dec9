"""sailsim: deployment dynamics of solar sails (quasi-modal boom–membrane model).

The public names below are imported lazily, so that ``import sailsim.cli`` can configure the
process (BLAS threads) before NumPy is loaded.
"""

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sailsim")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"

_EXPORTS = {
    "FULL_SAIL": "layout",
    "SINGLE_QUADRANT": "layout",
    "Layout": "layout",
    "ModalResult": "modal",
    "modes": "modal",
    "SailConfig": "config",
    "load": "config",
    "load_preset": "config",
    "resolve": "config",
    "SailModel": "model",
    "SailParameters": "params",
    "simulate": "simulate",
    "simulate_config": "simulate",
    "frozen_eigenvalues": "stability",
    "critical_prestress": "stability",
    "critical_rate": "stability",
    "stability_boundary": "stability",
    "sweep": "sweep",
}

__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'sailsim' has no attribute {name!r}")


def __dir__():
    return __all__
