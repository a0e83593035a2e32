"""The figures of a coordinated run of several robots (thesis section 5.3, Figures 5.8
to 5.19): the initial configuration, the physical paths, the motion in time as a 3-D
stack of polygons, the coordination diagram of two robots, and a GIF of all robots
moving.

Everything is drawn from the run file: the robots' polygons, the obstacles and the
workspace from /scenario, the poses from /schedule, the diagram from
/fields/coordination. Each function returns the file name it wrote.
"""
import math

import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon as MplPolygon
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from PIL import Image

from . import draw
from .animation import frame_cycles
from .draw import plt

# Strong colours, unlike the pastel obstacles; robot i always has colour i.
ROBOT_COLOURS = ["#1f5fd6", "#d81b1b", "#1b9e3a", "#8a2be2", "#e08a00", "#00a6b8",
                 "#c2185b", "#6d4c1f"]
MAX_LAYERS = 150  # polygons per robot in coordination_time.png
GIF_FPS = 10
GIF_DPI = 72


def robot_colour(i):
    return ROBOT_COLOURS[i % len(ROBOT_COLOURS)]


class Motion:
    """The coordinated motion of one run: schedule, scenario, each robot's polygon."""

    def __init__(self, run, sc):
        self.run = run
        self.sc = sc
        self.schedule = run.schedule
        self.robots = run.schedule.robots
        self.vertices = []
        for name in self.robots:
            i = draw.robot_index(name)
            poly = (sc.robot(i) or sc.robot(0)) if sc is not None else None
            self.vertices.append(poly.vertices if poly else None)

    @property
    def count(self):
        return len(self.robots)

    def pose(self, t, r):
        return tuple(float(v) for v in self.schedule.poses[t, r])

    def start(self, r):
        """The start the scenario asked for (the schedule's first pose without one)."""
        i = draw.robot_index(self.robots[r])
        if self.sc is not None and self.sc.start(i):
            x, y, t = self.sc.start(i)
            return x, y, math.radians(t)
        return self.pose(0, r)

    def goal(self, r):
        i = draw.robot_index(self.robots[r])
        if self.sc is not None and self.sc.goal(i):
            x, y, t = self.sc.goal(i)
            return x, y, math.radians(t)
        return self.pose(-1, r)

    def path(self, r):
        """float64[K, 3]: the robot's path as the schedule follows it: its coordination
        samples, else its car-like or holonomic path, else its column of /schedule."""
        kinds = self.run.paths.get(self.robots[r], {})
        for kind in ("coordination", "carlike", "holonomic"):
            if kind in kinds and len(kinds[kind]):
                return kinds[kind]
        return self.schedule.poses[:, r, :]

    def size(self, r):
        return 2 * draw.robot_radius(self.vertices[r] or [(0, 0)])

    def extent(self):
        """(xmin, xmax, ymin, ymax): the workspace, else the box of every pose."""
        if self.sc is not None and self.sc.workspace is not None:
            return self.sc.workspace
        p = self.schedule.poses
        pad = max([self.size(r) for r in range(self.count)] + [1.0])
        return (p[..., 0].min() - pad, p[..., 0].max() + pad,
                p[..., 1].min() - pad, p[..., 1].max() + pad)

    def figsize(self, width=7.6):
        xmin, xmax, ymin, ymax = self.extent()
        ratio = (ymax - ymin) / max(xmax - xmin, 1e-9)
        return (width, float(np.clip(width * ratio * 0.92 + 0.9, 3.8, 10.0)))

    def summary(self, r):
        s = self.schedule
        length = float(np.hypot(*np.diff(self.path(r)[:, :2], axis=0).T).sum())
        w = s.waits(r)
        return (f"{self.robots[r]}: path length {length:.1f}, waits {w} step"
                f"{'s' if w != 1 else ''}, arrives at step {s.arrival(r)}")


def _axes(ax, motion):
    xmin, xmax, ymin, ymax = motion.extent()
    mx, my = (xmax - xmin) * 0.03, (ymax - ymin) * 0.03
    ax.set_xlim(xmin - mx, xmax + mx)
    ax.set_ylim(ymin - my, ymax + my)
    ax.set_aspect("equal")
    ax.set_xlabel("x (world units)")
    ax.set_ylabel("y (world units)")


