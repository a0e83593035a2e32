"""The still figures of a run: workspace, C-space slice, C-space stack, field, path.

Each function takes a View (what to draw: run, field, scenario, robot) and an output
file name and returns the file name it wrote.
"""
import math

import numpy as np
from matplotlib.patches import Patch, Polygon as MplPolygon
from matplotlib.lines import Line2D
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from . import draw
from .draw import plt


class View:
    """What one `figures` call draws: the run, one field, the scenario, one robot."""

    def __init__(self, run, field, scenario, robot):
        self.run = run
        self.field = field
        self.sc = scenario
        self.robot = robot
        self.ri = draw.robot_index(robot)
        poly = scenario.robot(self.ri) if scenario else None
        self.robot_vertices = poly.vertices if poly else None
        self.paths = run.paths.get(robot, {})

    # --- poses ---------------------------------------------------------------------

    def _field_pose(self, grid):
        if grid is None:
            return None
        x, y = self.field.grid_to_world(grid)
        theta = self.field.theta_of(grid[2]) if self.field.has_theta and len(grid) > 2 else None
        return x, y, theta

    def start_pose(self):
        """World (x, y, theta radians or None) of the start: scenario first, then field."""
        if self.sc and self.sc.start(self.ri):
            x, y, t = self.sc.start(self.ri)
            return x, y, math.radians(t)
        return self._field_pose(self.field.start)

    def goal_pose(self):
        if self.sc and self.sc.goal(self.ri):
            x, y, t = self.sc.goal(self.ri)
            return x, y, math.radians(t)
        return self._field_pose(self.field.goal)

    def field_start_xy(self):
        p = self._field_pose(self.field.start)
        return p[:2] if p else None

    def field_goal_xy(self):
        p = self._field_pose(self.field.goal)
        return p[:2] if p else None

    def theta_slice(self):
        """The theta slice nearest the start's theta (0 without any start)."""
        f = self.field
        if not f.has_theta:
            return None
        if f.start is not None and len(f.start) == 3:
            return int(f.start[2]) % f.dims[2]
        sp = self.start_pose()
        if sp is not None and sp[2] is not None:
            return f.theta_slice_nearest(sp[2])
        return 0

    def slice2d(self, arr):
        """arr[x][y] of the field at the start's theta slice (the array itself in 2-D)."""
        if arr.ndim == 2:
            return arr
        if self.field.has_theta:
            return arr[:, :, self.theta_slice()]
        return arr.reshape(arr.shape[0], arr.shape[1], -1)[:, :, 0]

    def slice_text(self):
        f = self.field
        if f.has_theta:
            k = self.theta_slice()
            return (f"θ = {math.degrees(f.theta_of(k)):.0f}° "
                    f"(slice {k} of {f.dims[2]}, nearest the start)")
        if f.fixed_theta is not None:
            return f"fixed θ = {math.degrees(f.fixed_theta):.4g}°"
        if self.sc and self.sc.start(self.ri):
            return f"fixed θ = {self.sc.start(self.ri)[2]:g}°"
        return ""

    # --- axes ----------------------------------------------------------------------

    def figsize(self):
        if self.sc and self.sc.workspace:
            xmin, xmax, ymin, ymax = self.sc.workspace
            ratio = (ymax - ymin) / max(xmax - xmin, 1e-9)
        else:
            left, right, bottom, top = self.field.extent_xy()
            ratio = (top - bottom) / max(right - left, 1e-9)
        w = 7.6
        return (w, float(np.clip(w * ratio * 0.92 + 0.9, 3.8, 10.0)))

    def setup_axes(self, ax):
        if self.sc and self.sc.workspace:
            draw.workspace_axes(ax, self.sc)
        else:
            left, right, bottom, top = self.field.extent_xy()
            ax.set_xlim(left, right)
            ax.set_ylim(bottom, top)
            ax.set_aspect("equal")
            ax.set_xlabel("x (column, world units = pixels)")
            ax.set_ylabel("y (row from the top, world units = pixels)")
            ax.invert_yaxis()  # image maps: y is the row from the top

    def imshow(self, ax, arr2d, **kw):
        return ax.imshow(arr2d.T, origin="lower", extent=self.field.extent_xy(),
                         interpolation="nearest", **kw)


