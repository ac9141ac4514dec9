"""Simulation results on disk: NetCDF via h5netcdf, written to a temporary file and renamed
onto the target only when complete, so that a target is never left half-written."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import xarray as xr

from .errors import SailsimError

ENGINE = "h5netcdf"


def write_result(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to ``path`` (NetCDF-4, engine h5netcdf) atomically."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise SailsimError(f"output directory {str(parent)!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine=ENGINE, invalid_netcdf=False)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def read_result(path: str | Path) -> xr.Dataset:
    """Load a result written by :func:`write_result` fully into memory."""
    path = Path(path)
    if not path.is_file():
        raise SailsimError(f"result file {str(path)!r} does not exist")
    with xr.open_dataset(path, engine=ENGINE) as ds:
        return ds.load()
