"""Simulation results on disk: NetCDF via h5netcdf, written to a temporary file and renamed
onto the target only when complete, so that a target is never left half-written."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from .errors import SailsimError
from .io import NETCDF_ENGINE as ENGINE
from .io import write_netcdf


def write_result(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to ``path`` (NetCDF-4, engine h5netcdf) atomically."""
    return write_netcdf(ds, path)


def read_result(path: str | Path) -> xr.Dataset:
    """Load a result written by :func:`write_result` fully into memory."""
    path = Path(path)
    if not path.is_file():
        raise SailsimError(f"result file {str(path)!r} does not exist")
    with xr.open_dataset(path, engine=ENGINE) as ds:
        return ds.load()
