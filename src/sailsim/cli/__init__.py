"""Command-line interface: ``sailsim modes|simulate|stability|reproduce|config``."""

from __future__ import annotations

from . import config_cmd, modes_cmd, reproduce_cmd, simulate_cmd, stability_cmd  # noqa: F401
from .app import app, run_cli


def main() -> None:
    run_cli(lambda: app(standalone_mode=False))