def _scene(ax, motion):
    if motion.sc is not None:
        draw.draw_workspace(ax, motion.sc)
        draw.draw_obstacles(ax, motion.sc, filled=True, numbers=True)


def _obstacle_handles(motion):
    sc = motion.sc
    if sc is None:
        return []
    return [Patch(facecolor=draw.obstacle_colour(i), edgecolor="black",
                  label=f"obstacle {i + 1}") for i in range(len(sc.obstacles))]


def _polygon(ax, verts, pose, colour, face_alpha, lw=1.2, ls="-", zorder=4, edge=None):
    if verts is None or len(verts) < 3:
        return ax.plot(pose[0], pose[1], "o", color=colour, markersize=6, zorder=zorder)[0]
    patch = MplPolygon(draw.footprint(verts, *pose), closed=True,
                       facecolor=to_rgba(colour, face_alpha),
                       edgecolor=edge if edge is not None else colour, linewidth=lw,
                       linestyle=ls, zorder=zorder)
    ax.add_patch(patch)
    return patch


def _labels(ax, motion, entries):
    """Labels [(x, y, text, colour, size)] beside their points, towards the middle of
    the workspace; labels of points closer than a robot's size (a goal that is another
    robot's start) are stacked one under the other instead of on top of each other."""
    xmin, xmax, ymin, ymax = motion.extent()
    near = max([motion.size(r) for r in range(motion.count)] + [1e-9])
    placed = []  # (x, y, lines so far)
    for x, y, text, colour, size in entries:
        line = 0
        for k, (px, py, n) in enumerate(placed):
            if math.hypot(x - px, y - py) < near:
                x, y, line = px, py, n
                placed[k] = (px, py, n + 1)
                break
        else:
            placed.append((x, y, 1))
        right, up = x < (xmin + xmax) / 2, y < (ymin + ymax) / 2
        dy = 14 + 12 * line
        ax.annotate(text, (x, y), xytext=(16 if right else -16, dy if up else -dy),
                    textcoords="offset points", fontsize=size, color=colour,
                    fontweight="bold", ha="left" if right else "right",
                    va="bottom" if up else "top", zorder=9, path_effects=draw.OUTLINE)


def _heading(ax, motion, r, pose, zorder=6):
    verts = motion.vertices[r]
    if verts is None:
        return
    length = max(0.5, 0.8 * draw.robot_length(verts))
    draw.draw_pose(ax, None, *pose, "black", arrow=True, arrow_len=length, zorder=zorder)


# --- the initial configuration (Figures 5.8, 5.11, 5.14, 5.17) --------------------------

def start_figure(motion, out):
    fig, ax = draw.new_figure(motion.figsize())
    _scene(ax, motion)
    handles = []
    starts, goals = [], []
    for r in range(motion.count):
        c = robot_colour(r)
        verts = motion.vertices[r]
        s, g = motion.start(r), motion.goal(r)
        _polygon(ax, verts, s, c, 1.0, lw=1.0, zorder=5, edge="black")
        _polygon(ax, verts, g, c, 0.0, lw=1.8, ls="--", zorder=6)  # over another's start
        _heading(ax, motion, r, s)
        starts.append((s[0], s[1], motion.robots[r], c, 9))
        goals.append((g[0], g[1], f"{motion.robots[r]} goal", c, 8))
        handles.append(Patch(facecolor=c, edgecolor="black",
                             label=f"{motion.robots[r]} at its start ({s[0]:g}, {s[1]:g}, "
                                   f"{math.degrees(s[2]):g}°)"))
        handles.append(Patch(facecolor="none", edgecolor=c, linestyle="--",
                             label=f"its goal ({g[0]:g}, {g[1]:g}, {math.degrees(g[2]):g}°)"))
    _labels(ax, motion, starts + goals)
    handles += _obstacle_handles(motion)
    draw.legend_below(ax, handles, ncol=2)
    _axes(ax, motion)
    n_obs = len(motion.sc.obstacles) if motion.sc is not None else 0
    draw.titled(ax, f"Initial configuration: {motion.count} robots, {n_obs} obstacle"
                    f"{'s' if n_obs != 1 else ''}", motion.run)
    fig.tight_layout()
    draw.save(fig, out)
    return out


