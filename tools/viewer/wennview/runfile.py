"""Reading a wenn run file (docs/RUN_FILE.md) into plain numpy arrays.

Everything a drawing needs is read here, once, and the file is closed again: the
drawings never touch h5py. Problems are reported as RunFileError with a short
message (the caller prefixes the file name).
"""
import os
from dataclasses import dataclass, field

import numpy as np

# The versions of docs/RUN_FILE.md the viewer reads: 2 stores wavefront indices as
# uint32 and declares the weight encoding, neither of which the viewer's figures need.
FORMAT_VERSIONS = (1, 2, 3)


class RunFileError(Exception):
    pass


def _text(v):
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape == ():
        return _text(v[()])
    return str(v)


@dataclass
class Field:
    name: str
    dims: tuple
    axes: list
    periodic: np.ndarray
    cell_size: np.ndarray
    first_centre: np.ndarray
    mode: str
    neighbourhood: str
    cycles: int
    goal: tuple
    start: tuple            # None when the run had no start
    occupancy: np.ndarray   # uint8[dims] (None when read without arrays)
    activation: np.ndarray  # int32[dims] (None when read without arrays)
    neurons: np.ndarray     # int64[M] (None when read without arrays)
    offsets: np.ndarray     # int64[C+1]
    fixed_theta: float = None  # radians: the one orientation of a 2-D planning field

    def axes_text(self):
        return ",".join(self.axes)

    @property
    def ndim(self):
        return len(self.dims)

    @property
    def has_theta(self):
        return self.ndim == 3 and self.axes[2] == "theta"

    @property
    def is_coordination(self):
        """The coordination space of several robots: one axis per robot (robot_1, ...),
        its cells along its path, not a place in the workspace."""
        return self.name == "coordination" or all(a.startswith("robot_") for a in self.axes)

    def wavefront_sizes(self):
        return np.diff(self.offsets)

    def wave_index(self):
        """int32[dims]: the wavefront in which each neuron turned active, -1 = never."""
        w = np.full(int(np.prod(self.dims)), -1, dtype=np.int32)
        sizes = self.wavefront_sizes()
        w[self.neurons] = np.repeat(np.arange(len(sizes), dtype=np.int32), sizes)
        return w.reshape(self.dims)

    def centre(self, axis, index):
        return self.first_centre[axis] + np.asarray(index) * self.cell_size[axis]

    def extent_xy(self):
        """(left, right, bottom, top) of the x, y cells in world units."""
        x0 = self.first_centre[0] - self.cell_size[0] / 2
        y0 = self.first_centre[1] - self.cell_size[1] / 2
        return (x0, x0 + self.dims[0] * self.cell_size[0],
                y0, y0 + self.dims[1] * self.cell_size[1])

    def grid_to_world(self, g):
        return tuple(float(self.centre(a, g[a])) for a in range(min(2, len(g))))

    def theta_of(self, k):
        """World theta (radians) of slice k of a theta axis."""
        return float(self.centre(2, k))

    def theta_slice_nearest(self, theta):
        """Index of the theta slice nearest theta (radians), wrapping on 2 pi."""
        n = self.dims[2]
        t = np.array([self.theta_of(k) for k in range(n)])
        d = np.angle(np.exp(1j * (t - theta)))
        return int(np.argmin(np.abs(d)))


@dataclass
class Schedule:
    """/schedule and /schedule_samples: the coordinated motion of R robots in T steps."""
    robots: list            # ["robot_1", ...], R names
    poses: np.ndarray       # float64[T, R, 3]: x, y, theta (radians) of robot r at step t
    samples: np.ndarray     # float64[T, R]: sample index along each robot's path, or None
    motion: str = ""
    spacing: float = None

    @property
    def steps(self):
        return self.poses.shape[0]

    def arrival(self, r):
        """The first step from which robot r stays at its last pose."""
        if self.samples is not None:
            s = self.samples[:, r]
            moving = np.nonzero(s != s[-1])[0]
        else:
            p = self.poses[:, r, :]
            moving = np.nonzero(np.abs(p - p[-1]).max(axis=1) > 1e-12)[0]
        return int(moving[-1]) + 1 if len(moving) else 0

    def waits(self, r):
        """Steps before its arrival in which robot r does not move."""
        end = self.arrival(r)
        if self.samples is not None:
            d = np.diff(self.samples[:end + 1, r]) == 0
        else:
            p = self.poses[:end + 1, r, :]
            d = np.abs(np.diff(p, axis=0)).max(axis=1) <= 1e-12
        return int(d.sum())


