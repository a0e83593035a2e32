import { page } from "./state.js";
import { coordinationOf, scheduleAt } from "./coordination.js";

const PATH_COLOUR = "#ff2fd0";
const CARLIKE_COLOUR = "#ff8c00";
const REVERSAL_COLOUR = "#00e5ff";
const ROBOT_COLOURS = ["#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4", "#f032e6", "#bfef45"];

// Plans over the field: the scenario's obstacles, the paths, the schedule's poses.

function toOverlay(pane, axisValues) {
  // World (or sample) coordinates on the h and v axes -> overlay pixels.
  const { field, view } = pane;
  const sx = pane.overlay.width / view.EW, sy = pane.overlay.height / view.EH;
  const ch = (axisValues[0] - field.firstCentre[view.h]) / field.cellSize[view.h] + 0.5;
  const cv = (axisValues[1] - field.firstCentre[view.v]) / field.cellSize[view.v] + 0.5;
  return [ch * sx, (view.flip ? view.EH - cv : cv) * sy];
}

function placed(poly, x, y, th) {
  const c = Math.cos(th), s = Math.sin(th);
  return poly.map(([px, py]) => [x + c * px - s * py, y + s * px + c * py]);
}

export function drawOverlay(pane) {
  const { field, view, run } = pane;
  const ctx = pane.overlay.getContext("2d");
  ctx.clearRect(0, 0, pane.overlay.width, pane.overlay.height);
  if (!view || !view.W) return;
  const dpr = window.devicePixelRatio || 1;
  const legend = [];
  const drawn = { poses: [] };
  const markerAt = (coords, colour, shape) => {
    const inSlice = coords.every((c, a) => a === view.h || a === view.v || c === view.fixed[a]);
    if (!inSlice) return;
    const world = [view.h, view.v].map((a) => field.firstCentre[a] + coords[a] * field.cellSize[a]);
    const [x, y] = toOverlay(pane, world);
    ctx.fillStyle = colour;
    ctx.strokeStyle = "#fff";
    ctx.lineWidth = 1.5 * dpr;
    ctx.beginPath();
    if (shape === "star") {
      for (let i = 0; i < 10; ++i) {
        const r = (i % 2 ? 3 : 8) * dpr, a = (i * Math.PI) / 5 - Math.PI / 2;
        ctx.lineTo(x + r * Math.cos(a), y + r * Math.sin(a));
      }
      ctx.closePath();
    } else {
      ctx.arc(x, y, 5 * dpr, 0, 2 * Math.PI);
    }
    ctx.fill();
    ctx.stroke();
  };
  const line = (pts, colour, width) => {
    ctx.strokeStyle = colour;
    ctx.lineWidth = width * dpr;
    ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(...p) : ctx.moveTo(...p)));
    ctx.stroke();
  };
  const spatial = field.axes[view.h] === "x" && field.axes[view.v] === "y";
  const robot = field.name.startsWith("robot_") ? field.name : null;
  const sc = pane.scenario;
  if (spatial && pane.scenarioError) legend.push(`the scenario's obstacles are not drawn: ${pane.scenarioError}`);
  if (spatial && sc) {
    for (const ob of sc.obstacles) {
      const pts = ob.map((v) => toOverlay(pane, v));
      line([...pts, pts[0]], "#ffd400", 1.5);
    }
    if (sc.obstacles.length) legend.push("yellow outlines: the scenario's obstacles");
  }
  if (spatial && robot && run.paths[robot]) {
    const hol = run.paths[robot].holonomic;
    if (hol) {
      const pts = [];
      for (let r = 0; r < hol.rows; ++r) pts.push(toOverlay(pane, [hol.data[r * hol.cols], hol.data[r * hol.cols + 1]]));
      line(pts, "#000", 3.5);
      line(pts, PATH_COLOUR, 2);
      legend.push("magenta: the holonomic path");
    }
    const car = run.paths[robot].carlike;
    if (car) {
      const pts = [];
      let reversals = 0;
      for (let r = 0; r < car.rows; ++r) pts.push(toOverlay(pane, [car.data[r * car.cols], car.data[r * car.cols + 1]]));
      line(pts, "#000", 3.5);
      line(pts, CARLIKE_COLOUR, 2);
      for (let r = 1; r < car.rows; ++r) {
        if (car.cols > 3 && car.data[r * car.cols + 3] !== car.data[(r - 1) * car.cols + 3]) {
          reversals += 1;
          const [x, y] = pts[r];
          ctx.fillStyle = REVERSAL_COLOUR;
          ctx.strokeStyle = "#000";
          ctx.beginPath();
          ctx.arc(x, y, 4 * dpr, 0, 2 * Math.PI);
          ctx.fill();
          ctx.stroke();
        }
      }
      pane.overlay.dataset.reversals = String(reversals);
      legend.push(`orange: the car-like path (${reversals} reversal${reversals === 1 ? "" : "s"}, cyan)`);
    }
  }
  if (field.goal) markerAt(field.goal, "#ffe600", "star");
  if (field.start) markerAt(field.start, "#00c853", "dot");
  // The schedule: each robot's pose at the step, on the robots' fields; the point of the
  // schedule on the coordination space.
  const sched = run.schedule;
  const co = coordinationOf(run, field);
  if (sched && sched.steps) {
    const t = Math.min(page.step, sched.steps - 1);
    const R = sched.robots.length;
    if (spatial) {
      for (let r = 0; r < R; ++r) {
        const [x, y, th] = [0, 1, 2].map((j) => sched.poses[(t * R + r) * 3 + j]);
        const colour = ROBOT_COLOURS[r % ROBOT_COLOURS.length];
        const shape = sc && sc.robots[r] ? placed(sc.robots[r], x, y, th) : null;
        if (shape) {
          const pts = shape.map((v) => toOverlay(pane, v));
          ctx.fillStyle = `${colour}99`;
          ctx.strokeStyle = colour;
          ctx.lineWidth = 2 * dpr;
          ctx.beginPath();
          pts.forEach((p, i) => (i ? ctx.lineTo(...p) : ctx.moveTo(...p)));
          ctx.closePath();
          ctx.fill();
          ctx.stroke();
        }
        const [px, py] = toOverlay(pane, [x, y]);
        ctx.fillStyle = colour;
        ctx.strokeStyle = "#000";
        ctx.lineWidth = 1 * dpr;
        ctx.beginPath();
        ctx.arc(px, py, 3 * dpr, 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
        drawn.poses.push({ robot: sched.robots[r], x, y, theta: th, px: px / dpr, py: py / dpr, colour });
      }
      legend.push(`filled shapes: every robot at schedule step ${t}`);
    } else if (co && sched.samples) {
      // The schedule in the field's cells: a robot inside a stretch of several samples
      // stays in its cell while it advances.
      const pts = [];
      for (let s = 0; s < sched.steps; ++s) {
        const { cells } = scheduleAt(run, co, s);
        pts.push(toOverlay(pane, [cells[view.h], cells[view.v]]));
      }
      line(pts, "#000", 3.5);
      line(pts, "#ff7f00", 2);
      const at = scheduleAt(run, co, t);
      const [px, py] = toOverlay(pane, [at.cells[view.h], at.cells[view.v]]);
      ctx.fillStyle = "#ff7f00";
      ctx.strokeStyle = "#fff";
      ctx.beginPath();
      ctx.arc(px, py, 5 * dpr, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      drawn.poses.push({ robots: co.robots, samples: at.samples, cells: at.cells, px: px / dpr, py: py / dpr });
      const off = field.dims.length > 2 && at.cells.some((c, a) => a !== view.h && a !== view.v && c !== view.fixed[a]);
      const groups = sched.groups && sched.groups.length > 1 && co.group >= 0 ?
        ` (group ${co.group + 1} of ${sched.groups.length}: ${co.robots.join(", ")})` : "";
      legend.push(`orange: the schedule${groups} in cells, the dot at step ${t}${off ? " (projected: that step is on another slice)" : ""}`);
    }
  }
  pane.overlay.dataset.step = String(page.step);
  pane.overlay.dataset.poses = JSON.stringify(drawn.poses);
  pane.el.querySelector(".legend-plans").textContent = legend.join(" · ");
}