# --- the physical paths in 2-D (Figures 5.9, 5.12, 5.15, 5.18) --------------------------

def _footprint_rows(path, spacing):
    """Rows of path about `spacing` apart along its length, first and last included."""
    if len(path) <= 2:
        return list(range(len(path)))
    seg = np.hypot(*np.diff(path[:, :2], axis=0).T)
    along = np.concatenate([[0.0], np.cumsum(seg)])
    n = int(np.clip(round(along[-1] / max(spacing, 1e-9)), 2, 30))
    rows = np.searchsorted(along, np.linspace(0, along[-1], n + 1))
    return sorted(set(np.clip(rows, 0, len(path) - 1).tolist()) | {len(path) - 1})


def paths_figure(motion, out):
    fig, ax = draw.new_figure(motion.figsize())
    _scene(ax, motion)
    handles, labels = [], []
    for r in range(motion.count):
        c = robot_colour(r)
        verts = motion.vertices[r]
        path = motion.path(r)
        if verts is not None:  # without /scenario the robots are points: no footprints
            for i in _footprint_rows(path, 1.6 * max(motion.size(r), 1e-3)):
                _polygon(ax, verts, path[i], c, 0.12, lw=0.8, zorder=4)
        handles += ax.plot(path[:, 0], path[:, 1], "-", color=c, linewidth=2.0, zorder=5,
                           label=motion.summary(r))
        s, g = motion.start(r), motion.goal(r)
        _polygon(ax, verts, s, c, 0.55, lw=1.2, zorder=6, edge="black")
        _polygon(ax, verts, g, c, 0.0, lw=1.6, ls="--", zorder=6)
        labels.append((s[0], s[1], motion.robots[r], c, 9))
    _labels(ax, motion, labels)
    handles.append(MplPolygon([[0, 0]], facecolor=(0, 0, 0, 0.12), edgecolor="black",
                              linewidth=0.8, label="footprints along the path"))
    handles.append(Patch(facecolor="#999999", edgecolor="black", label="start"))
    handles.append(Patch(facecolor="none", edgecolor="#555555", linestyle="--", label="goal"))
    handles += _obstacle_handles(motion)
    draw.legend_below(ax, handles, ncol=2)
    _axes(ax, motion)
    s = motion.schedule
    draw.titled(ax, f"Physical paths of {motion.count} robots (makespan {s.steps - 1} "
                    f"steps)", motion.run)
    fig.tight_layout()
    draw.save(fig, out)
    return out


# --- the coordinated motion in time (Figures 5.10, 5.13, 5.16, 5.19) --------------------

def layer_steps(steps, max_layers=MAX_LAYERS):
    """The steps drawn: every n-th, the last always, at most about max_layers."""
    n = max(1, math.ceil(steps / max(1, max_layers)))
    rows = list(range(0, steps, n))
    if rows[-1] != steps - 1:
        rows.append(steps - 1)
    return rows, n


def _ordinal(n):
    if 10 <= n % 100 <= 20:
        return f"{n}th"
    return f"{n}{ {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th') }"


