// A pane's field and view: the axes drawn across and up, the slice of the others, the
// canvas's size, and the occupancy and activations of the neurons shown, by hyperslab.
import { ask, panes, updateControls, failed, CANVAS_MAX } from "./state.js";
import { pixelMapper, catchUp, requestDraw } from "./draw.js";
import { drawOverlay } from "./plans.js";
import { isCoordination } from "./coordination.js";

// ---------------------------------------------------------------------------------
// Neighbourhood slots in the run file's order (docs/RUN_FILE.md): offsets with 1..K
// non-zero entries, by how many, then lexicographically, axis 0 first, -1 before +1.

function slotOffsets(d, order) {
  const all = [];
  const rec = (prefix) => {
    if (prefix.length === d) {
      const nz = prefix.filter((v) => v !== 0).length;
      if (nz >= 1 && nz <= order) all.push(prefix);
      return;
    }
    for (const v of [-1, 0, 1]) rec([...prefix, v]);
  };
  rec([]);
  return all.sort((a, b) => {
    const na = a.filter((v) => v).length, nb = b.filter((v) => v).length;
    if (na !== nb) return na - nb;
    for (let i = 0; i < d; ++i) if (a[i] !== b[i]) return a[i] - b[i];
    return 0;
  });
}

// ---------------------------------------------------------------------------------
// Fields and views.

function defaultView(field) {
  const d = field.dims.length;
  const fixed = new Array(d).fill(0);
  // 3-D planning fields: start on the goal's theta layer, where the wave begins.
  if (d > 2 && field.goal) for (let a = 2; a < d; ++a) fixed[a] = field.goal[a];
  return { h: 0, v: d > 1 ? 1 : 0, fixed };
}

export async function chooseField(pane, name) {
  const field = pane.run.fields.find((f) => f.name === name);
  pane.field = field;
  pane.el.querySelector(".field").value = name;
  const N = field.dims.reduce((a, b) => a * b, 1);
  const M = field.offsets[field.cycles];
  // The wavefront log as read so far: neurons[0 : offsets[readK]]; kept when the field
  // is chosen again.
  if (!field.log) {
    field.log = N < 2 ** 32 ? new Uint32Array(M) : new Float64Array(M);
    field.readK = 0;
    field.key = pane.key;
  }
  field.strides = field.dims.map((_, a) => field.dims.slice(a + 1).reduce((x, y) => x * y, 1));
  field.slots = field.weightEncoding === "adapted_slot" ?
    slotOffsets(field.dims.length, Number((field.neighbourhood.match(/<=\s*(\d+)/) || [0, 1])[1])) : null;
  const axisOptions = () => field.axes.map((a, i) => new Option(`${a} (${field.dims[i]})`, String(i)));
  pane.el.querySelector(".axis-h").replaceChildren(...axisOptions());
  pane.el.querySelector(".axis-v").replaceChildren(...axisOptions());
  pane.el.querySelectorAll(".axis-h, .axis-v").forEach((s) => { s.disabled = field.dims.length < 2; });
  updateControls();
  await chooseView(pane, defaultView(field));
}

export function viewFromControls(pane) {
  const d = pane.field.dims.length;
  let h = Number(pane.el.querySelector(".axis-h").value);
  let v = Number(pane.el.querySelector(".axis-v").value);
  if (h === v && d > 1) v = pane.view && pane.view.h !== h ? pane.view.h : (h + 1) % d;
  const fixed = pane.view ? pane.view.fixed.slice() : new Array(d).fill(0);
  return { h, v, fixed };
}

function sliceControls(pane) {
  const { field, view } = pane;
  const holder = pane.el.querySelector(".slices");
  holder.replaceChildren();
  field.axes.forEach((name, a) => {
    if (a === view.h || a === view.v) return;
    const label = document.createElement("label");
    const input = document.createElement("input");
    Object.assign(input, { type: "range", min: 0, max: field.dims[a] - 1, step: 1, value: view.fixed[a] });
    input.className = `slice-${a}`;
    input.dataset.axis = String(a);
    const out = document.createElement("span");
    const describe = () => {
      const c = view.fixed[a];
      out.textContent = name === "theta" ?
        ` ${c} (${(((field.firstCentre[a] + c * field.cellSize[a]) * 180) / Math.PI).toFixed(0)}°)` : ` ${c}`;
    };
    describe();
    input.addEventListener("input", () => {
      const fixed = view.fixed.slice();
      fixed[a] = Number(input.value);
      chooseView(pane, { h: view.h, v: view.v, fixed });
    });
    label.append(`${name} `, input, out);
    holder.append(label);
  });
}

// The v axis grows upwards for planning fields (world y) and the coordination space, as
// the figures draw them; an image map run by `wenn simulate` keeps its rows from the top.
export function flipOf(pane) {
  return pane.run.scenario !== null || isCoordination(pane.field);
}

