#!/usr/bin/python3
"""wenn_view: draws the figures of a wenn run file (docs/RUN_FILE.md), from the file alone.

  wenn_view.py figures RUN.h5 --out DIR [--field NAME] [--robot robot_1]
      workspace.png   the workspace, numbered obstacles, start and goal   (Figure 5.1)
      cspace.png      the C-obstacles at the start's orientation          (Figure 5.3)
      cspace_stack.png  3-D fields: the C-obstacles stacked over theta    (Figure 5.5)
      field.png       the potential field (equilibrium activation)
      path.png        the path(s) with robot footprints and headings   (Figures 5.2/5.4/5.6)
      carlike.png     a car-like path: footprints, forward/reverse, reversals (Figure 5.7)
    and when the file has /schedule (several robots coordinated; section 5.3, Figures
    5.8-5.19: these three for each of cases 5-8):
      coordination_start.png  every robot's polygon at its start, goals dashed
      coordination_paths.png  the physical paths in 2-D with footprints
      coordination_time.png   3-D: each robot's polygon at every step (every n-th when
                              there are many), time upwards; darker where it waits
      coordination_diagram.png  two robots: the coordination diagram, collisions dark,
                              the schedule on top (section 4.6.3)
      coordination_pairs.png  3 to 6 robots: a panel per pair, the cells blocked whatever
                              the other robots' samples, the schedule projected
      coordination.gif        all robots moving (as `motion`, at most 200 frames)
    A coordination field (--field coordination; axes robot_1,robot_2,...) is not a place in
    the workspace: cspace.png, cspace_stack.png and field.png are skipped for it.
  wenn_view.py animate RUN.h5 --out FILE.gif [--field NAME] [--every N] [--max-frames 200]
      the wavefront expanding, one frame per N cycles (fields of 2 or 3 axes)
  wenn_view.py motion RUN.h5 --out FILE.gif [--every N] [--max-frames 200]
      all robots of a coordinated run moving, one frame per step (or per N steps)
  wenn_view.py dynamics RUN.h5 [RUN2.h5 ...] --out FILE.png [--labels a,b]
      wavefront size against cycle, one line per run
  wenn_view.py serve [RUN.h5 [RUN2.h5]] [--port P]
      the replay page (tools/viewer/web/) on http://127.0.0.1:P (P free when omitted),
      opening the files side by side; prints the page's URL and serves until Ctrl-C

A missing or unreadable file, or one that is not a run file, is reported on one line
of stderr ("wenn_view: FILE: ...") with exit status 2.
"""
import argparse
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from wennview import runfile, scenario as scenario_mod  # noqa: E402

PROG = "wenn_view"


class Failure(Exception):
    def __init__(self, where, message):
        super().__init__(f"{where}: {message}")


def load(path, arrays=True):
    try:
        return runfile.read(path, arrays)
    except runfile.RunFileError as e:
        raise Failure(path, str(e))


def parse_scenario(run):
    """The run's scenario: from /problem_* when the file has it, else (older files, or
    files written by other tools) parsed from /scenario's text."""
    try:
        if run.problem is not None:
            return scenario_mod.from_problem(run.problem)
        if run.scenario_text is None:
            return None
        return scenario_mod.parse(run.scenario_text)
    except scenario_mod.ScenarioError as e:
        raise Failure(run.path, f"/scenario: {e}" if run.problem is None else str(e))


def select(run, name, robot=None):
    try:
        return run.select_field(name, robot)
    except runfile.RunFileError as e:
        raise Failure(run.path, str(e))


def same_file(a, b):
    try:
        return os.path.samefile(a, b)
    except OSError:  # either is missing: they cannot be one file
        return False


def out_dir(path, inputs=()):
    # No command writes over a file it reads: the folder is no input, and no input lies in
    # it under a picture's name, which a figure would replace.
    for i in inputs:
        if same_file(path, i):
            raise Failure(path, f"expected --out to name a folder, not the run file it reads "
                                f"({i}); the input is left as it was")
        if os.path.splitext(i)[1] in (".png", ".gif") and \
                same_file(os.path.dirname(os.path.abspath(i)), path):
            raise Failure(path, f"expected --out to name a folder that holds none of the files "
                                f"it reads, got the one holding {i}, which a figure could "
                                f"replace; the input is left as it was")
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as e:
        raise Failure(path, f"cannot create the output folder ({e.strerror})")
    if not os.access(path, os.W_OK):
        raise Failure(path, "output folder is not writable")
    return path


def out_file(path, inputs=()):
    for i in inputs:
        if same_file(path, i):
            raise Failure(path, f"expected --out to name a file other than the run file it "
                                f"reads ({i}), got the same file; the input is left as it was")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise Failure(path, f"no folder {folder} to write into")
    return path


