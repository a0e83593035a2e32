"""Wavefront size against cycle for one or more runs, on one set of axes."""
import os

import numpy as np

from . import draw
from .draw import plt


def dynamics(entries, out):
    """entries: [(label, Field)]."""
    fig, ax = plt.subplots(figsize=(8.4, 5.0), dpi=draw.DPI)
    styles = ["-", "--", "-.", ":"]
    for n, (label, f) in enumerate(entries):
        sizes = f.wavefront_sizes()
        # Styles and widths differ, so that identical runs (sweep and event) both show.
        ax.plot(np.arange(len(sizes)), sizes, styles[n % len(styles)],
                linewidth=max(1.2, 3.0 - 0.7 * n), alpha=0.9, label=f"{label}  ({len(sizes)} cycles, "
                                     f"{int(sizes.sum())} neurons)")
    ax.set_xlabel("cycle k (wavefront k = neurons at grid distance k from the goal)")
    ax.set_ylabel("wavefront size (neurons turning active)")
    ax.set_title("WENN dynamics: wavefront size per cycle")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    draw.save(fig, out)
    return out


def default_label(run, f):
    mode = f.mode or "?"
    return f"{mode}: {os.path.basename(run.path)}" + (f" [{f.name}]" if f.name != "map" else "")
