"""The wavefront expanding, as a GIF: one frame per cycle or per N cycles.

Frames are drawn at the size of the picture, not of the field: each picture pixel is a
block of s x s neurons (s = 1 while the field fits the panel), and the wavefront log is
read once, in order, by hyperslab, each frame accumulated from the last. A block shows,
in this order: white when one of its neurons is in the frame's wavefront; the colour of
the activation of the last of its neurons to turn active (the highest, for SAPF) when
one is active; black when most of its neurons are obstacles; grey. At s = 1 this is the
state of `wenn replay --cycle K` neuron by neuron.
"""
import math

import h5py

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.cm import ScalarMappable
from PIL import Image

from . import draw, runfile
from .draw import plt

NOT_YET = np.array([0.62, 0.62, 0.62])
OBSTACLE = np.array([0.0, 0.0, 0.0])
FRONT = np.array([1.0, 1.0, 1.0])
FPS = 12
MAX_SLICES = 6


def frame_cycles(cycles, every, max_frames):
    """The cycles shown: 0, N, 2N, ... and always the last, at most max_frames of them."""
    if cycles <= 0:
        return [], 1
    max_frames = max(1, max_frames)
    n = every if every else max(1, math.ceil(cycles / max_frames))
    frames = list(range(0, cycles, n))
    if len(frames) > max_frames:  # an explicit --every asked for too many
        keep = np.round(np.linspace(0, len(frames) - 1, max_frames)).astype(int)
        frames = [frames[i] for i in keep]
    if frames[-1] != cycles - 1:
        if len(frames) < max_frames:
            frames.append(cycles - 1)
        else:
            frames[-1] = cycles - 1
    return frames, n