def _title(ax, fig, view, text):
    draw.titled(ax, text, view.run, view.field)


# --- Figure 5.1 ------------------------------------------------------------------------

def workspace(view, out):
    sc = view.sc
    fig, ax = draw.new_figure(view.figsize())
    draw.draw_workspace(ax, sc)
    draw.draw_obstacles(ax, sc, filled=True, numbers=True)
    handles = []
    multi = len(sc.robots) > 1 or len(sc.starts) > 1
    for i in range(max(len(sc.starts), len(sc.goals))):
        poly = sc.robot(i) or sc.robot(0)
        verts = poly.vertices if poly else None
        arrow_len = max(0.8, 0.9 * draw.robot_length(verts)) if verts else 0.8
        tag = f" R{i + 1}" if multi else ""
        for pose, colour, marker, label in ((sc.start(i), draw.START_COLOUR, "o", "start"),
                                            (sc.goal(i), draw.GOAL_COLOUR, "*", "goal")):
            if pose is None:
                continue
            x, y, t = pose
            draw.draw_pose(ax, verts, x, y, math.radians(t), colour, fill_alpha=0.35,
                           arrow=draw.robot_radius(verts or []) > 0.1, arrow_len=arrow_len)
            ax.plot(x, y, marker, color=colour, markeredgecolor="black",
                    markersize=8 if marker == "o" else 14, zorder=7)
            # The label goes towards the middle of the workspace, away from the frame.
            xmin, xmax, ymin, ymax = sc.workspace
            right = x < (xmin + xmax) / 2
            up = y < (ymin + ymax) / 2
            ax.annotate(f"{label}{tag}\n({x:g}, {y:g}, {t:g}°)", (x, y),
                        xytext=(14 if right else -14, 12 if up else -12),
                        textcoords="offset points", fontsize=8, zorder=8,
                        ha="left" if right else "right", va="bottom" if up else "top",
                        multialignment="left" if right else "right",
                        path_effects=draw.OUTLINE)
    handles.append(Line2D([], [], marker="o", color=draw.START_COLOUR, linestyle="",
                          markeredgecolor="black", label="start (robot footprint)"))
    handles.append(Line2D([], [], marker="*", color=draw.GOAL_COLOUR, linestyle="",
                          markersize=12, markeredgecolor="black", label="goal (robot footprint)"))
    for i, _ in enumerate(sc.obstacles):
        handles.append(Patch(facecolor=draw.obstacle_colour(i), edgecolor="black",
                             label=f"obstacle {i + 1} ({sc.obstacles[i].kind.lower()})"))
    draw.legend_below(ax, handles)
    draw.workspace_axes(ax, sc)
    res = sc.settings.get("resolution")
    extra = f", resolution {res}" if res else ""
    xmin, xmax, ymin, ymax = sc.workspace
    _title(ax, fig, view, f"Workspace  [{xmin:g}, {xmax:g}] x [{ymin:g}, {ymax:g}]: "
                          f"{len(sc.obstacles)} obstacles, {max(1, len(sc.robots))} "
                          f"robot{'s' if len(sc.robots) > 1 else ''}{extra}")
    fig.tight_layout()
    draw.save(fig, out)
    return out


# --- Figure 5.3 ------------------------------------------------------------------------