def cmd_figures(a):
    run = load(a.run)
    sc = parse_scenario(run)
    robot = a.robot or "robot_1"
    if a.robot is not None:
        ri = int(robot.rsplit("_", 1)[1]) - 1 if robot.rsplit("_", 1)[-1].isdigit() else -1
        if robot not in run.fields and robot not in run.paths and \
                not (sc is not None and 0 <= ri < max(len(sc.robots), len(sc.starts))):
            raise Failure(run.path, f"no robot '{robot}' (no field, path or scenario entry)")
    a.robot = robot
    field = select(run, a.field, a.robot)
    folder = out_dir(a.out, [a.run])
    from wennview import figures  # matplotlib is loaded only from here on
    view = figures.View(run, field, sc, a.robot)
    written = []

    def emit(name, fn):
        written.append(fn(view, os.path.join(folder, name)))
        print(f"wrote {written[-1]}")

    if sc is not None and sc.workspace is not None:
        emit("workspace.png", figures.workspace)
    else:
        print("note: no /scenario workspace in the file: workspace.png skipped")
    if field.is_coordination:
        print(f"note: field {field.name} is the coordination space (axes "
              f"{field.axes_text()}), not a place in the workspace: cspace.png, "
              "cspace_stack.png and field.png skipped (see coordination_*.png)")
        if a.robot in run.fields:  # the path figures use the robot's own field
            view = figures.View(run, run.fields[a.robot], sc, a.robot)
    else:
        emit("cspace.png", figures.cspace)
        if field.has_theta:
            emit("cspace_stack.png", figures.cspace_stack)
        elif field.ndim == 3:
            print(f"note: field {field.name} has axes {field.axes_text()}, not x,y,theta: "
                  "cspace_stack.png skipped")
        emit("field.png", figures.field_map)
    if sc is None or sc.workspace is None:
        print("note: no /scenario in the file: path.png skipped")
    elif "holonomic" not in view.paths:
        print(f"note: no /paths/{a.robot}/holonomic in the file: path.png skipped")
    else:
        emit("path.png", figures.path_figure)
    if "carlike" in view.paths and sc is not None and sc.workspace is not None:
        out, cusps = figures.carlike_figure(view, os.path.join(folder, "carlike.png"))
        print(f"wrote {out} ({cusps} reversal{'s' if cusps != 1 else ''} marked)")
    coordination_figures(run, sc, folder)
    return 0


MAX_GROUP_FIGURES = 4


def coordination_figures(run, sc, folder):
    """The figures of several coordinated robots, when the file has /schedule."""
    cf = run.coordination_field()
    if run.schedule is None:
        if cf is not None:
            print("note: no /schedule in the file (the robots were not coordinated): "
                  "coordination_*.png and coordination.gif skipped")
        return
    from wennview import coordination
    motion = coordination.Motion(run, sc)
    for name, fn in (("coordination_start.png", coordination.start_figure),
                     ("coordination_paths.png", coordination.paths_figure),
                     ("coordination_time.png", coordination.time_figure)):
        print(f"wrote {fn(motion, os.path.join(folder, name))}")
    # One field per group of robots that can meet; several are drawn as
    # coordination_N_diagram.png or _pairs.png, the first MAX_GROUP_FIGURES of them.
    fields = sorted((f for f in run.fields.values() if f.is_coordination),
                    key=lambda f: (len(f.name), f.name))  # coordination_2 before _10
    for n, f in enumerate(fields):
        prefix = "coordination" if len(fields) == 1 else f.name
        if n >= MAX_GROUP_FIGURES:
            print(f"note: {len(fields) - n} more coordination fields not drawn")
            break
        if f.ndim == 2:
            print(f"wrote {coordination.diagram_figure(motion, f, os.path.join(folder, prefix + '_diagram.png'))}")
        elif f.ndim <= coordination.MAX_PAIR_ROBOTS:
            print(f"wrote {coordination.pairs_figure(motion, f, os.path.join(folder, prefix + '_pairs.png'))}")
        else:
            print(f"note: the coordination space of {f.ndim} robots is not drawn "
                  f"(coordination_pairs.png is for {coordination.MAX_PAIR_ROBOTS} robots at most)")
    out, frames, n = coordination.motion_gif(motion, os.path.join(folder, "coordination.gif"))
    print(f"wrote {out}: {frames} frames, every {n} step{'s' if n > 1 else ''} "
          f"of {run.schedule.steps}")


def cmd_animate(a):
    run = load(a.run, arrays=False)  # the animation streams the wavefront log itself
    field = select(run, a.field, a.robot)
    if a.every is not None and a.every < 1:
        raise Failure(a.out, "--every must be 1 or more")
    out_file(a.out, [a.run])
    from wennview import animation
    try:
        out, nframes, n = animation.animate(run, field, a.robot, a.out, every=a.every,
                                            max_frames=a.max_frames)
    except ValueError as e:
        raise Failure(run.path, str(e))
    print(f"wrote {out}: {nframes} frames, every {n} cycle{'s' if n > 1 else ''} "
          f"of {len(field.offsets) - 1}")
    return 0