export async function chooseView(pane, view) {
  const { field } = pane;
  const d = field.dims.length;
  pane.view = view;
  pane.el.dataset.status = "loading";
  delete pane.el.dataset.log;
  pane.el.querySelector(".axis-h").value = String(view.h);
  pane.el.querySelector(".axis-v").value = String(view.v);
  sliceControls(pane);
  const W = field.dims[view.h], H = d > 1 ? field.dims[view.v] : 1;
  view.W = W;
  view.H = H;
  view.flip = d > 1 && flipOf(pane);
  // The canvas: one pixel a neuron, or one a block of s x s (PW x PH pixels) when the
  // slice is larger than CANVAS_MAX a side; the blocks cover EW x EH neurons.
  const s = (view.s = Math.max(1, Math.ceil(Math.max(W, H) / CANVAS_MAX)));
  const PW = (view.PW = Math.ceil(W / s)), PH = (view.PH = Math.ceil(H / s));
  view.EW = PW * s;
  view.EH = PH * s;
  // The occupancy and activations of the neurons shown, by hyperslab: the two axes drawn
  // whole (every s-th neuron of them), the others at their fixed coordinate.
  const ranges = field.dims.map((n, a) => (a === view.h || a === view.v ? (s > 1 ? [0, n, s] : []) :
    [view.fixed[a], view.fixed[a] + 1]));
  const token = (pane.viewToken = (pane.viewToken || 0) + 1);
  const tView = performance.now();
  let occ, act;
  try {
    [occ, act] = await Promise.all([
      ask({ op: "slice", key: pane.key, path: `fields/${field.name}/occupancy`, ranges }),
      ask({ op: "slice", key: pane.key, path: `fields/${field.name}/activation`, ranges }),
    ]);
  } catch (e) {
    if (token !== pane.viewToken) return;
    failed(pane, e);
    return;
  }
  if (token !== pane.viewToken) return; // a later view was asked for meanwhile
  const tSlices = performance.now();
  // The activations' range on the neurons shown, for the colours.
  const np = PW * PH, n = np;
  let lo = Infinity, hi = -Infinity;
  for (let i = 0; i < n; ++i) {
    const a = act[i];
    if (a > 0) { if (a < lo) lo = a; if (a > hi) hi = a; }
  }
  const actLo = lo === Infinity ? 1 : lo, actScale = hi > actLo ? 255 / (hi - actLo) : 0;
  // To pixel order (p = row * PW + column), whatever the order of the two axes: the
  // occupancy, and the colour each neuron shown takes when active, as its look (PALETTE;
  // the activations themselves are not kept: hover reads its neuron's from the file).
  view.look = new Uint16Array(np);
  const first = Math.min(view.h, view.v), second = Math.max(view.h, view.v);
  const inner = d > 1 ? Math.ceil(field.dims[second] / s) : 1;
  // The slice is [first][second]; walked in tiles so that both sides stay in cache.
  const n1 = d > 1 ? Math.ceil(field.dims[first] / s) : n, n2 = inner, T = 64;
  const hFirst = d < 2 || first === view.h;
  const { look } = view;
  for (let a0 = 0; a0 < n1; a0 += T) {
    for (let b0 = 0; b0 < n2; b0 += T) {
      const a1 = Math.min(a0 + T, n1), b1 = Math.min(b0 + T, n2);
      for (let c1 = a0; c1 < a1; ++c1) {
        for (let c2 = b0; c2 < b1; ++c2) {
          const i = c1 * n2 + c2;
          const hc = hFirst ? c1 : c2, vc = d < 2 ? 0 : hFirst ? c2 : c1; // in blocks
          const p = (view.flip ? PH - 1 - vc : vc) * PW + hc;
          const k = ((act[i] - actLo) * actScale + 0.5) | 0;
          look[p] = (occ[i] ? 256 : 0) | (k < 0 ? 0 : k > 255 ? 255 : k);
        }
      }
    }
  }
  // The wavefront each pixel's neuron turned active in, plus one; 0: not among those
  // read. Two bytes a pixel where the cycles allow (a 4096 x 4096 run has 8187).
  view.wave = field.cycles < 0xffff ? new Uint16Array(np) : new Int32Array(np);
  view.markedK = 0; // wavefronts 0..markedK-1 are marked on it
  if (pane.phases) {
    pane.phases.slices = tSlices - tView;
    pane.phases.arrange = performance.now() - tSlices;
  }
  view.pixelOf = pixelMapper(field, view);
  // The wavefronts already read, onto this slice.
  catchUp(pane);
  pane.canvas.width = PW;
  pane.canvas.height = PH;
  layout(pane);
  pane.image = pane.ctx.createImageData(PW, PH);
  pane.pixels = new Uint32Array(pane.image.data.buffer);
  pane.drawn = -1; // nothing on the canvas yet: the next draw paints every pixel
  Object.assign(pane.canvas.dataset, { field: field.name, h: String(view.h), v: String(view.v),
    flip: view.flip ? "1" : "0", slice: JSON.stringify(view.fixed), block: String(s) });
  delete pane.canvas.dataset.cycle;
  drawOverlay(pane);
  requestDraw(pane);
}

// The canvas's size on the page: one pane as wide as the window allows, two side by
// side. The canvas keeps one pixel a neuron; CSS scales it, without smoothing.
function layout(pane) {
  const { view } = pane;
  const wide = panes.length > 1 ? Math.min(620, Math.floor((window.innerWidth - 100) / 2)) :
    Math.min(820, window.innerWidth - 60);
  const scale = Math.min(wide / view.EW, (window.innerHeight * 0.75) / view.EH);
  pane.cssW = Math.max(1, Math.round(view.EW * scale));
  pane.cssH = Math.max(1, Math.round(view.EH * scale));
  pane.canvas.style.width = `${pane.cssW}px`;
  pane.canvas.style.height = `${pane.cssH}px`;
  const dpr = window.devicePixelRatio || 1;
  pane.overlay.width = Math.round(pane.cssW * dpr);
  pane.overlay.height = Math.round(pane.cssH * dpr);
  pane.overlay.style.width = `${pane.cssW}px`;
  pane.overlay.style.height = `${pane.cssH}px`;
  pane.el.style.width = `${Math.max(pane.cssW, 300)}px`;
}

export function relayout() {
  for (const p of panes) {
    if (p.view && p.view.W) {
      layout(p);
      drawOverlay(p);
    }
  }
}
window.addEventListener("resize", relayout);