def time_figure(motion, out):
    s = motion.schedule
    rows, n = layer_steps(s.steps)
    fig = plt.figure(figsize=(8.4, 7.8), dpi=draw.DPI)
    ax = fig.add_subplot(projection="3d")
    # The floor first, then the stacks: matplotlib's depth sort of whole collections
    # would put a flat obstacle on the floor over the polygons standing above it.
    ax.computed_zorder = False
    xmin, xmax, ymin, ymax = motion.extent()
    top = max(s.steps - 1, 1)
    sc = motion.sc
    floor = []
    floor_colours = []
    if sc is not None:
        for i, ob in enumerate(sc.obstacles):
            floor.append([(x, y, 0.0) for x, y in ob.vertices])
            floor_colours.append(to_rgba(draw.obstacle_colour(i), 0.9))
    if floor:
        ax.add_collection3d(Poly3DCollection(floor, facecolors=floor_colours,
                                             edgecolors="black", linewidths=0.6,
                                             zorder=1))
    ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], [0] * 5,
            color="black", linewidth=1.0, zorder=1)
    handles = []
    for r in range(motion.count):
        c = robot_colour(r)
        verts = motion.vertices[r]
        p = s.poses[:, r, :]
        ax.plot(p[:, 0], p[:, 1], np.arange(s.steps), color=c, linewidth=1.0, alpha=0.9,
                zorder=2 + 2 * r)
        if verts is not None and len(verts) >= 3:
            polys = [np.column_stack([draw.footprint(verts, *p[t]), np.full(len(verts), t)])
                     for t in rows]
            # Waiting steps, where the robot does not move, are drawn a shade darker:
            # they are the vertical parts of the stack.
            still = np.zeros(len(rows), dtype=bool)
            for k, t in enumerate(rows):
                if t > 0 and np.abs(p[t] - p[t - 1]).max() <= 1e-12 and t <= s.arrival(r):
                    still[k] = True
            face = np.array([to_rgba(c, 0.5 if w else 0.22) for w in still])
            edge = np.array([to_rgba(c, 0.9)] * len(rows))
            ax.add_collection3d(Poly3DCollection(polys, facecolors=face, edgecolors=edge,
                                                 linewidths=0.4, zorder=3 + 2 * r))
        handles.append(Patch(facecolor=to_rgba(c, 0.35), edgecolor=c,
                             label=motion.summary(r)))
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_zlim(0, top)
    ax.set_box_aspect((xmax - xmin, ymax - ymin, 1.0 * max(xmax - xmin, ymax - ymin)),
                      zoom=0.9)
    ax.view_init(elev=22, azim=-60)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("step")
    every = f", every {_ordinal(n)} step of {s.steps}" if n > 1 else f", all {s.steps} steps"
    ax.set_title(f"Coordinated motion in time: each robot's polygon at each step, "
                 f"time upwards{every}\n(a vertical stack: the robot stands still; "
                 f"darker: it waits before its arrival)", fontsize=11)
    ax.legend(handles=handles, loc="upper left", fontsize=8, framealpha=0.9)
    draw.subtitle(fig, motion.run)
    fig.subplots_adjust(left=0.0, right=0.96, bottom=0.04, top=0.93)
    draw.save(fig, out)
    return out


# --- the coordination diagram of two robots (section 4.6.3) -----------------------------

def field_cells(motion, field):
    """The schedule in a coordination field's cells: T x field.ndim, the columns of the
    field's robots (its axes), each sample mapped to the cell holding it by the robot's
    /paths/robot_N/coordination_cells (first and last sample of each cell); a file
    without them has one cell a sample. None when the schedule lacks a robot."""
    s = motion.schedule
    if s.samples is None:
        return None
    cols = []
    for name in field.axes:
        if name not in motion.robots:
            return None
        v = s.samples[:, motion.robots.index(name)]
        cells = motion.run.paths.get(name, {}).get("coordination_cells")
        if cells is not None:
            v = np.searchsorted(cells[:, 0], v, side="right") - 1
        cols.append(np.asarray(v, dtype=float))
    return np.column_stack(cols)


