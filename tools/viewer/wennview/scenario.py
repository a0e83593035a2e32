"""The scenario of a planning run (thesis section 5.1): from /problem_*, the problem as
numbers that `wenn plan` writes (docs/RUN_FILE.md), or for older files from the text
stored in /scenario.

from_problem() reads the numbers. parse() reads the text, with the grammar below:

Sections (headers with or without a trailing ':', case-insensitive):

    Workspace:  two lines, "xmin xmax" and "ymin ymax"
    Obstacles:  a count, then per obstacle a type line (Triangle | Rectangle |
                Polygon N) followed by its vertex lines "x y"
    Robot: / Robots:  the same layout as Obstacles, one polygon per robot, in the
                robot's own frame (the reference point is its origin)
    Start: / Goal:    one line "x y theta_degrees" per robot
    Settings:   "key value" lines (resolution, orientations, ...)

'#' starts a comment, blank lines are ignored and a trailing annotation
" - text" (whitespace, dash, whitespace, anything) is stripped from every line.
"""
import math
import re
from dataclasses import dataclass, field

_ANNOTATION = re.compile(r"\s-\s.*$")
_KNOWN_COUNTS = {"triangle": 3, "rectangle": 4, "square": 4, "quadrilateral": 4,
                 "pentagon": 5, "hexagon": 6}
_SECTIONS = {"workspace": "workspace", "obstacles": "obstacles", "obstacle": "obstacles",
             "robot": "robots", "robots": "robots", "start": "start", "starts": "start",
             "goal": "goal", "goals": "goal", "settings": "settings"}


class ScenarioError(ValueError):
    pass


@dataclass
class Polygon:
    kind: str
    vertices: list  # [(x, y), ...]

    def centroid(self):
        """Area centroid (falls back to the vertex mean for degenerate polygons)."""
        xs = [v[0] for v in self.vertices]
        ys = [v[1] for v in self.vertices]
        n = len(xs)
        a = cx = cy = 0.0
        for i in range(n):
            j = (i + 1) % n
            cross = xs[i] * ys[j] - xs[j] * ys[i]
            a += cross
            cx += (xs[i] + xs[j]) * cross
            cy += (ys[i] + ys[j]) * cross
        if abs(a) < 1e-12:
            return sum(xs) / n, sum(ys) / n
        return cx / (3 * a), cy / (3 * a)


@dataclass
class Scenario:
    workspace: tuple = None          # (xmin, xmax, ymin, ymax)
    obstacles: list = field(default_factory=list)   # [Polygon]
    robots: list = field(default_factory=list)      # [Polygon], robot frame
    starts: list = field(default_factory=list)      # [(x, y, theta_degrees)]
    goals: list = field(default_factory=list)
    settings: dict = field(default_factory=dict)    # key -> text

    def robot(self, i):
        return self.robots[i] if i < len(self.robots) else None

    def start(self, i):
        return self.starts[i] if i < len(self.starts) else None

    def goal(self, i):
        return self.goals[i] if i < len(self.goals) else None


def _clean_lines(text):
    out = []
    for number, raw in enumerate(text.lstrip("\ufeff").splitlines(), 1):
        line = raw.split("#", 1)[0]
        line = _ANNOTATION.sub("", line).strip()
        if line:
            out.append((number, line))
    return out


def _numbers(line, number):
    try:
        return [float(t) for t in line.replace(",", " ").split()]
    except ValueError:
        raise ScenarioError(f"scenario line {number}: expected numbers, got '{line}'")


def _is_numeric(line):
    try:
        [float(t) for t in line.replace(",", " ").split()]
        return True
    except ValueError:
        return False


