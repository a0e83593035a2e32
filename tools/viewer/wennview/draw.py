"""Drawing helpers shared by the figures: styles, obstacles, robot footprints."""
import math
import os

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap, to_rgba  # noqa: E402
from matplotlib.patches import Polygon as MplPolygon, Rectangle, FancyArrow  # noqa: E402
import matplotlib.patheffects as pe  # noqa: E402

DPI = 110
# Set2-like: distinct, light enough for black numbers, the same obstacle the same
# colour in every figure.
OBSTACLE_COLOURS = ["#8da0cb", "#fc8d62", "#66c2a5", "#e78ac3", "#a6d854", "#ffd92f",
                    "#e5c494", "#b3b3b3"]
CSPACE_COLOUR = "#3b4a5a"
FREE_COLOUR = "#ffffff"
UNREACHED_COLOUR = "#c8c8c8"
START_COLOUR = "#1a9641"
GOAL_COLOUR = "#d7191c"
PATH_COLOUR = "#2166ac"
CARLIKE_COLOUR = "#e66101"
OUTLINE = [pe.withStroke(linewidth=3, foreground="white")]

plt.rcParams.update({"font.size": 10, "axes.titlesize": 12, "axes.labelsize": 10,
                     "figure.titlesize": 13, "legend.numpoints": 1})


def legend_below(ax, handles, ncol=3):
    """The legend under the axes, so that it never hides the start or goal."""
    return ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12),
                     ncol=ncol, fontsize=8, framealpha=0.95, borderaxespad=0.3)


def obstacle_colour(i):
    return OBSTACLE_COLOURS[i % len(OBSTACLE_COLOURS)]


def robot_index(robot):
    """robot_3 -> 2; anything else -> 0."""
    try:
        return max(0, int(str(robot).rsplit("_", 1)[1]) - 1)
    except (IndexError, ValueError):
        return 0


def footprint(vertices, x, y, theta):
    """The robot polygon (own frame) rotated CCW by theta (radians), moved to (x, y)."""
    v = np.asarray(vertices, dtype=float)
    c, s = math.cos(theta), math.sin(theta)
    return np.column_stack([x + c * v[:, 0] - s * v[:, 1], y + s * v[:, 0] + c * v[:, 1]])


def robot_radius(vertices):
    v = np.asarray(vertices, dtype=float)
    return float(np.hypot(v[:, 0], v[:, 1]).max()) if len(v) else 0.0


def robot_length(vertices):
    """Extent of the robot along its forward (+x) axis from the reference point."""
    v = np.asarray(vertices, dtype=float)
    return float(max(v[:, 0].max(), 0.0)) if len(v) else 0.0


def new_figure(size=(7.2, 7.0)):
    fig, ax = plt.subplots(figsize=size, dpi=DPI)
    return fig, ax


def run_info(run, field=None):
    name = os.path.basename(run.path)
    if field is None:
        return name
    dims = " x ".join(str(d) for d in field.dims)
    info = f"{name}  |  field {field.name}: {dims} ({field.axes_text()}), {field.cycles} cycles"
    return info + (f", {field.mode}" if field.mode else "")


def titled(ax, text, run, field=None):
    """Title plus a small line under it naming the file and the field."""
    ax.set_title(text, pad=18)
    ax.annotate(run_info(run, field), xy=(0.5, 1.0), xycoords="axes fraction",
                xytext=(0, 5), textcoords="offset points", ha="center", va="bottom",
                fontsize=8, color="#555555")


def subtitle(fig, run, field=None):
    fig.text(0.5, 0.01, run_info(run, field), ha="center", va="bottom", fontsize=8,
             color="#555555")


def save(fig, path):
    fig.savefig(path, dpi=DPI, bbox_inches="tight", pad_inches=0.12)
    plt.close(fig)


def workspace_axes(ax, sc, margin_frac=0.03):
    xmin, xmax, ymin, ymax = sc.workspace
    mx = (xmax - xmin) * margin_frac
    my = (ymax - ymin) * margin_frac
    ax.set_xlim(xmin - mx, xmax + mx)
    ax.set_ylim(ymin - my, ymax + my)
    ax.set_aspect("equal")
    ax.set_xlabel("x (world units)")
    ax.set_ylabel("y (world units)")


def draw_workspace(ax, sc, fill="#fbfbf7"):
    if sc.workspace is None:
        return
    xmin, xmax, ymin, ymax = sc.workspace
    ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, facecolor=fill,
                           edgecolor="black", linewidth=1.6, zorder=0.5))


def draw_obstacles(ax, sc, filled=True, numbers=True, zorder=2):
    for i, ob in enumerate(sc.obstacles):
        col = obstacle_colour(i)
        if filled:
            ax.add_patch(MplPolygon(ob.vertices, closed=True, facecolor=col,
                                    edgecolor="black", linewidth=1.2, zorder=zorder))
        else:  # on top of C-obstacles: the obstacle itself, ringed in white
            ax.add_patch(MplPolygon(ob.vertices, closed=True, facecolor=to_rgba(col, 0.9),
                                    edgecolor="white", linewidth=1.6, zorder=zorder))
        if numbers:
            cx, cy = ob.centroid()
            ax.text(cx, cy, str(i + 1), ha="center", va="center", fontsize=13,
                    fontweight="bold", color="black", path_effects=OUTLINE,
                    zorder=zorder + 0.1)


def draw_pose(ax, vertices, x, y, theta, colour, fill_alpha=0.25, lw=1.3, arrow=True,
              zorder=4, label=None, arrow_len=None):
    """A robot footprint at pose (x, y, theta) plus its heading arrow."""
    if vertices is not None and len(vertices) >= 3:
        poly = footprint(vertices, x, y, theta)
        ax.add_patch(MplPolygon(poly, closed=True, facecolor=to_rgba(colour, fill_alpha),
                                edgecolor=colour, linewidth=lw, zorder=zorder, label=label))
    if arrow:
        length = arrow_len if arrow_len is not None else 0.8
        dx, dy = length * math.cos(theta), length * math.sin(theta)
        ax.add_patch(FancyArrow(x, y, dx, dy, width=0.06 * length / 0.8,
                                head_width=0.32 * length / 0.8,
                                head_length=0.3 * length / 0.8,
                                length_includes_head=True, color="black", zorder=zorder + 0.2))


def start_goal_markers(ax, start_xy, goal_xy, zorder=6, size=11, label=True):
    handles = []
    if start_xy is not None:
        handles += ax.plot(*start_xy, "o", color=START_COLOUR, markersize=size * 0.75,
                           markeredgecolor="black", zorder=zorder,
                           label="start" if label else None)
    if goal_xy is not None:
        handles += ax.plot(*goal_xy, "*", color=GOAL_COLOUR, markersize=size * 1.3,
                           markeredgecolor="black", zorder=zorder,
                           label="goal" if label else None)
    return handles


def binary_cmap(colour):
    return ListedColormap([(0, 0, 0, 0), to_rgba(colour)])