def cmd_motion(a):
    run = load(a.run)
    if run.schedule is None:
        raise Failure(run.path, "no /schedule in the file: it is not a coordinated run of "
                                "several robots (or they could not be coordinated)")
    if a.every is not None and a.every < 1:
        raise Failure(a.out, "--every must be 1 or more")
    if a.max_frames < 1:
        raise Failure(a.out, "--max-frames must be 1 or more")
    sc = parse_scenario(run)
    out_file(a.out, [a.run])
    from wennview import coordination
    try:
        out, frames, n = coordination.motion_gif(coordination.Motion(run, sc), a.out,
                                                 every=a.every, max_frames=a.max_frames)
    except ValueError as e:
        raise Failure(run.path, str(e))
    print(f"wrote {out}: {frames} frames, every {n} step{'s' if n > 1 else ''} "
          f"of {run.schedule.steps}")
    return 0


def cmd_dynamics(a):
    labels = a.labels.split(",") if a.labels else []
    if labels and len(labels) != len(a.runs):
        raise Failure("--labels", f"{len(labels)} labels for {len(a.runs)} files")
    runs = [load(p) for p in a.runs]
    out_file(a.out, a.runs)
    from wennview import dynamics
    entries = []
    for i, run in enumerate(runs):
        f = select(run, a.field, None)
        entries.append((labels[i] if labels else dynamics.default_label(run, f), f))
    print(f"wrote {dynamics.dynamics(entries, a.out)}")
    return 0


def check_header(path):
    """A quick look before serving: the file is there and says it is a run file (the page
    reads the rest, and says what it refuses)."""
    if not os.path.isfile(path):
        raise Failure(path, "no such file" if not os.path.exists(path) else "not a file")
    import h5py
    try:
        with h5py.File(path, "r") as f:
            fmt = f.attrs.get("format")
    except OSError:
        raise Failure(path, "not an HDF5 file (or unreadable)")
    if fmt is None or runfile._text(fmt) != "wenn run file":
        raise Failure(path, "not a wenn run file (root attribute 'format' is not "
                            "'wenn run file')")


def cmd_serve(a):
    if len(a.runs) > 2:
        raise Failure("serve", f"{len(a.runs)} files: the page shows one or two side by side")
    for p in a.runs:
        check_header(p)
    from wennview import serve
    try:
        return serve.serve(a.runs, a.port)
    except serve.ServeError as e:
        raise Failure("serve", str(e))


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (as argparse does, minus the usage)
        sys.stderr.write(f"{PROG}: {message} (see --help)\n")
        sys.exit(2)


def main(argv=None):
    p = Parser(prog=PROG, description="Draws the figures of a wenn run file.",
               formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)

    f = sub.add_parser("figures", help="every figure the file supports, as PNGs")
    f.add_argument("run", metavar="RUN.h5")
    f.add_argument("--out", required=True, metavar="DIR")
    f.add_argument("--field", metavar="NAME", help="field to draw (default: the robot's, "
                   "else the first)")
    f.add_argument("--robot", help="robot of /paths and /scenario (default robot_1)")
    f.set_defaults(fn=cmd_figures)

    an = sub.add_parser("animate", help="the wavefront expanding, as a GIF")
    an.add_argument("run", metavar="RUN.h5")
    an.add_argument("--out", required=True, metavar="FILE.gif")
    an.add_argument("--field", metavar="NAME")
    an.add_argument("--robot", default="robot_1", help="robot whose path is drawn")
    an.add_argument("--every", type=int, metavar="N",
                    help="one frame per N cycles (default: at most --max-frames frames)")
    an.add_argument("--max-frames", type=int, default=200, metavar="M")
    an.set_defaults(fn=cmd_animate)

    m = sub.add_parser("motion", help="all robots of a coordinated run moving, as a GIF")
    m.add_argument("run", metavar="RUN.h5")
    m.add_argument("--out", required=True, metavar="FILE.gif")
    m.add_argument("--every", type=int, metavar="N",
                   help="one frame per N steps (default: at most --max-frames frames)")
    m.add_argument("--max-frames", type=int, default=200, metavar="M")
    m.set_defaults(fn=cmd_motion)

    d = sub.add_parser("dynamics", help="wavefront size against cycle, one line per file")
    d.add_argument("runs", nargs="+", metavar="RUN.h5")
    d.add_argument("--out", required=True, metavar="FILE.png")
    d.add_argument("--labels", metavar="a,b", help="legend labels, one per file")
    d.add_argument("--field", metavar="NAME")
    d.set_defaults(fn=cmd_dynamics)

    sv = sub.add_parser("serve", help="the replay page in a browser, on 127.0.0.1")
    sv.add_argument("runs", nargs="*", metavar="RUN.h5")
    sv.add_argument("--port", type=int, default=0, metavar="P",
                    help="port to listen on (default: any free one)")
    sv.set_defaults(fn=cmd_serve)

    a = p.parse_args(argv)
    try:
        return a.fn(a)
    except Failure as e:
        message = str(e)
    except OSError as e:  # e.g. an output that cannot be written
        message = f"{e.filename or 'output'}: {e.strerror or e}"
    sys.stderr.write(f"{PROG}: {' '.join(message.split())}\n")  # always one line
    return 2


if __name__ == "__main__":
    sys.exit(main())
