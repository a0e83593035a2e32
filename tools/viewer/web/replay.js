// wenn replay: a run file's fields, cycle by cycle (docs/RUN_FILE.md, "Replay"). The
// state at cycle K is the field after wavefronts 0..K-1. Opening reads what the first
// draw needs; the slider's wavefronts are read by hyperslab as it asks for them, each
// once, and after the first draw the rest of the log in the background, a piece at a time
// (readInBackground), so that a jump over thousands of unread wavefronts costs a repaint
// only. A draw paints only the neurons whose state changed between the cycle drawn and
// the one asked for, or, when they are many, every pixel in one pass.
//
// For tests and scripts, each pane's field canvas says what it shows: data-cycle (the
// cycle drawn, set once drawing is done), data-field, data-h and data-v (the axes drawn
// across and up), data-flip ("1" when the v axis grows upwards: planning fields and the
// coordination space; an image map keeps its rows from the top), data-slice (the fixed
// coordinates of the other axes), data-block (s: the canvas holds one pixel per neuron
// when 1, else one per block of s x s neurons, showing the block's first, CANVAS_MAX); the
// overlay above it holds the plans. The pane says data-log="read" once the whole wavefront log of
// its field is read and marked on the view.
import { parseScenario } from "./scenario.js";
import { adaptedSlot } from "./runformat.js";

const REST = [158, 158, 158];
const OBSTACLE = [0, 0, 0];
const FRONT = [255, 255, 255];
const PATH_COLOUR = "#ff2fd0";
const CARLIKE_COLOUR = "#ff8c00";
const REVERSAL_COLOUR = "#00e5ff";
const ROBOT_COLOURS = ["#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4", "#f032e6", "#bfef45"];

// ---------------------------------------------------------------------------------
// The worker that reads the files (h5worker.js).

const worker = new Worker(new URL("./h5worker.js", import.meta.url), { type: "module" });
const waiting = new Map();
let nextId = 1;
worker.onmessage = (e) => {
  const { id, ok, result, error } = e.data;
  const w = waiting.get(id);
  waiting.delete(id);
  if (ok) w.resolve(result); else w.reject(new Error(error));
};
worker.onerror = (e) => showMessage(`the file reader failed to start: ${e.message || "see the console"}`);

function ask(msg, transfer = []) {
  return new Promise((resolve, reject) => {
    const id = nextId++;
    waiting.set(id, { resolve, reject });
    worker.postMessage({ ...msg, id }, transfer);
  });
}

// ---------------------------------------------------------------------------------
// Colours: a map of activation from dark blue to dark red through our own anchors,
// none of them grey, black or white, so a test can tell active from resting pixels.

const ANCHORS = [[48, 18, 59], [50, 100, 230], [30, 190, 210], [70, 215, 90],
  [235, 220, 40], [245, 120, 30], [150, 20, 10]];
const LUT = (() => {
  const lut = new Uint32Array(256);
  for (let i = 0; i < 256; ++i) {
    const t = (i / 255) * (ANCHORS.length - 1);
    const k = Math.min(Math.floor(t), ANCHORS.length - 2);
    const f = t - k;
    const c = ANCHORS[k].map((v, j) => Math.round(v + (ANCHORS[k + 1][j] - v) * f));
    lut[i] = rgba(c);
  }
  return lut;
})();

function rgba([r, g, b]) { // little-endian: ImageData's bytes r, g, b, a as one word
  return ((255 << 24) | (b << 16) | (g << 8) | r) >>> 0;
}
const REST_PX = rgba(REST), OBSTACLE_PX = rgba(OBSTACLE), FRONT_PX = rgba(FRONT);

