"""Writing outputs safely: a temporary file next to the target, renamed on success.

Nothing a user already has is lost or left half-written: if writing fails (or is
interrupted), the temporary file is removed and the target is untouched. Files get the
permissions a plain ``open()`` would give them (0666 less the umask), not mkstemp's 0600.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import SailsimError

NETCDF_ENGINE = "h5netcdf"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def default_mode(directory: bool = False) -> int:
    """Permissions of a newly created file (or directory) under the current umask."""
    return (0o777 if directory else 0o666) & ~_umask()


@contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to ``target``; rename it onto ``target`` on success,
    delete it on failure."""
    target = Path(target)
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise SailsimError(f"output directory {str(parent)!r} does not exist")
    if target.is_dir():
        raise SailsimError(f"output {str(target)!r} is a directory, expected a file name")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=parent)
    except OSError as exc:
        raise SailsimError(f"cannot write {str(target)!r}: {exc.strerror}") from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, default_mode())
        try:
            os.replace(tmp_path, target)
        except OSError as exc:
            raise SailsimError(f"cannot write {str(target)!r}: {exc.strerror}") from None
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_netcdf(ds, path: str | Path) -> Path:
    """Write an ``xarray.Dataset`` to NetCDF-4 (engine h5netcdf) atomically."""
    try:
        import h5netcdf  # noqa: F401
        import h5py  # noqa: F401
    except ImportError as exc:
        raise ImportError(
            f"writing {str(path)!r} needs h5netcdf and h5py ({exc.name} is missing): "
            "pip install h5netcdf h5py (both are sailsim dependencies)"
        ) from None
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine=NETCDF_ENGINE, invalid_netcdf=False)
    return Path(path)
