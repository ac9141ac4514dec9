"""Animation of a deployment: the deploying, vibrating sail frame by frame (GIF via pillow,
MP4 via ffmpeg when it is installed). Deflections are exaggerated by a stated factor."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import xarray as xr

from .errors import SailsimError
from .model import SailModel


def ffmpeg_available() -> bool:
    return shutil.which("ffmpeg") is not None


def animate(
    model: SailModel,
    ds: xr.Dataset,
    path: str | Path,
    exaggeration: float = 20.0,
    fps: int = 15,
    max_frames: int = 150,
    divisions: int = 14,
    dpi: int = 90,
) -> Path:
    """Write an animation of ``ds`` to ``path`` (``.gif``: pillow; ``.mp4``: ffmpeg). At most
    ``max_frames`` evenly spaced samples are drawn. The file is written atomically."""
    import matplotlib.pyplot as plt
    from matplotlib import animation as mpl_animation
    from matplotlib import cm as mpl_cm

    from .io import atomic_path
    from .plotting.common import style
    from .plotting.simulation import CMAP, draw_sail_3d, sail_mesh, sail_surface

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".mp4":
        if not ffmpeg_available():
            raise SailsimError(f"cannot write {str(path)!r}: ffmpeg is not installed; use .gif")
        writer = mpl_animation.FFMpegWriter(fps=fps)
    elif suffix == ".gif":
        writer = mpl_animation.PillowWriter(fps=fps)
    else:
        raise SailsimError(f"animation {str(path)!r}: the file name must end in .gif or .mp4")
    n = ds.sizes["time"]
    frames = np.unique(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int))
    mesh = sail_mesh(model, divisions)
    q = ds.q.values
    L = ds.length.values
    w_scale = max(
        float(np.abs(ds.tip_deflection).max()),
        max(float(np.abs(sail_surface(mesh, q[i], L[i])[2]).max()) for i in frames[::5]),
    )
    extent = 1.08 * float(L.max())
    with style():
        fig = plt.figure(figsize=(5.0, 4.4))
        ax = fig.add_axes([0.0, 0.03, 0.80, 0.86], projection="3d")
        cax = fig.add_axes([0.80, 0.22, 0.025, 0.5])
        title = fig.suptitle("", fontsize=9)

        def draw(k):
            ax.cla()
            i = frames[k]
            norm = draw_sail_3d(ax, mesh, q[i], L[i], exaggeration, w_scale, extent)
            title.set_text(
                f"t = {ds.time.values[i]:6.2f} s   L = {L[i]:5.2f} m   "
                f"(deflection ×{exaggeration:g})"
            )
            return norm

        norm = draw(0)
        fig.colorbar(mpl_cm.ScalarMappable(norm=norm, cmap=CMAP), cax=cax, label="w [m]")
        anim = mpl_animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
        with atomic_path(path) as tmp:
            anim.save(str(tmp), writer=writer, dpi=dpi)
        plt.close(fig)
    return path