// A pixel's colour without a branch: PALETTE[state + look], where look is the pixel's
// (obstacle ? 256 : 0) | its activation's LUT index, and state is one of the rows below,
// read from a table by the pixel's wavefront (stateTable). With a fifth of a map's pixels
// obstacles at random, a branch a pixel made repainting 4096 x 4096 pixels 3-4 times
// slower (bench/README.md).
const ACTIVE = 0, FRONT_ROW = 512, AT_REST = 1024;
const PALETTE = (() => {
  const pal = new Uint32Array(1536);
  for (let i = 0; i < 512; ++i) {
    pal[ACTIVE + i] = LUT[i & 255];
    pal[FRONT_ROW + i] = FRONT_PX;
    pal[AT_REST + i] = i & 256 ? OBSTACLE_PX : REST_PX;
  }
  return pal;
})();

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
// Page state: one or two panes, one cycle for all.

const panes = [];
const ui = {
  cycle: document.getElementById("cycle"),
  number: document.getElementById("cycle-number"),
  of: document.getElementById("cycle-of"),
  play: document.getElementById("play"),
  speed: document.getElementById("speed"),
  step: document.getElementById("step"),
  stepOf: document.getElementById("step-of"),
};
let cycle = 0;
let step = 0;
let playing = false;

function showMessage(text) {
  document.getElementById("message").textContent = text;
  document.body.dataset.message = text;
}

function maxCycles() {
  return Math.max(0, ...panes.filter((p) => p.field).map((p) => p.field.cycles));
}

function maxSteps() {
  return Math.max(0, ...panes.filter((p) => p.run && p.run.schedule).map((p) => p.run.schedule.steps));
}

function updateControls() {
  const C = maxCycles();
  document.getElementById("controls").hidden = !panes.some((p) => p.field);
  ui.cycle.max = ui.number.max = String(C);
  if (cycle > C) cycle = C;
  ui.cycle.value = ui.number.value = String(cycle);
  ui.of.textContent = `of ${C}`;
  const T = maxSteps();
  document.getElementById("schedule-controls").hidden = T === 0;
  ui.step.max = String(Math.max(0, T - 1));
  if (step > T - 1) step = Math.max(0, T - 1);
  ui.step.value = String(step);
  ui.stepOf.textContent = T ? `${step} of ${T - 1}` : "";
}

function setCycle(k) {
  cycle = Math.max(0, Math.min(maxCycles(), Math.round(k)));
  ui.cycle.value = ui.number.value = String(cycle);
  for (const p of panes) if (p.field) requestDraw(p);
}

function setStep(t) {
  step = Math.max(0, Math.min(maxSteps() - 1, Math.round(t)));
  ui.step.value = String(step);
  ui.stepOf.textContent = `${step} of ${maxSteps() - 1}`;
  for (const p of panes) if (p.field) drawOverlay(p);
}

// ---------------------------------------------------------------------------------
// Opening files.

let nextKey = 1;

function makePane(index) {
  while (panes.length <= index) {
    const el = document.getElementById("pane-template").content.firstElementChild.cloneNode(true);
    el.id = `pane-${panes.length === 0 ? "a" : "b"}`;
    document.getElementById("panes").appendChild(el);
    const pane = { el, index: panes.length, key: 0, run: null, field: null, view: null,
      busy: false, again: false, draws: 0,
      canvas: el.querySelector(".field-canvas"), overlay: el.querySelector(".overlay") };
    pane.ctx = pane.canvas.getContext("2d");
    el.querySelector(".field").addEventListener("change", (e) => chooseField(pane, e.target.value));
    el.querySelector(".axis-h").addEventListener("change", () => chooseView(pane, viewFromControls(pane)));
    el.querySelector(".axis-v").addEventListener("change", () => chooseView(pane, viewFromControls(pane)));
    pane.canvas.addEventListener("mousemove", (e) => hover(pane, e));
    panes.push(pane);
    relayout();
  }
  return panes[index];
}

function paneMessage(pane, text) {
  const m = pane.el.querySelector(".pane-message");
  m.textContent = text;
  pane.el.dataset.message = text;
}