def animate(run, field, robot, out, every=None, max_frames=200, scenario=None):
    f = field
    if f.ndim not in (2, 3):
        raise ValueError(f"field '{f.name}' has {f.ndim} axes ({f.axes_text()}): animate "
                         "draws fields of 2 or 3 axes")
    log = _Log(run.path, f)
    act = log.activation
    cmap = plt.get_cmap("turbo")
    vmax = max(int(act.max()), 2) if act.size else 2
    norm = Normalize(vmin=1, vmax=vmax)

    if f.ndim == 3:
        nt = f.dims[2]
        slices = (list(range(nt)) if nt <= MAX_SLICES else
                  sorted(set(np.round(np.linspace(0, nt - 1, MAX_SLICES)).astype(int).tolist())))
    else:
        slices = [None]
    left, right, bottom, top = f.extent_xy()
    ratio = (top - bottom) / max(right - left, 1e-9)
    ns = len(slices)
    # Layout in inches: panels in a row, a colour bar on the right.
    panel_w = 6.4 if ns == 1 else 2.3
    panel_h = panel_w * ratio
    gap = 0.25 if ns > 1 else 0.0
    ml, mr, mb, mt = 0.75, 1.25, 0.75, 0.75 if ns == 1 else 0.85
    fig_w = ml + ns * panel_w + (ns - 1) * gap + mr
    fig_h = mb + panel_h + mt
    dpi = 80 if ns == 1 else 75
    fig = plt.figure(figsize=(fig_w, fig_h), dpi=dpi)
    axes = [fig.add_axes(((ml + n * (panel_w + gap)) / fig_w, mb / fig_h,
                          panel_w / fig_w, panel_h / fig_h)) for n in range(ns)]
    cax = fig.add_axes(((fig_w - mr + 0.2) / fig_w, mb / fig_h, 0.16 / fig_w, panel_h / fig_h))
    block = max(1, math.ceil(max(f.dims[0] / (panel_w * dpi), f.dims[1] / (panel_h * dpi))))
    panels = [_Panel(f, log.occupancy, s, block) for s in slices]
    images = []
    dynamic = []  # what changes from frame to frame, redrawn over a saved background
    # A coordination field's axes are sample indices along the robots' paths, not the
    # workspace: no path is drawn on it, but the schedule is (on a 2-D one).
    coord = f.is_coordination
    hol = None if coord else run.paths.get(robot, {}).get("holonomic")
    car = None if coord else run.paths.get(robot, {}).get("carlike")
    sched = (run.schedule.samples if coord and f.ndim == 2 and run.schedule is not None
             else None)
    no_scenario = run.scenario_text is None and not coord

    for ax, s in zip(axes, slices):
        im = ax.imshow(np.zeros((panels[0].by, panels[0].bx, 3)),
                       origin="lower", extent=(left, right, bottom, top),
                       interpolation="nearest", animated=True)
        images.append(im)
        over = []
        if hol is not None and len(hol):
            over += ax.plot(hol[:, 0], hol[:, 1], "-", color="#ff2fd0",
                            linewidth=1.6 if s is None else 1.0,
                            path_effects=[draw.pe.withStroke(linewidth=2.6 if s is None else 1.8,
                                                             foreground="black")])
        if car is not None and len(car):
            over += ax.plot(car[:, 0], car[:, 1], "-", color=draw.CARLIKE_COLOUR,
                            linewidth=1.6 if s is None else 1.0,
                            path_effects=[draw.pe.withStroke(linewidth=2.6 if s is None else 1.8,
                                                             foreground="black")])
        if sched is not None and sched.shape[1] == 2:
            over += ax.plot(f.centre(0, sched[:, 0]), f.centre(1, sched[:, 1]), "-",
                            color="#ff7f00", linewidth=1.6,
                            path_effects=[draw.pe.withStroke(linewidth=2.6, foreground="black")])
        if f.goal is not None and (s is None or f.goal[2] == s):
            over += ax.plot(*f.grid_to_world(f.goal), "*", color=draw.GOAL_COLOUR,
                            markeredgecolor="white", markersize=12 if s is None else 8)
        if f.start is not None and (s is None or len(f.start) < 3 or f.start[2] == s):
            over += ax.plot(*f.grid_to_world(f.start), "o", color=draw.START_COLOUR,
                            markeredgecolor="white", markersize=8 if s is None else 5)
        for a in over:
            a.set_animated(True)
        dynamic.append((im, over))
        ax.set_aspect("equal")
        ax.set_xlim(left, right)
        ax.set_ylim(bottom, top)
        if no_scenario:
            ax.invert_yaxis()
        if s is not None:
            ax.set_title(f"θ = {math.degrees(f.theta_of(s)):.0f}°" if f.has_theta
                         else f"{f.axes[2]} = {s}", fontsize=10)
            ax.tick_params(labelsize=7)
        if coord:
            xlabel, ylabel = f"{f.axes[0]} (sample)", f"{f.axes[1]} (sample)"
        elif no_scenario:
            xlabel, ylabel = "x (column)", "y (row from the top)"
        else:
            xlabel, ylabel = "x (world units)", "y (world units)"
        ax.set_xlabel(xlabel, fontsize=10 if s is None else 8)
        if ax is axes[0]:
            ax.set_ylabel(ylabel, fontsize=10 if s is None else 8)
        else:
            ax.set_yticklabels([])
    sm = ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, cax=cax)
    cb.set_label("equilibrium activation" if ns > 1 else
                 "equilibrium activation (distance to goal + 1)", fontsize=8)
    cb.ax.tick_params(labelsize=7)
    title = fig.text(0.5, 1 - 0.2 / fig_h, "", ha="center", va="top", fontsize=11,
                     animated=True)
    fig.text(0.01, 0.08 / fig_h, "white: the current wavefront   grey: not yet active   "
             "black: obstacle" + ("   magenta: path" if hol is not None else "")
             + ("   orange: car-like path" if car is not None else "")
             + ("   orange: the schedule" if sched is not None else ""),
             fontsize=7, color="#333333", va="bottom")
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)

    cycles = len(f.offsets) - 1
    frames, n = frame_cycles(cycles, every, max_frames)
    if not frames:
        plt.close(fig)
        raise ValueError(f"field '{f.name}' has no wavefronts to animate")
    sizes = f.wavefront_sizes()
    cum = np.cumsum(sizes)
    pictures = []
    done = 0  # wavefronts 0..done-1 are in the panels
    for c in frames:
        for p in panels:
            p.front[:] = False
        neurons = log.read(int(f.offsets[done]), int(f.offsets[c + 1]))
        front_from = int(f.offsets[c] - f.offsets[done])
        for p in panels:
            p.add(neurons, act, front_from)
        done = c + 1
        fig.canvas.restore_region(background)
        for (im, over), ax, p in zip(dynamic, axes, panels):
            im.set_data(p.rgb(cmap, norm))
            ax.draw_artist(im)
            for a in over:
                ax.draw_artist(a)
        title.set_text(f"{f.name}: cycle {c + 1} of {cycles}  —  wavefront {c}: "
                       f"{int(sizes[c])} neurons, {int(cum[c])} active")
        fig.draw_artist(title)
        buf = np.asarray(fig.canvas.buffer_rgba())[..., :3]
        # Palette now, as the GIF writer would at the end: a byte a pixel kept, not three.
        pictures.append(Image.fromarray(buf).convert("P", palette=Image.Palette.ADAPTIVE))
    log.close()
    plt.close(fig)
    durations = [int(1000 / FPS)] * len(pictures)
    durations[-1] = 1500  # rest on the equilibrium
    pictures[0].save(out, save_all=True, append_images=pictures[1:], duration=durations,
                     loop=0, optimize=False)
    return out, len(frames), n