def diagram_figure(motion, field, out):
    """k = 2: the coordination space as an image, collisions dark, the schedule on top."""
    s = motion.schedule
    occ = field.occupancy > 0
    n1, n2 = field.dims
    fig, ax = draw.new_figure((7.6, float(np.clip(7.6 * n2 / max(n1, 1) * 0.92 + 0.9,
                                                  3.8, 10.0))))
    left, right, bottom, top = field.extent_xy()
    ax.imshow(np.where(occ, 1, 0).T, origin="lower", extent=(left, right, bottom, top),
              interpolation="nearest", cmap=draw.binary_cmap(draw.CSPACE_COLOUR),
              vmin=0, vmax=1, zorder=1)
    ax.add_patch(plt.Rectangle((left, bottom), right - left, top - bottom,
                               facecolor="white", edgecolor="black", zorder=0.5))
    handles = [Patch(facecolor=draw.CSPACE_COLOUR,
                     label=f"the two robots collide ({int(occ.sum())} of {occ.size} cells)"),
               Patch(facecolor="white", edgecolor="black", label="free")]
    cells = field_cells(motion, field)
    if cells is not None:
        u = field.centre(0, cells[:, 0])
        v = field.centre(1, cells[:, 1])
        handles += ax.plot(u, v, "-", color="#ff7f00", linewidth=2.2, zorder=3,
                           label=f"schedule: {s.steps} steps")
    if field.start is not None:
        handles += ax.plot(*field.grid_to_world(field.start), "o", color=draw.START_COLOUR,
                           markeredgecolor="black", markersize=9, zorder=4,
                           label="start (both at their first sample)")
    if field.goal is not None:
        handles += ax.plot(*field.grid_to_world(field.goal), "*", color=draw.GOAL_COLOUR,
                           markeredgecolor="black", markersize=15, zorder=4,
                           label="goal (both at their last sample)")
    pad = 0.02 * max(right - left, top - bottom)
    ax.set_xlim(left - pad, right + pad)
    ax.set_ylim(bottom - pad, top + pad)
    ax.set_aspect("equal")
    a1, a2 = field.axes[0], field.axes[1]
    ax.set_xlabel(f"{a1}: cell along its path (0 .. {n1 - 1})")
    ax.set_ylabel(f"{a2}: cell along its path (0 .. {n2 - 1})")
    draw.legend_below(ax, handles, ncol=2)
    spacing = f", samples {s.spacing:g} apart at most" if s.spacing else ""
    draw.titled(ax, f"Coordination diagram of {a1} and {a2}{spacing}", motion.run, field)
    fig.tight_layout()
    draw.save(fig, out)
    return out


MAX_PAIR_ROBOTS = 6  # 15 panels


def pairs_figure(motion, field, out):
    """k >= 3: one panel per pair of robots (i, j), the k-D coordination space seen along
    the other axes: a cell (s_i, s_j) is dark when it is blocked whatever samples the other
    robots are at. Every collision of i with j is dark; so, rarely, is a place where
    another robot collides with i or j wherever it is along its path. The schedule is
    drawn projected on each panel."""
    s = motion.schedule
    k = field.ndim
    cells = field_cells(motion, field)
    occ = field.occupancy > 0
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
    cols = min(3, len(pairs))
    rows = math.ceil(len(pairs) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.5 * rows + 0.9),
                             dpi=draw.DPI, squeeze=False)
    cmap = draw.binary_cmap(draw.CSPACE_COLOUR)
    for n, (i, j) in enumerate(pairs):
        ax = axes[n // cols][n % cols]
        others = tuple(a for a in range(k) if a not in (i, j))
        blocked = occ.all(axis=others)  # axes i < j stay, in that order
        ni, nj = field.dims[i], field.dims[j]
        ax.add_patch(plt.Rectangle((-0.5, -0.5), ni, nj, facecolor="white",
                                   edgecolor="black", zorder=0.5))
        ax.imshow(blocked.T.astype(np.uint8), origin="lower", cmap=cmap, vmin=0, vmax=1,
                  extent=(-0.5, ni - 0.5, -0.5, nj - 0.5), interpolation="nearest",
                  zorder=1)
        if cells is not None:
            ax.plot(cells[:, i], cells[:, j], "-", color="#ff7f00", linewidth=1.8, zorder=3)
        ax.plot(0, 0, "o", color=draw.START_COLOUR, markeredgecolor="black", markersize=6,
                zorder=4)
        ax.plot(ni - 1, nj - 1, "*", color=draw.GOAL_COLOUR, markeredgecolor="black",
                markersize=11, zorder=4)
        pad = 0.03 * max(ni, nj)
        ax.set_xlim(-0.5 - pad, ni - 0.5 + pad)
        ax.set_ylim(-0.5 - pad, nj - 0.5 + pad)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{field.axes[i]} cell", fontsize=9)
        ax.set_ylabel(f"{field.axes[j]} cell", fontsize=9)
        ax.tick_params(labelsize=7)
        ax.set_title(f"{field.axes[i]} and {field.axes[j]}: {int(blocked.sum())} of "
                     f"{blocked.size} dark", fontsize=9)
    for n in range(len(pairs), rows * cols):
        axes[n // cols][n % cols].set_axis_off()
    handles = [Patch(facecolor=draw.CSPACE_COLOUR,
                     label="blocked whatever the other robots' samples (includes every "
                           "collision of the pair)"),
               Line2D([], [], color="#ff7f00", linewidth=1.8,
                      label=f"the schedule ({s.steps} steps), projected")]
    legend_h = 0.75 / fig.get_size_inches()[1]  # the legend's share of the height
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.3 * legend_h),
               ncol=1, fontsize=8, framealpha=0.95)
    fig.suptitle(f"Coordination space of {k} robots, seen pair by pair "
                 f"({' x '.join(str(d) for d in field.dims)} cells)", fontsize=12)
    fig.tight_layout(rect=(0, 1.3 * legend_h, 1, 0.97))
    draw.subtitle(fig, motion.run, field)
    draw.save(fig, out)
    return out