def cspace(view, out):
    f = view.field
    occ = view.slice2d(f.occupancy)
    fig, ax = draw.new_figure(view.figsize())
    if view.sc:
        draw.draw_workspace(ax, view.sc, fill=draw.FREE_COLOUR)
    else:
        view.imshow(ax, np.zeros_like(occ), cmap=draw.binary_cmap(draw.FREE_COLOUR),
                    vmin=0, vmax=1)
    view.imshow(ax, (occ > 0).astype(np.uint8), cmap=draw.binary_cmap(draw.CSPACE_COLOUR),
                vmin=0, vmax=1, zorder=1)
    what = "C-obstacle cell" if view.sc else "obstacle cell"
    handles = [Patch(facecolor=draw.CSPACE_COLOUR,
                     label=f"{what} ({int((occ > 0).sum())} of {occ.size})"),
               Patch(facecolor="white", edgecolor="black", label="free cell")]
    if view.sc:
        draw.draw_obstacles(ax, view.sc, filled=False, numbers=True, zorder=3)
        handles.append(Patch(facecolor=draw.obstacle_colour(0), edgecolor="white",
                             label="workspace obstacle (numbered)"))
    handles += draw.start_goal_markers(ax, view.field_start_xy(), view.field_goal_xy())
    view.setup_axes(ax)
    draw.legend_below(ax, handles)
    if view.sc:
        title = f"C-space of {f.name}: C-obstacles at {view.slice_text()}"
    else:
        title = "Occupancy map (obstacle neurons, unit inhibitory input)"
    _title(ax, fig, view, title)
    fig.tight_layout()
    draw.save(fig, out)
    return out


# --- Figure 5.5 ------------------------------------------------------------------------

def _point_polygon_distance(px, py, verts):
    """Distance of points to a polygon (0 inside)."""
    v = np.asarray(verts, dtype=float)
    inside = np.zeros(px.shape, dtype=bool)
    dist = np.full(px.shape, np.inf)
    n = len(v)
    for a in range(n):
        x1, y1 = v[a]
        x2, y2 = v[(a + 1) % n]
        cond = (y1 > py) != (y2 > py)
        with np.errstate(divide="ignore", invalid="ignore"):
            xint = x1 + (py - y1) * (x2 - x1) / (y2 - y1)
        inside ^= cond & (px < xint)
        ex, ey = x2 - x1, y2 - y1
        L2 = ex * ex + ey * ey
        t = np.clip(((px - x1) * ex + (py - y1) * ey) / L2 if L2 > 0 else 0.0, 0, 1)
        dist = np.minimum(dist, np.hypot(px - (x1 + t * ex), py - (y1 + t * ey)))
    return np.where(inside, 0.0, dist)


def _exposed_faces(filled, xe, ye, ze):
    """Quads (n, 4, 3) of the faces of filled cells that touch an empty cell, and the
    index (into filled) of the cell and the face direction (0..5) of each."""
    p = np.pad(filled, 1)
    core = p[1:-1, 1:-1, 1:-1]
    quads, cells, dirs = [], [], []
    # (axis, step): the neighbour that must be empty for the face to show.
    for d, (axis, step) in enumerate(((2, 1), (2, -1), (0, 1), (0, -1), (1, 1), (1, -1))):
        sl = [slice(1, -1)] * 3
        sl[axis] = slice(1 + step, p.shape[axis] - 1 + step)
        mask = core & ~p[tuple(sl)]
        i, j, k = np.nonzero(mask)
        if not len(i):
            continue
        x0, x1, y0, y1, z0, z1 = xe[i], xe[i + 1], ye[j], ye[j + 1], ze[k], ze[k + 1]
        if axis == 2:
            z = z1 if step > 0 else z0
            q = [(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)]
        elif axis == 0:
            x = x1 if step > 0 else x0
            q = [(x, y0, z0), (x, y1, z0), (x, y1, z1), (x, y0, z1)]
        else:
            y = y1 if step > 0 else y0
            q = [(x0, y, z0), (x1, y, z0), (x1, y, z1), (x0, y, z1)]
        quads.append(np.stack([np.stack(np.broadcast_arrays(*c), axis=-1) for c in q], axis=1))
        cells.append((i, j, k))
        dirs.append(np.full(len(i), d))
    if not quads:
        return np.zeros((0, 4, 3)), (np.array([], int),) * 3, np.array([], int)
    cells = tuple(np.concatenate([c[a] for c in cells]) for a in range(3))
    return np.concatenate(quads), cells, np.concatenate(dirs)


MAX_STACK_CELLS = 70_000