@dataclass
class RunFile:
    path: str
    attrs: dict
    fields: dict = field(default_factory=dict)      # name -> Field, file order
    scenario_text: str = None
    # /problem_*: the scenario's planning problem as numbers (name without the prefix ->
    # (array, attrs)), from files that have it; the viewer draws from it rather than
    # parsing /scenario
    problem: dict = None
    paths: dict = field(default_factory=dict)       # robot -> {kind: float64[K,3]}
    # robot -> {kind: float64[K]}: the direction of travel (+1/-1), for K x 4 paths
    directions: dict = field(default_factory=dict)
    path_attrs: dict = field(default_factory=dict)  # robot -> {kind: {name: text}}
    schedule: Schedule = None  # the coordinated motion of several robots, when there is one

    def field_names(self):
        return list(self.fields)

    def default_field(self, robot=None):
        if robot and robot in self.fields:
            return robot
        for name in self.fields:
            if name != "coordination":
                return name
        return next(iter(self.fields))

    def select_field(self, name=None, robot=None):
        if name is None:
            name = self.default_field(robot)
        if name not in self.fields:
            raise RunFileError(f"no field '{name}' (the file has: {', '.join(self.fields)})")
        return self.fields[name]

    def coordination_field(self):
        return next((f for f in self.fields.values() if f.is_coordination), None)


def _attr(group, name, where, required=True):
    if name not in group.attrs:
        if required:
            raise RunFileError(f"{where}: attribute '{name}' missing")
        return None
    return group.attrs[name]


def neurons_in_range(neurons, size):
    """Whether every neuron index of a piece of the wavefront log names one of the field's
    `size` neurons (the whole log here, a hyperslab of it in animation.py)."""
    return not len(neurons) or (neurons.min() >= 0 and neurons.max() < size)


def _read_field(name, g, arrays=True):
    where = f"/fields/{name}"
    dims = tuple(int(d) for d in np.atleast_1d(_attr(g, "dims", where)))
    for ds in ("occupancy", "activation", "wavefronts/neurons", "wavefronts/offsets"):
        if ds not in g:
            raise RunFileError(f"{where}: dataset '{ds}' missing")
    axes_attr = _attr(g, "axes", where, required=False)
    axes = (_text(axes_attr).split(",") if axes_attr is not None
            else ["x", "y", "theta"][:len(dims)])
    axes = [a.strip() for a in axes]
    d = len(dims)

    def vec(attr_name, default):
        v = _attr(g, attr_name, where, required=False)
        v = np.asarray(default if v is None else v, dtype=float).reshape(-1)
        if len(v) != d:
            raise RunFileError(f"{where}: attribute '{attr_name}' has {len(v)} values, "
                               f"dims has {d}")
        return v

    cell_size = vec("cell_size", [1.0] * d)
    first_centre = vec("first_centre", [0.5] * d)
    periodic = np.asarray(_attr(g, "periodic", where, required=False)
                          if "periodic" in g.attrs else [0] * d).reshape(-1)
    if g["occupancy"].shape != dims or g["activation"].shape != dims:
        raise RunFileError(f"{where}: occupancy/activation shape differs from dims {dims}")
    occupancy = g["occupancy"][...] if arrays else None
    activation = g["activation"][...] if arrays else None
    neurons = g["wavefronts/neurons"][...].astype(np.int64) if arrays else None
    offsets = g["wavefronts/offsets"][...].astype(np.int64)
    log_length = g["wavefronts/neurons"].shape[0] if g["wavefronts/neurons"].ndim == 1 else -1
    if len(offsets) < 1 or offsets[0] != 0 or offsets[-1] != log_length \
            or (np.diff(offsets) < 0).any():
        raise RunFileError(f"{where}: wavefronts/offsets inconsistent with neurons")
    if arrays and not neurons_in_range(neurons, int(np.prod(dims))):
        raise RunFileError(f"{where}: wavefronts/neurons out of range")
    goal = _attr(g, "goal", where, required=False)
    start = _attr(g, "start", where, required=False)
    cycles = _attr(g, "cycles", where, required=False)
    mode = _attr(g, "mode", where, required=False)
    nb = _attr(g, "neighbourhood", where, required=False)
    return Field(
        name=name, dims=dims, axes=axes, periodic=periodic, cell_size=cell_size,
        first_centre=first_centre, mode=_text(mode) if mode is not None else "",
        neighbourhood=_text(nb) if nb is not None else "",
        cycles=int(cycles) if cycles is not None else len(offsets) - 1,
        goal=tuple(int(v) for v in np.atleast_1d(goal)) if goal is not None else None,
        start=tuple(int(v) for v in np.atleast_1d(start)) if start is not None else None,
        occupancy=occupancy.astype(np.uint8) if arrays else None,
        activation=activation.astype(np.int32) if arrays else None,
        neurons=neurons, offsets=offsets,
        fixed_theta=(float(np.asarray(g.attrs["fixed_theta"]).reshape(-1)[0])
                     if "fixed_theta" in g.attrs else None))