def _parse_polygons(body, what):
    """body: [(line_number, text)] of an Obstacles/Robots section."""
    if not body:
        return []
    i = 0
    polys = []
    count = None
    first = body[0][1].split()
    if len(first) == 1 and _is_numeric(first[0]):
        count = int(float(first[0]))
        i = 1
    while i < len(body):
        number, line = body[i]
        words = line.split()
        if _is_numeric(line):
            raise ScenarioError(f"scenario line {number}: expected a {what} type, got '{line}'")
        kind = words[0].lower()
        n = _KNOWN_COUNTS.get(kind)
        if len(words) > 1 and _is_numeric(words[1]):
            n = int(float(words[1]))
        i += 1
        if n is None and i < len(body):
            # "Polygon" with its vertex count on the next line.
            nxt = body[i][1].split()
            if len(nxt) == 1 and _is_numeric(nxt[0]):
                n = int(float(nxt[0]))
                i += 1
        verts = []
        while i < len(body) and (n is None or len(verts) < n):
            vnum, vline = body[i]
            if not _is_numeric(vline):
                break
            xy = _numbers(vline, vnum)
            if len(xy) < 2:
                if n is None:
                    break
                raise ScenarioError(f"scenario line {vnum}: expected a vertex 'x y'")
            verts.append((xy[0], xy[1]))
            i += 1
        if n is not None and len(verts) != n:
            raise ScenarioError(f"scenario line {number}: {words[0]} needs {n} vertices, "
                                f"found {len(verts)}")
        if len(verts) < 3:
            raise ScenarioError(f"scenario line {number}: a polygon needs 3 or more vertices")
        polys.append(Polygon(words[0], verts))
    if count is not None and count != len(polys):
        raise ScenarioError(f"scenario: {what} count says {count}, found {len(polys)}")
    return polys


def _parse_poses(body):
    poses = []
    for number, line in body:
        v = _numbers(line, number)
        if len(v) == 1 and not poses and len(body) > 1:
            continue  # an optional count line
        if len(v) < 2:
            raise ScenarioError(f"scenario line {number}: expected 'x y theta'")
        poses.append((v[0], v[1], v[2] if len(v) > 2 else 0.0))
    return poses


def parse(text):
    """Parses scenario text into a Scenario; raises ScenarioError."""
    sections = {}
    current = None
    for number, line in _clean_lines(text):
        head = line.rstrip(":").strip().lower()
        if head in _SECTIONS and (line.endswith(":") or len(line.split()) == 1):
            current = _SECTIONS[head]
            sections.setdefault(current, [])
            continue
        if line.endswith(":") and not _is_numeric(line[:-1]):
            current = "other:" + head  # an unknown section: kept out of the way
            sections.setdefault(current, [])
            continue
        if current is None:
            raise ScenarioError(f"scenario line {number}: '{line}' before any section")
        sections[current].append((number, line))

    sc = Scenario()
    ws = sections.get("workspace", [])
    if ws:
        vals = []
        for number, line in ws:
            vals += _numbers(line, number)
        if len(vals) != 4:
            raise ScenarioError("scenario: Workspace needs 'xmin xmax' and 'ymin ymax'")
        sc.workspace = (vals[0], vals[1], vals[2], vals[3])
    sc.obstacles = _parse_polygons(sections.get("obstacles", []), "obstacle")
    sc.robots = _parse_polygons(sections.get("robots", []), "robot")
    sc.starts = _parse_poses(sections.get("start", []))
    sc.goals = _parse_poses(sections.get("goal", []))
    for number, line in sections.get("settings", []):
        parts = line.split(None, 1)
        sc.settings[parts[0].lower()] = parts[1].strip() if len(parts) > 1 else ""
    return sc


def _polygons(problem, name):
    if name not in problem:
        return []
    xy, attrs = problem[name]
    ends, _ = problem[name + "_ends"]
    kinds = str(attrs.get("kinds", "")).split(",")
    polys, first = [], 0
    for i, end in enumerate(ends.astype(int)):
        if not first < end <= len(xy):
            raise ScenarioError(f"/problem_{name}_ends: expected ascending ends within "
                                f"{len(xy)} vertices")
        kind = kinds[i] if i < len(kinds) and kinds[i] else "Polygon"
        polys.append(Polygon(kind, [(float(x), float(y)) for x, y in xy[first:end]]))
        first = end
    return polys


def _poses(problem, name):
    if name not in problem:
        return []
    rows, _ = problem[name]
    return [(float(x), float(y), math.degrees(t)) for x, y, t in rows.reshape(-1, 3)]


def from_problem(problem):
    """A Scenario from /problem_* (RunFile.problem: name -> (array, attrs)); the settings
    the file set, as text the way parse() gives them; raises ScenarioError."""
    sc = Scenario()
    if "workspace" in problem:
        ws, attrs = problem["workspace"]
        if ws.size != 4:
            raise ScenarioError("/problem_workspace: expected xmin, xmax, ymin, ymax")
        sc.workspace = tuple(float(v) for v in ws)
        for key, value in attrs.items():
            sc.settings[key] = f"{value:g}" if isinstance(value, float) else str(value)
    sc.obstacles = _polygons(problem, "obstacles")
    sc.robots = _polygons(problem, "robots")
    sc.starts = _poses(problem, "starts")
    sc.goals = _poses(problem, "goals")
    return sc