def _leaves_workspace(ws, vertices, xs, ys, thetas, margin):
    """bool[x][y][t]: the robot footprint at (xs[i], ys[j], thetas[t]), grown by margin,
    is not inside ws."""
    xmin, xmax, ymin, ymax = ws[0] + margin, ws[1] - margin, ws[2] + margin, ws[3] - margin
    v = np.asarray(vertices, dtype=float)
    out = np.zeros((len(xs), len(ys), len(thetas)), dtype=bool)
    for k, t in enumerate(thetas):
        c, s = math.cos(t), math.sin(t)
        rx = c * v[:, 0] - s * v[:, 1]
        ry = s * v[:, 0] + c * v[:, 1]
        bad_x = (xs + rx.min() < xmin) | (xs + rx.max() > xmax)
        bad_y = (ys + ry.min() < ymin) | (ys + ry.max() > ymax)
        out[:, :, k] = bad_x[:, None] | bad_y[None, :]
    return out


def cspace_stack(view, out):
    f = view.field
    occ = f.occupancy > 0
    nx, ny, nt = occ.shape
    factor = 1
    while (nx // factor) * (ny // factor) * nt > MAX_STACK_CELLS:
        factor += 1
    if factor > 1:  # a block is blocked when any of its cells is
        mx, my = (nx // factor) * factor, (ny // factor) * factor
        occ = occ[:mx, :my].reshape(mx // factor, factor, my // factor, factor, nt).any(axis=(1, 3))
    bx, by = occ.shape[0], occ.shape[1]
    cs = f.cell_size
    x0 = f.first_centre[0] - cs[0] / 2
    y0 = f.first_centre[1] - cs[1] / 2
    xe = x0 + np.arange(bx + 1) * cs[0] * factor
    ye = y0 + np.arange(by + 1) * cs[1] * factor
    dtheta = math.degrees(cs[2])
    ze = math.degrees(f.first_centre[2]) - dtheta / 2 + np.arange(nt + 1) * dtheta

    centres_x, centres_y = (xe[:-1] + xe[1:]) / 2, (ye[:-1] + ye[1:]) / 2
    thetas = [f.theta_of(k) for k in range(nt)]
    sc = view.sc
    verts = view.robot_vertices
    cell = max(cs[0], cs[1]) * factor
    try:
        layer = max(0, int(sc.settings.get("protective_layer", "1"))) if sc else 0
    except ValueError:
        layer = 1
    label = None
    if sc and sc.obstacles:
        # Each blocked cell is coloured as the workspace obstacle nearest its centre,
        # when that obstacle is within the robot's reach (plus the protective layer).
        cxg, cyg = np.meshgrid(centres_x, centres_y, indexing="ij")
        dists = np.stack([_point_polygon_distance(cxg, cyg, ob.vertices)
                          for ob in sc.obstacles])
        label = dists.argmin(axis=0)
        reach = draw.robot_radius(verts or [(0, 0)]) + (layer + 1) * cell * math.sqrt(2)
        label[dists.min(axis=0) > reach] = -1
    hidden = 0
    if sc and sc.workspace and verts:
        # The cells where the robot sticks out of the workspace are a wall round the whole
        # stack that would hide the C-obstacles of the obstacles: leave them out, and the
        # cells next to that wall that no obstacle explains (the protective layer).
        strict = _leaves_workspace(sc.workspace, verts, centres_x, centres_y, thetas, 0.0)
        loose = _leaves_workspace(sc.workspace, verts, centres_x, centres_y, thetas,
                                  (layer + 1) * cell)
        drop = strict | (loose & (label[:, :, None] < 0 if label is not None else True))
        hidden = int((occ & drop).sum())
        occ = occ & ~drop
    quads, (ci, cj, ck), dirs = _exposed_faces(occ, xe, ye, ze)
    shade = np.array([1.0, 0.45, 0.78, 0.62, 0.9, 0.7])[dirs]

    handles = []
    if label is not None:
        palette = np.array([plt.matplotlib.colors.to_rgb(draw.obstacle_colour(i))
                            for i in range(len(sc.obstacles))] + [(0.55, 0.6, 0.68)])
        base = palette[label[ci, cj]]
        used = set(np.unique(label[ci, cj]).tolist()) if len(ci) else set()
        for i in range(len(sc.obstacles)):
            if i in used:
                handles.append(Patch(facecolor=palette[i],
                                     label=f"C-obstacle of obstacle {i + 1}"))
        if -1 in used:
            handles.append(Patch(facecolor=palette[-1], label="other blocked cells"))
    else:
        cmap = plt.get_cmap("viridis")
        base = np.asarray(cmap(ck / max(nt - 1, 1)))[:, :3]
    if hidden:
        handles.append(Patch(facecolor="none", edgecolor="none",
                             label=f"not drawn: {hidden} cells blocked by the\n"
                                   f"workspace boundary"))
    colours = np.clip(base * shade[:, None], 0, 1)

    fig = plt.figure(figsize=(8.2, 7.4), dpi=draw.DPI)
    ax = fig.add_subplot(projection="3d")
    if len(quads):
        coll = Poly3DCollection(quads, facecolors=colours, edgecolors=colours * 0.8,
                                linewidths=0.1)
        ax.add_collection3d(coll)
    if view.sc and view.sc.workspace:
        wx0, wx1, wy0, wy1 = view.sc.workspace
    else:
        wx0, wx1, wy0, wy1 = xe[0], xe[-1], ye[0], ye[-1]
    ax.set_xlim(wx0, wx1)
    ax.set_ylim(wy0, wy1)
    ax.set_zlim(ze[0], ze[-1])
    ax.set_box_aspect((wx1 - wx0, wy1 - wy0, 0.8 * max(wx1 - wx0, wy1 - wy0)), zoom=0.9)
    ax.set_zticks(np.arange(0, 361, 60))
    ax.view_init(elev=24, azim=-58)
    ax.set_xlabel("x (world units)")
    ax.set_ylabel("y (world units)")
    ax.set_zlabel("θ (degrees)")
    down = f", x-y downsampled {factor}x{factor}" if factor > 1 else ""
    ax.set_title(f"C-space of {f.name}: C-obstacles stacked over θ "
                 f"({nt} orientations, {dtheta:g}° apart{down})")
    if handles:
        ax.legend(handles=handles, loc="upper left", fontsize=8, framealpha=0.9)
    draw.subtitle(fig, view.run, f)
    fig.subplots_adjust(left=0.0, right=0.96, bottom=0.04, top=0.95)
    draw.save(fig, out)
    return out


# --- the potential field ---------------------------------------------------------------

def field_map(view, out):
    f = view.field
    act = view.slice2d(f.activation)
    occ = view.slice2d(f.occupancy) > 0
    fig, ax = draw.new_figure((view.figsize()[0] + 1.0, view.figsize()[1]))
    cmap = plt.get_cmap("turbo").copy()
    cmap.set_bad(draw.UNREACHED_COLOUR)
    vmax = max(int(f.activation.max()), 2)
    masked = np.ma.masked_where((act <= 0) | occ, act)
    im = view.imshow(ax, masked, cmap=cmap, vmin=1, vmax=vmax, zorder=1)
    view.imshow(ax, occ.astype(np.uint8), cmap=draw.binary_cmap("black"), vmin=0, vmax=1,
                zorder=2)
    # Iso-activation lines: the wavefronts, every few cycles.
    if masked.count() > 4:
        xs = f.centre(0, np.arange(act.shape[0]))
        ys = f.centre(1, np.arange(act.shape[1]))
        step = max(1, int(round(vmax / 14)))
        levels = np.arange(1 + step, vmax, step) - 0.5
        if len(levels):
            ax.contour(xs, ys, masked.T, levels=levels, colors="white", linewidths=0.6,
                       alpha=0.7, zorder=2.5)
    handles = [Patch(facecolor="black", label="C-obstacle" if view.sc else "obstacle"),
               Patch(facecolor=draw.UNREACHED_COLOUR, edgecolor="#888888",
                     label=f"never activated ({int(((act <= 0) & ~occ).sum())} free cells)")]
    if view.sc:
        draw.draw_obstacles(ax, view.sc, filled=False, numbers=False, zorder=3)
    hol = view.paths.get("holonomic")
    if hol is not None and len(hol):
        handles += ax.plot(hol[:, 0], hol[:, 1], "-", color="white", linewidth=2.2, zorder=4,
                           path_effects=[draw.pe.withStroke(linewidth=3.6, foreground="black")],
                           label="holonomic path" + (" (x-y projection)" if f.has_theta else ""))
    handles += draw.start_goal_markers(ax, view.field_start_xy(), view.field_goal_xy())
    view.setup_axes(ax)
    cb = fig.colorbar(im, ax=ax, shrink=0.85, pad=0.02)
    cb.set_label("equilibrium activation x_i  (grid distance to the goal + 1)")
    draw.legend_below(ax, handles)
    where = f" at {view.slice_text()}" if f.has_theta else ""
    _title(ax, fig, view, f"Potential field of '{f.name}'{where}: "
                          f"{int((f.activation > 0).sum())} neurons active")
    fig.tight_layout()
    draw.save(fig, out)
    return out


# --- Figures 5.2, 5.4, 5.6 -------------------------------------------------------------

def _pose_indices(path, verts, cell):
    """Indices of regularly spaced poses along a path (first and last included)."""
    k = len(path)
    if k <= 2:
        return list(range(k))
    seglen = np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1])).sum()
    size = max(2.0 * draw.robot_radius(verts or [(0, 0)]), 3 * cell)
    n = int(np.clip(round(seglen / (1.15 * size)), 4, 40))
    return sorted(set(np.round(np.linspace(0, k - 1, n + 1)).astype(int).tolist()))