def read(path, arrays=True):
    """Reads and validates a run file; raises RunFileError. With arrays=False the fields'
    occupancy, activation and wavefront neurons stay in the file (None here), for a
    reader that streams them (animation.py): a 4096 x 4096 run holds 240 MB of them."""
    if not os.path.exists(path):
        raise RunFileError("no such file")
    if os.path.isdir(path):
        raise RunFileError("is a directory, not a run file")
    if not os.access(path, os.R_OK):
        raise RunFileError("cannot be read (permission denied)")
    import h5py  # imported here: a missing file is reported without this cost
    try:
        f = h5py.File(path, "r")
    except OSError:
        raise RunFileError("not an HDF5 file (or unreadable)")
    with f:
        fmt = f.attrs.get("format")
        if fmt is None or _text(fmt) != "wenn run file":
            raise RunFileError("not a wenn run file (root attribute 'format' is not "
                               "'wenn run file')")
        version = f.attrs.get("format_version")
        if version is None or int(np.asarray(version).reshape(-1)[0]) not in FORMAT_VERSIONS:
            raise RunFileError(f"unsupported format_version {version} (this viewer reads "
                               f"{FORMAT_VERSIONS[0]} to {FORMAT_VERSIONS[-1]})")
        rf = RunFile(path=path, attrs={k: _text(v) if isinstance(v, (bytes, str)) else v
                                       for k, v in f.attrs.items()})
        try:
            if "fields" not in f or not len(f["fields"]):
                raise RunFileError("no fields in /fields")
            for name in f["fields"]:
                rf.fields[name] = _read_field(name, f["fields"][name], arrays)
            if "scenario" in f:
                rf.scenario_text = _text(f["scenario"][()])
            if "problem_workspace" in f:
                rf.problem = {name[len("problem_"):]: (
                    np.asarray(f[name][...], dtype=float),
                    {k: _text(v) if isinstance(v, (bytes, str)) else float(v)
                     for k, v in f[name].attrs.items()})
                    for name in f if name.startswith("problem_")}
            if "paths" in f:
                for robot in f["paths"]:
                    kinds, dirs, attrs = {}, {}, {}
                    for kind in f["paths"][robot]:
                        ds = f["paths"][robot][kind]
                        a = np.asarray(ds[...], dtype=float)
                        attrs[kind] = {k: _text(v) for k, v in ds.attrs.items()}
                        if a.ndim != 2 or a.shape[1] < 2:
                            raise RunFileError(f"/paths/{robot}/{kind}: expected K x 3 rows")
                        if a.shape[1] == 2:
                            a = np.column_stack([a, np.zeros(len(a))])
                        if a.shape[1] >= 4:  # a car-like path: x, y, theta, direction
                            dirs[kind] = a[:, 3]
                        kinds[kind] = a[:, :3]
                    rf.paths[robot] = kinds
                    rf.directions[robot] = dirs
                    rf.path_attrs[robot] = attrs
            if "schedule" in f:
                rf.schedule = _read_schedule(f)
        except (KeyError, OSError, TypeError, ValueError) as e:
            raise RunFileError(f"damaged run file ({e})")
    return rf


def _read_schedule(f):
    import h5py
    ds = f["schedule"]
    if not isinstance(ds, h5py.Dataset):
        raise RunFileError("/schedule: expected a dataset, found a group")
    poses = np.asarray(ds[...], dtype=float)
    if poses.ndim != 3 or poses.shape[2] != 3 or poses.shape[0] < 1 or poses.shape[1] < 1:
        raise RunFileError(f"/schedule: expected T x R x 3 values, found shape {poses.shape}")
    if not np.isfinite(poses).all():
        raise RunFileError("/schedule: values that are not finite")
    t, r = poses.shape[:2]
    names = ds.attrs.get("robots")
    robots = [n.strip() for n in _text(names).split(",")] if names is not None else []
    if names is None:
        robots = [f"robot_{i + 1}" for i in range(r)]
    elif len(robots) != r:
        raise RunFileError(f"/schedule: attribute 'robots' names {len(robots)} robots, "
                           f"the dataset has {r}")
    samples = None
    if "schedule_samples" in f:
        samples = np.asarray(f["schedule_samples"][...], dtype=float)
        if samples.shape != (t, r):
            raise RunFileError(f"/schedule_samples: shape {samples.shape}, /schedule has "
                               f"{t} steps of {r} robots")
    spacing = ds.attrs.get("spacing")
    motion = ds.attrs.get("motion")
    return Schedule(robots=robots, poses=poses, samples=samples,
                    motion=_text(motion) if motion is not None else "",
                    spacing=float(np.asarray(spacing).reshape(-1)[0])
                    if spacing is not None else None)
