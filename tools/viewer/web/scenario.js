// The scenario text of /scenario (docs/SCENARIO_FORMAT.md), as far as the page draws it:
// the workspace, the obstacles and the robots' polygons. The same reading as the
// Python viewer's wennview/scenario.py: '#' comments, " - annotations", section headers
// with or without ':', a count line before the polygons of Obstacles and Robot(s).

const COUNTS = { triangle: 3, rectangle: 4, square: 4, quadrilateral: 4, pentagon: 5, hexagon: 6 };
const SECTIONS = { workspace: "workspace", obstacles: "obstacles", obstacle: "obstacles", robot: "robots",
  robots: "robots", start: "start", starts: "start", goal: "goal", goals: "goal", settings: "settings" };

export function parseScenario(text) {
  const lines = [];
  text.replace(/^\ufeff/, "").split(/\r?\n/).forEach((raw, i) => {
    const line = raw.split("#", 1)[0].replace(/\s-\s.*$/, "").trim();
    if (line) lines.push([i + 1, line]);
  });
  const sections = {};
  let current = null;
  for (const [n, line] of lines) {
    const head = line.replace(/:$/, "").trim().toLowerCase();
    if (SECTIONS[head] && !/^[-+.\d]/.test(line)) {
      current = SECTIONS[head];
      sections[current] = [];
    } else if (current) {
      sections[current].push([n, line]);
    }
  }
  const numbers = ([n, line], count) => {
    const v = line.split(/[\s,]+/).map(Number);
    if (v.length < count || v.slice(0, count).some((x) => !Number.isFinite(x))) {
      throw new Error(`/scenario line ${n}: expected ${count} numbers, got '${line}'`);
    }
    return v.slice(0, count);
  };
  const polygons = (rows) => {
    if (!rows || !rows.length) return [];
    const out = [];
    let i = 1; // rows[0] is the count
    const count = numbers(rows[0], 1)[0];
    for (let k = 0; k < count; ++k) {
      if (i >= rows.length) throw new Error(`/scenario: ${count} polygons announced, ${k} found`);
      const [n, type] = rows[i++];
      const words = type.toLowerCase().split(/\s+/);
      const vertices = words[0] === "polygon" ? Number(words[1]) : COUNTS[words[0]];
      if (!Number.isInteger(vertices) || vertices < 3) throw new Error(`/scenario line ${n}: unknown polygon type '${type}'`);
      const poly = [];
      for (let j = 0; j < vertices; ++j) {
        if (i >= rows.length) throw new Error(`/scenario line ${n}: ${vertices} vertices expected`);
        poly.push(numbers(rows[i++], 2));
      }
      out.push(poly);
    }
    return out;
  };
  const ws = sections.workspace;
  return {
    workspace: ws && ws.length >= 2 ? [...numbers(ws[0], 2), ...numbers(ws[1], 2)] : null,
    obstacles: polygons(sections.obstacles),
    robots: polygons(sections.robots),
  };
}