def path_figure(view, out):
    sc = view.sc
    fig, ax = draw.new_figure(view.figsize())
    draw.draw_workspace(ax, sc)
    draw.draw_obstacles(ax, sc, filled=True, numbers=True)
    verts = view.robot_vertices
    point_robot = draw.robot_radius(verts or [(0, 0)]) < 0.5 * view.field.cell_size[0]
    arrow_len = max(0.6, 0.85 * draw.robot_length(verts or [(0, 0)]))
    handles = []
    cmap = plt.get_cmap("viridis")
    hol = view.paths.get("holonomic")
    car = view.paths.get("carlike")
    for kind, path, colour in (("carlike", car, draw.CARLIKE_COLOUR),
                               ("holonomic", hol, draw.PATH_COLOUR)):
        if path is None or not len(path):
            continue
        idx = _pose_indices(path, verts, view.field.cell_size[0])
        for n, i in enumerate(idx):
            x, y, t = path[i]
            c = colour if kind == "carlike" else cmap(0.1 + 0.8 * n / max(len(idx) - 1, 1))
            draw.draw_pose(ax, None if point_robot else verts, x, y, t, c,
                           fill_alpha=0.0 if kind == "carlike" else 0.22,
                           lw=1.0, arrow=not point_robot, arrow_len=arrow_len, zorder=4)
        style = "--" if kind == "carlike" else "-"
        turn = np.degrees(np.ptp(np.unwrap(path[:, 2])))
        length = np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1])).sum()
        name = "car-like path" if kind == "carlike" else "holonomic path"
        handles += ax.plot(path[:, 0], path[:, 1], style, color=colour, linewidth=2.0,
                           zorder=5, label=f"{name}: {len(path)} poses, length {length:.1f}"
                                           + (f", θ range {turn:.0f}°" if turn > 0.5 else ""))
        if not point_robot:
            handles.append(MplPolygon([[0, 0]], facecolor=(0, 0, 0, 0),
                                      edgecolor=colour if kind == "carlike" else cmap(0.5),
                                      label=f"robot footprint on the {name}"))
    sp, gp = view.start_pose(), view.goal_pose()
    handles += draw.start_goal_markers(ax, sp[:2] if sp else None, gp[:2] if gp else None)
    if not point_robot:
        handles.append(Line2D([], [], marker=r"$\rightarrow$", color="black", linestyle="",
                              markersize=12, label="heading (robot +x axis)"))
    draw.legend_below(ax, handles, ncol=2)
    draw.workspace_axes(ax, sc)
    if point_robot:
        what = "point robot"
    elif view.field.has_theta:
        what = "robot translating and rotating freely"
    else:
        what = f"robot translating at {view.slice_text()}"
    _title(ax, fig, view, f"Collision-free path of {view.robot} ({what})")
    fig.tight_layout()
    draw.save(fig, out)
    return out


