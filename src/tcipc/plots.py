"""What the figures of the experiment and the comparison share: the look of an axis and saving."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def log_axes(ax: Axes, xlabel: str, ylabel: str, *, log_y: bool = False) -> None:
    """Labels, a log-scaled x axis (and y axis with `log_y`) and a grid at every tick."""
    ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)


def save(fig: Figure, path: Path) -> Path:
    """Lays `fig` out, writes it to `path` (creating its folder) and closes it."""
    import matplotlib.pyplot as plt

    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