class _Log:
    """A field's arrays as the animation reads them: occupancy and activation whole (one
    byte and one activation a neuron), the wavefront log by hyperslab, in order."""

    def __init__(self, path, field):
        try:
            self.file = h5py.File(path, "r")
            g = self.file[f"fields/{field.name}"]
            self.occupancy = g["occupancy"][...].reshape(-1)
            self.activation = g["activation"][...].reshape(-1)
        except (OSError, KeyError) as e:
            raise ValueError(f"/fields/{field.name}: cannot be read ({e})")
        self.neurons = g["wavefronts/neurons"]
        self.size = int(np.prod(field.dims))

    def read(self, a, b):
        n = self.neurons[a:b].astype(np.int64)
        if not runfile.neurons_in_range(n, self.size):
            raise ValueError("wavefronts/neurons out of range")
        return n

    def close(self):
        self.file.close()


class _Panel:
    """One panel's picture: the blocks of s x s neurons of a 2-D field, or of one layer of
    a 3-D one, with what the wavefronts read so far made of them."""

    def __init__(self, f, occupancy, layer, s):
        self.dims, self.layer, self.s = f.dims, layer, s
        X, Y = f.dims[0], f.dims[1]
        self.bx, self.by = -(-X // s), -(-Y // s)
        occ = occupancy.reshape(f.dims)
        occ = occ if layer is None else occ[:, :, layer]
        # Most of the block's neurons obstacles (cells past the border count as free).
        pad = np.zeros((self.bx * s, self.by * s), dtype=np.uint16 if s < 256 else np.int64)
        pad[:X, :Y] = occ > 0
        counts = pad.reshape(self.bx, s, self.by, s).sum(axis=(1, 3))
        self.obstacle = counts * 2 > s * s
        self.active = np.zeros((self.bx, self.by), dtype=bool)
        self.value = np.zeros((self.bx, self.by), dtype=float)
        self.front = np.zeros((self.bx, self.by), dtype=bool)

    def add(self, neurons, activation, front_from):
        """Marks the neurons (in log order) active; those from front_from on are the
        frame's wavefront."""
        values = activation[neurons]
        if len(self.dims) == 3:
            nt = self.dims[2]
            keep = neurons % nt == self.layer
            idx = np.nonzero(keep)[0]
            cells = neurons[idx] // nt
            values = values[idx]
            is_front = idx >= front_from
        else:
            cells = neurons
            is_front = np.arange(len(neurons)) >= front_from
        Y = self.dims[1]
        b = (cells // Y // self.s) * self.by + (cells % Y) // self.s
        self.active.reshape(-1)[b] = True
        # Fancy assignment keeps the last write: the log's order, the latest neuron.
        self.value.reshape(-1)[b] = values
        self.front.reshape(-1)[b[is_front]] = True

    def rgb(self, cmap, norm):
        """The picture, rows up (imshow origin lower): [y][x][rgb]."""
        img = np.empty((self.bx, self.by, 3))
        img[...] = NOT_YET
        img[self.obstacle] = OBSTACLE
        a = self.active
        img[a] = np.asarray(cmap(norm(np.maximum(self.value[a], 1))))[:, :3]
        img[self.front] = FRONT
        return np.transpose(img, (1, 0, 2))