# --- Figure 5.7 ------------------------------------------------------------------------

def reversal_indices(directions):
    """Rows where the direction of travel changes: the cusps of a car-like path."""
    d = np.asarray(directions)
    return [int(k) for k in np.nonzero(d[1:] != d[:-1])[0] + 1]


def carlike_figure(view, out):
    """The car's footprints along its Reeds-Shepp path, reversals marked (Figure 5.7).
    Returns (out, number of reversals marked)."""
    sc = view.sc
    car = view.paths["carlike"]
    dirs = view.run.directions.get(view.robot, {}).get("carlike")
    if dirs is None:
        dirs = np.ones(len(car))
    attrs = view.run.path_attrs.get(view.robot, {}).get("carlike", {})
    fig, ax = draw.new_figure(view.figsize())
    draw.draw_workspace(ax, sc)
    draw.draw_obstacles(ax, sc, filled=True, numbers=True)
    verts = view.robot_vertices
    arrow_len = max(0.5, 0.6 * draw.robot_length(verts or [(0, 0)]))
    handles = []
    hol = view.paths.get("holonomic")
    if hol is not None and len(hol):
        handles += ax.plot(hol[:, 0], hol[:, 1], ":", color="#777777", linewidth=1.2, zorder=3,
                           label="holonomic path it was made from")
    for n, i in enumerate(_pose_indices(car, verts, view.field.cell_size[0])):
        draw.draw_pose(ax, verts, *car[i], draw.CARLIKE_COLOUR, fill_alpha=0.08, lw=0.9,
                       arrow=True, arrow_len=arrow_len, zorder=4)
    # Forward stretches solid, reverse ones dashed: a run of rows per direction, each
    # including the row where the next run starts.
    starts = [0] + reversal_indices(dirs) + [len(car) - 1]
    seen = set()
    for a, b in zip(starts[:-1], starts[1:]):
        forward = dirs[a] > 0
        label = None if forward in seen else ("forward" if forward else "reverse")
        seen.add(forward)
        line = ax.plot(car[a:b + 1, 0], car[a:b + 1, 1], "-" if forward else "--",
                       color=draw.CARLIKE_COLOUR if forward else "#5e3c99", linewidth=2.0,
                       zorder=5, label=label)
        if label:
            handles += line
    cusps = reversal_indices(dirs)
    if cusps:
        handles += ax.plot(car[cusps, 0], car[cusps, 1], "X", color="#d7191c", markersize=10,
                           markeredgecolor="black", zorder=7,
                           label=f"reversal ({len(cusps)})")
    handles.append(MplPolygon([[0, 0]], facecolor=(0, 0, 0, 0), edgecolor=draw.CARLIKE_COLOUR,
                              label="car footprint"))
    sp, gp = view.start_pose(), view.goal_pose()
    handles += draw.start_goal_markers(ax, sp[:2] if sp else None, gp[:2] if gp else None)
    draw.legend_below(ax, handles, ncol=3)
    draw.workspace_axes(ax, sc)
    length = np.hypot(np.diff(car[:, 0]), np.diff(car[:, 1])).sum()
    radius = attrs.get("turning_radius")
    what = f"turning radius {float(radius):g}, " if radius else ""
    pieces = attrs.get("pieces")
    what += f"{pieces} Reeds-Shepp pieces, " if pieces else ""
    _title(ax, fig, view, f"Car-like path of {view.robot} ({what}length {length:.1f}, "
                          f"{len(cusps)} reversal{'s' if len(cusps) != 1 else ''})")
    fig.tight_layout()
    draw.save(fig, out)
    return out, len(cusps)
