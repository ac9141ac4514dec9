"""sailsim: deployment dynamics of solar sails (quasi-modal boom–membrane model)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sailsim")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"

from .config import SailConfig, load, load_preset, resolve
from .layout import FULL_SAIL, SINGLE_QUADRANT, Layout
from .modal import ModalResult, modes
from .model import SailModel
from .params import SailParameters

__all__ = [
    "FULL_SAIL",
    "SINGLE_QUADRANT",
    "Layout",
    "ModalResult",
    "SailConfig",
    "SailModel",
    "SailParameters",
    "__version__",
    "load",
    "load_preset",
    "modes",
    "resolve",
]