// source: { buffer } (a file the server served, fetched whole) or { blob } (a File picked
// or dropped, read piece by piece); h5worker.js says why.
async function openSource(index, source, name, fetchMs = 0) {
  const pane = makePane(index);
  pane.el.dataset.status = "loading";
  pane.el.querySelector(".title").textContent = name;
  paneMessage(pane, "");
  showMessage("");
  const t0 = performance.now();
  if (pane.key) {
    const old = pane.key;
    pane.key = 0;
    ask({ op: "close", key: old }).catch(() => {});
  }
  pane.run = pane.field = pane.view = null;
  const key = nextKey++;
  let run;
  try {
    run = await ask({ op: "open", key, ...source }, source.buffer ? [source.buffer] : []);
    pane.phases = { fetch: fetchMs, open: performance.now() - t0 };
  } catch (e) {
    // One line, on the pane and at the top: the file's name and what is wrong with it.
    const line = `${name}: ${e.message}`;
    paneMessage(pane, line);
    showMessage(line);
    pane.el.dataset.status = "error";
    pane.el.querySelector(".view-controls").hidden = true;
    pane.el.querySelector(".stack").hidden = true;
    updateControls();
    document.body.dataset.state = "ready";
    return;
  }
  pane.key = key;
  pane.run = run;
  pane.name = name;
  pane.scenario = null;
  pane.scenarioError = null;
  if (run.scenario) {
    try { pane.scenario = parseScenario(run.scenario); } catch (e) { pane.scenarioError = e.message; }
  }
  pane.el.querySelector(".view-controls").hidden = false;
  pane.el.querySelector(".stack").hidden = false;
  const select = pane.el.querySelector(".field");
  select.replaceChildren(...run.fields.map((f) => new Option(`${f.name} (${f.dims.join(" x ")})`, f.name)));
  await chooseField(pane, run.fields[0].name);
  document.body.dataset.state = "ready";
}

