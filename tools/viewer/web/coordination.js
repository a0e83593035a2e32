// Coordination fields and the schedule in their cells (docs/RUN_FILE.md, "Several
// robots"). A group's field is `coordination` (one group has a field) or `coordination_1`,
// `coordination_2`, ...; its axis a counts the cells along the path of robot axes[a], and
// /paths/<robot>/coordination_cells holds each cell's first and last sample (a cell is
// one sample where the robot may meet another, a whole stretch where it meets no one).
// /schedule and /schedule_samples hold every robot of the scenario, in the order of the
// schedule's `robots` attribute; a field's axis is found there by its robot's name.

export function isCoordination(field) {
  return /^coordination(_\d+)?$/.test(field.name);
}

// The field's robots, their columns in the schedule, and their cells; cached on the field.
export function coordinationOf(run, field) {
  if (!isCoordination(field)) return null;
  if (field.coordination) return field.coordination;
  const robots = field.axes;
  const scheduled = run.schedule ? run.schedule.robots : [];
  const cells = robots.map((robot) => {
    const c = run.paths[robot] && run.paths[robot].coordination_cells;
    // A file whose field is not that robot's (the attribute names it), or one written
    // before cells existed, has one sample a cell.
    if (!c || c.cols < 2 || (c.attrs.field !== undefined && c.attrs.field !== field.name)) return null;
    return c;
  });
  // Each axis's schedule column: by the robot's name; by position in files whose names
  // are missing from the schedule (the axis order then is the schedule's).
  const columns = robots.map((robot, a) => (scheduled.indexOf(robot) >= 0 ? scheduled.indexOf(robot) : a));
  const group = run.schedule && run.schedule.groups ?
    run.schedule.groups.findIndex((g) => robots.every((r) => g.includes(r))) : -1;
  field.coordination = { robots, columns, cells, group };
  return field.coordination;
}

// The cell of axis a that holds the sample (cells are consecutive runs from sample 0).
export function cellOf(co, a, sample) {
  const c = co.cells[a];
  if (!c) return sample;
  let lo = 0, hi = c.rows - 1;
  while (lo < hi) { // the last cell whose first sample is <= sample
    const mid = (lo + hi + 1) >> 1;
    if (c.data[mid * c.cols] <= sample) lo = mid; else hi = mid - 1;
  }
  return lo;
}

// The first and last sample of cell k of axis a.
export function samplesOf(co, a, k) {
  const c = co.cells[a];
  if (!c) return [k, k];
  return [c.data[k * c.cols], c.data[k * c.cols + 1]];
}

// At schedule step t: every axis's sample and its cell.
export function scheduleAt(run, co, t) {
  const sched = run.schedule, R = sched.robots.length;
  const samples = co.columns.map((r) => sched.samples[t * R + r]);
  return { samples, cells: samples.map((s, a) => cellOf(co, a, s)) };
}