# --- all robots moving, as a GIF ---------------------------------------------------------

def motion_gif(motion, out, every=None, max_frames=200, dpi=GIF_DPI):
    """One frame per step (or per `every` steps, at most max_frames); returns
    (out, frames, n)."""
    s = motion.schedule
    steps, n = frame_cycles(s.steps, every, max_frames)
    if not steps:
        raise ValueError("/schedule has no steps to animate")
    w, h = motion.figsize(6.4)
    fig, ax = plt.subplots(figsize=(w, h), dpi=dpi)
    _scene(ax, motion)
    for r in range(motion.count):
        c = robot_colour(r)
        path = motion.path(r)
        ax.plot(path[:, 0], path[:, 1], "-", color=c, linewidth=1.0, alpha=0.5, zorder=3)
        _polygon(ax, motion.vertices[r], motion.goal(r), c, 0.0, lw=1.3, ls="--", zorder=3)
    _axes(ax, motion)
    ax.set_xlabel("")
    ax.set_ylabel("")
    ax.tick_params(labelsize=7)
    legend = [Patch(facecolor=robot_colour(r), edgecolor="black", label=motion.robots[r])
              for r in range(motion.count)]
    ax.legend(handles=legend, loc="upper center", bbox_to_anchor=(0.5, -0.04),
              ncol=min(motion.count, 5), fontsize=7, framealpha=0.95)
    title = ax.set_title(" ", fontsize=10)
    fig.tight_layout()
    title.set_animated(True)
    robots = []
    for r in range(motion.count):
        art = _polygon(ax, motion.vertices[r], motion.pose(0, r), robot_colour(r), 0.95,
                       lw=0.8, zorder=6, edge="black")
        art.set_animated(True)
        robots.append(art)
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)
    pictures = []
    arrivals = [s.arrival(r) for r in range(motion.count)]
    palette = None
    for t in steps:
        fig.canvas.restore_region(background)
        for r, art in enumerate(robots):
            pose = motion.pose(t, r)
            if isinstance(art, MplPolygon):
                art.set_xy(draw.footprint(motion.vertices[r], *pose))
            else:
                art.set_data([pose[0]], [pose[1]])
            ax.draw_artist(art)
        waiting = [motion.robots[r] for r in range(motion.count)
                   if 0 < t <= arrivals[r] and
                   np.abs(s.poses[t, r] - s.poses[t - 1, r]).max() <= 1e-12]
        title.set_text(f"step {t} of {s.steps - 1}" +
                       (f"  (waiting: {', '.join(waiting)})" if waiting else ""))
        ax.draw_artist(title)
        frame = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
        if palette is None:  # every frame has the colours of the first: one palette
            palette = frame.quantize(colors=96)
        pictures.append(frame.quantize(palette=palette, dither=Image.Dither.NONE))
    plt.close(fig)
    durations = [int(1000 / GIF_FPS)] * len(pictures)
    durations[-1] = 1500  # rest at the goals
    pictures[0].save(out, save_all=True, append_images=pictures[1:], duration=durations,
                     loop=0, optimize=False)
    return out, len(pictures), n