async function openUrl(index, url) {
  const name = decodeURIComponent(url.split("/").pop());
  const t0 = performance.now();
  let buffer;
  try {
    const r = await fetch(url);
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    buffer = await r.arrayBuffer();
  } catch (e) {
    const pane = makePane(index);
    pane.el.dataset.status = "error";
    paneMessage(pane, `${name}: cannot be fetched (${e.message})`);
    showMessage(`${name}: cannot be fetched (${e.message})`);
    return;
  }
  await openSource(index, { buffer }, name, performance.now() - t0);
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

async function chooseField(pane, name) {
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

function viewFromControls(pane) {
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
function flipOf(pane) {
  return pane.run.scenario !== null || pane.field.name === "coordination";
}

async function chooseView(pane, view) {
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

function relayout() {
  for (const p of panes) {
    if (p.view && p.view.W) {
      layout(p);
      drawOverlay(p);
    }
  }
}
window.addEventListener("resize", relayout);

// Neuron index -> pixel of the view, or -1 when the neuron is off the slice.
function pixelMapper(field, view) {
  const { dims, strides } = field;
  const d = dims.length, { h, v, PW, PH, s, flip, fixed } = view;
  if (d === 2 && h === 0 && v === 1 && s === 1) {
    const Y = dims[1];
    return (i) => {
      const x = Math.floor(i / Y), y = i - x * Y;
      return (flip ? PH - 1 - y : y) * PW + x;
    };
  }
  return (i) => {
    let rem = i, hc = 0, vc = 0;
    for (let a = 0; a < d; ++a) {
      const c = Math.floor(rem / strides[a]);
      rem -= c * strides[a];
      if (a === h) hc = c;
      else if (a === v) vc = c;
      else if (c !== fixed[a]) return -1;
    }
    if (hc % s || vc % s) return -1; // not its block's first neuron: not shown
    return (flip ? PH - 1 - vc / s : vc / s) * PW + hc / s;
  };
}

function markWaves(field, view, k0, k1) {
  const { log, offsets } = field;
  const { wave, pixelOf } = view;
  for (let k = k0; k < k1; ++k) {
    for (let j = offsets[k], end = offsets[k + 1]; j < end; ++j) {
      const p = pixelOf(log[j]);
      if (p >= 0) wave[p] = k + 1;
    }
  }
}

// The wavefronts read but not yet marked on the pane's view, marked.
function catchUp(pane) {
  const { field, view } = pane;
  if (!view || !view.wave || view.markedK >= field.readK) return;
  markWaves(field, view, view.markedK, field.readK);
  view.markedK = field.readK;
  if (field.readK >= field.cycles) pane.el.dataset.log = "read";
}

// Reads wavefronts readK..K-1 of the field in one hyperslab. One read at a time a field
// (the slider's and the background's): each entry lands once, in order.
async function readTo(pane, K) {
  const field = pane.field;
  while (field.readK < K && pane.field === field) {
    if (!field.reading) {
      field.reading = (async () => {
        const a = field.offsets[field.readK], b = field.offsets[K];
        if (b > a) {
          const data = await ask({ op: "slice", key: field.key, path: `fields/${field.name}/wavefronts/neurons`, ranges: [[a, b]] });
          field.log.set(data, a);
        }
        field.readK = K;
      })().finally(() => { field.reading = null; });
    }
    await field.reading;
  }
  if (pane.field === field) catchUp(pane);
}

// The most pixels a side of a field's canvas: a larger slice is drawn one pixel per block
// of neurons, its first (what the browser's pixelated scaling of a neuron-per-pixel
// canvas to the page would show of it anyway). In chromium (headless, software
// compositing) every frame of a changed canvas costs in proportion to its pixels, and a
// 4096 x 4096 one now and then 0.2-0.5 s (bench/README.md). ?canvas=N sets it.
const CANVAS_MAX = Number(new URLSearchParams(location.search).get("canvas")) || 1024;

// Entries of the log a background read asks for at once: about 10 ms of marking, so the
// page answers the slider between pieces. (?piece=N sets it, for the tests: a small
// file read in many pieces.)
const PIECE = Number(new URLSearchParams(location.search).get("piece")) || 1 << 21;

// A read that failed (a damaged file): one line on the pane and at the top.
function failed(pane, e) {
  const line = `${pane.name}: ${e.message}`;
  paneMessage(pane, line);
  showMessage(line);
  pane.el.dataset.status = "error";
}

// After the first draw: the rest of the field's log, piece by piece, marked on the view
// as it comes.
async function readInBackground(pane) {
  const field = pane.field;
  if (field.background) return;
  field.background = true;
  const { offsets } = field;
  try {
    while (pane.field === field && field.readK < field.cycles) {
      // The first cycle at least PIECE entries on, by bisection of the offsets.
      const want = offsets[field.readK] + PIECE;
      let lo = field.readK + 1, hi = field.cycles;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (offsets[mid] >= want) hi = mid; else lo = mid + 1;
      }
      await readTo(pane, lo);
    }
  } catch (e) {
    // Unless the file was closed meanwhile (another opened in the pane), the file's fault.
    if (pane.field === field) failed(pane, e);
  } finally {
    field.background = false;
  }
}

// In chromium (headless, software compositing) the first change to a large canvas after
// its first frame is shown takes long to present: 200-300 ms for 4096 x 4096 pixels here,
// where later changes take 10-20 ms. So once a view's first frame is out, one of its
// pixels is put again, unchanged, and the next frame pays that while nobody waits. (The
// first repaint of every pixel still pays about as much once: bench/README.md.)
function warmUp(pane, view) {
  requestAnimationFrame(() => setTimeout(() => {
    if (pane.view === view && !pane.busy) pane.ctx.putImageData(pane.image, 0, 0, 0, 0, 1, 1);
  }, 0));
}

// The PALETTE row of each wave value (a wavefront plus one, 0 for none) at cycle K.
function stateTable(pane, K) {
  if (pane.stateK === K) return pane.states;
  const C = pane.field.cycles;
  if (!pane.states || pane.states.length !== C + 1) pane.states = new Uint16Array(C + 1);
  const st = pane.states;
  st[0] = AT_REST;
  for (let v = 1; v <= C; ++v) st[v] = v < K ? ACTIVE : v === K ? FRONT_ROW : AT_REST;
  pane.stateK = K;
  return st;
}

function paint(pane, K) {
  const { field, view, pixels } = pane;
  const { PW: W, PH: H } = view;
  const from = pane.drawn;
  // Only the neurons of wavefronts between the two cycles change, and the last
  // wavefront of each (it was, or becomes, the highlighted one).
  const lo = Math.max(0, Math.min(from, K) - 1), hi = Math.max(from, K);
  const changed = from < 0 ? Infinity : field.offsets[hi] - field.offsets[lo];
  const st = stateTable(pane, K);
  const { wave, look } = view;
  // Every pixel in one pass when the changed neurons outnumber a quarter of the pixels.
  if (changed > (W * H) / 4) {
    for (let p = 0, n = W * H; p < n; ++p) pixels[p] = PALETTE[st[wave[p]] + look[p]];
    pane.ctx.putImageData(pane.image, 0, 0);
  } else if (changed > 0) {
    let x0 = W, x1 = -1, y0 = H, y1 = -1;
    const { log } = field;
    for (let j = field.offsets[lo], end = field.offsets[hi]; j < end; ++j) {
      const p = view.pixelOf(log[j]);
      if (p < 0) continue;
      pixels[p] = PALETTE[st[wave[p]] + look[p]];
      const y = Math.floor(p / W), x = p - y * W;
      if (x < x0) x0 = x;
      if (x > x1) x1 = x;
      if (y < y0) y0 = y;
      if (y > y1) y1 = y;
    }
    if (x1 >= 0) pane.ctx.putImageData(pane.image, 0, 0, x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  }
  pane.drawn = K;
}

// Draws the pane at the page's cycle; a request while one runs is folded into one more
// draw at whatever the cycle is by then.
async function requestDraw(pane) {
  if (pane.busy) { pane.again = true; return; }
  pane.busy = true;
  pane.el.dataset.status = "drawing";
  try {
    do {
      pane.again = false;
      const view = pane.view;
      const K = Math.min(cycle, pane.field.cycles);
      const t0 = performance.now();
      await readTo(pane, K);
      if (view !== pane.view || !view.look) continue;
      const first = pane.drawn < 0;
      paint(pane, K);
      if (first) warmUp(pane, view);
      const ms = performance.now() - t0;
      info(pane, K);
      pane.draws += 1;
      pane.canvas.dataset.drawMs = ms.toFixed(1);
      if (pane.phases && pane.phases.firstDraw === undefined) {
        // Where the time of opening went, in ms, for bench/replay_page/measure.mjs.
        pane.phases.firstDraw = ms;
        pane.el.dataset.phases = JSON.stringify(Object.fromEntries(
          Object.entries(pane.phases).map(([k, v]) => [k, Math.round(v)])));
      }
      pane.canvas.dataset.draws = String(pane.draws);
      if (!pane.again) {
        pane.canvas.dataset.cycle = String(K);
        pane.el.dataset.status = "drawn";
      }
      readInBackground(pane);
    } while (pane.again);
  } catch (e) {
    failed(pane, e);
  } finally {
    pane.busy = false;
  }
}

function info(pane, K) {
  const { field } = pane;
  const C = field.cycles;
  const active = field.offsets[K];
  const front = K > 0 ? `wavefront ${K - 1}: ${field.offsets[K] - field.offsets[K - 1]} neurons, ` : "the resting field, ";
  const el = pane.el.querySelector(".info");
  el.textContent = `${field.name}: cycle ${K} of ${C}${K === C ? " (equilibrium)" : ""} — ${front}${active} active in the field` +
    ` · ${field.mode} stepper, ${field.neighbourhood}`;
  el.dataset.active = String(active);
  el.dataset.front = String(K > 0 ? field.offsets[K] - field.offsets[K - 1] : 0);
}

// ---------------------------------------------------------------------------------
// Hover: the neuron under the pointer.

async function hover(pane, e) {
  const { field, view } = pane;
  if (!view || !view.look) return;
  // The pixel under the pointer and the neuron it shows.
  const px = Math.floor((e.offsetX / pane.cssW) * view.PW), py = Math.floor((e.offsetY / pane.cssH) * view.PH);
  if (px < 0 || py < 0 || px >= view.PW || py >= view.PH) return;
  const p = py * view.PW + px;
  const coords = view.fixed.slice();
  coords[view.h] = px * view.s;
  if (field.dims.length > 1) coords[view.v] = (view.flip ? view.PH - 1 - py : py) * view.s;
  const token = (pane.hoverToken = (pane.hoverToken || 0) + 1);
  const K = pane.drawn;
  const ranges = coords.map((c) => [c, c + 1]);
  let slotText = "";
  let slot = null;
  const eqAct = Number((await ask({ op: "slice", key: pane.key, path: `fields/${field.name}/activation`, ranges }))[0]);
  if (token !== pane.hoverToken) return;
  if (field.weightsRank === field.dims.length) {
    const stored = (await ask({ op: "slice", key: pane.key, path: `fields/${field.name}/weights`, ranges }))[0];
    slot = adaptedSlot(stored, pane.run.version);
    if (token !== pane.hoverToken) return;
  } else if (field.weightsRank) {
    const w = await ask({ op: "slice", key: pane.key, path: `fields/${field.name}/weights`,
      ranges: [...ranges, []] });
    if (token !== pane.hoverToken) return;
    slotText = `weights [${Array.from(w).join(", ")}]`;
  }
  const w = view.wave[p] - 1;
  const activeAtK = w >= 0 && w < K;
  const world = field.axes.map((a, i) => field.firstCentre[i] + coords[i] * field.cellSize[i]);
  const worldText = pane.run.scenario && field.name !== "coordination" ? ` = (${world.map((v, i) => (field.axes[i] === "theta" ?
    `${((v * 180) / Math.PI).toFixed(0)}°` : v.toFixed(2))).join(", ")})` : "";
  const offset = slot !== null && slot >= 0 && field.slots && slot < field.slots.length ? ` → (${field.slots[slot].map((v) => (v > 0 ? `+${v}` : v)).join(",")})` : "";
  if (slot !== null) {
    slotText = activeAtK ? `adapted slot ${slot}${offset}` : `adapted slot -1 (at rest; ${slot} at equilibrium)`;
  }
  const el = pane.el.querySelector(".hover");
  const status = view.look[p] & 256 ? "obstacle" : activeAtK ? `active since cycle ${w + 1} (wavefront ${w})` :
    w >= K ? `at rest at cycle ${K}; turns active in cycle ${w + 1}` :
    eqAct > 0 ? `at rest at cycle ${K}; active at equilibrium` : "never active";
  el.textContent = `(${coords.join(", ")})${worldText}: activation ${activeAtK ? eqAct : 0}` +
    (activeAtK ? "" : ` (${eqAct} at equilibrium)`) + `, ${slotText}, ${status}`;
  Object.assign(el.dataset, { neuron: coords.join(","), activation: String(activeAtK ? eqAct : 0),
    equilibrium: String(eqAct), slot: String(slot === null ? "" : activeAtK ? slot : -1),
    wave: String(activeAtK ? w : -1), cycle: String(K) });
}

// ---------------------------------------------------------------------------------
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

function drawOverlay(pane) {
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
  if (sched && sched.steps) {
    const t = Math.min(step, sched.steps - 1);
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
    } else if (field.name === "coordination" && sched.samples) {
      const pts = [];
      for (let s = 0; s < sched.steps; ++s) pts.push(toOverlay(pane, [sched.samples[s * R + view.h], sched.samples[s * R + view.v]]));
      line(pts, "#000", 3.5);
      line(pts, "#ff7f00", 2);
      const cur = [sched.samples[t * R + view.h], sched.samples[t * R + view.v]];
      const [px, py] = toOverlay(pane, cur);
      ctx.fillStyle = "#ff7f00";
      ctx.strokeStyle = "#fff";
      ctx.beginPath();
      ctx.arc(px, py, 5 * dpr, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      drawn.poses.push({ samples: Array.from({ length: R }, (_, r) => sched.samples[t * R + r]), px: px / dpr, py: py / dpr });
      const off = field.dims.length > 2 && [...Array(R).keys()].some((a) => a !== view.h && a !== view.v &&
        sched.samples[t * R + a] !== view.fixed[a]);
      legend.push(`orange: the schedule, the dot at step ${t}${off ? " (projected: that step is on another slice)" : ""}`);
    }
  }
  pane.overlay.dataset.step = String(step);
  pane.overlay.dataset.poses = JSON.stringify(drawn.poses);
  pane.el.querySelector(".legend-plans").textContent = legend.join(" · ");
}

// ---------------------------------------------------------------------------------
// Controls.

ui.cycle.addEventListener("input", () => setCycle(Number(ui.cycle.value)));
ui.number.addEventListener("change", () => setCycle(Number(ui.number.value)));
ui.step.addEventListener("input", () => setStep(Number(ui.step.value)));
document.getElementById("step-back").addEventListener("click", () => { pause(); setCycle(cycle - 1); });
document.getElementById("step-forward").addEventListener("click", () => { pause(); setCycle(cycle + 1); });
ui.play.addEventListener("click", () => (playing ? pause() : play()));

function pause() {
  playing = false;
  ui.play.textContent = "Play";
}

function play() {
  if (cycle >= maxCycles()) setCycle(0);
  playing = true;
  ui.play.textContent = "Pause";
  let last = performance.now(), carry = 0;
  const tick = (now) => {
    if (!playing) return;
    carry += ((now - last) / 1000) * Number(ui.speed.value);
    last = now;
    const advance = Math.floor(carry);
    if (advance > 0 && !panes.some((p) => p.busy)) {
      carry -= advance;
      setCycle(cycle + advance);
      if (cycle >= maxCycles()) { pause(); return; }
    }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

// Keys: arrows step a cycle (with Shift, ten), space plays and pauses; not while typing.
document.addEventListener("keydown", (e) => {
  if (e.target.matches && e.target.matches("input[type=number], select")) return;
  if (!panes.some((p) => p.field)) return;
  if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
    e.preventDefault();
    pause();
    setCycle(cycle + (e.key === "ArrowRight" ? 1 : -1) * (e.shiftKey ? 10 : 1));
  } else if (e.key === " ") {
    e.preventDefault();
    if (playing) pause(); else play();
  }
});

document.getElementById("open-a").addEventListener("change", (e) => {
  if (e.target.files[0]) openSource(0, { blob: e.target.files[0] }, e.target.files[0].name);
});
document.getElementById("open-b").addEventListener("change", (e) => {
  if (e.target.files[0]) openSource(panes.length ? 1 : 0, { blob: e.target.files[0] }, e.target.files[0].name);
});
document.addEventListener("dragover", (e) => { e.preventDefault(); document.body.classList.add("dragging"); });
document.addEventListener("dragleave", () => document.body.classList.remove("dragging"));
document.addEventListener("drop", (e) => {
  e.preventDefault();
  document.body.classList.remove("dragging");
  const files = Array.from(e.dataTransfer.files).slice(0, 2);
  // Two files fill both panes; one goes to the pane it was dropped on (the first else).
  const target = e.target.closest && e.target.closest(".pane");
  const at = files.length > 1 ? 0 : target ? panes.findIndex((p) => p.el === target) : 0;
  files.forEach((f, i) => openSource(Math.max(0, at) + i, { blob: f }, f.name));
});

(async () => {
  const urls = new URLSearchParams(location.search).getAll("file").slice(0, 2);
  document.body.dataset.state = urls.length ? "loading" : "ready";
  await Promise.all(urls.map((u, i) => openUrl(i, u)));
  updateControls();
  const k = new URLSearchParams(location.search).get("cycle");
  setCycle(k === null ? maxCycles() : Number(k));
  document.body.dataset.state = "ready";
})();

// For scripts and tests: the page's own entry points, the same the controls use.
window.wennReplay = { setCycle, setStep, panes, openSource, stats: () => ask({ op: "stats" }), get cycle() { return cycle; }, get step() { return step; } };
