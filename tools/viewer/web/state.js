// The page's shared state: the file reader's worker, the panes, the page's cycle and
// schedule step (one for all panes), the controls' elements and the messages.

// ---------------------------------------------------------------------------------
// The worker that reads the files (h5worker.js).

// index.html starts it before the modules load; a page without it starts its own.
const worker = self.wennWorker || new Worker(new URL("./h5worker.js", import.meta.url), { type: "module" });
const waiting = new Map();
let nextId = 1;
worker.onmessage = (e) => {
  const { id, ok, result, error } = e.data;
  const w = waiting.get(id);
  waiting.delete(id);
  if (ok) w.resolve(result); else w.reject(new Error(error));
};
worker.onerror = (e) => showMessage(`the file reader failed to start: ${e.message || "see the console"}`);
if (worker.failed) showMessage(`the file reader failed to start: ${worker.failed}`);

export function ask(msg, transfer = []) {
  return new Promise((resolve, reject) => {
    const id = nextId++;
    waiting.set(id, { resolve, reject });
    worker.postMessage({ ...msg, id }, transfer);
  });
}

// ---------------------------------------------------------------------------------
// Page state: one or two panes, one cycle for all.

export const panes = [];
export const ui = {
  cycle: document.getElementById("cycle"),
  number: document.getElementById("cycle-number"),
  of: document.getElementById("cycle-of"),
  play: document.getElementById("play"),
  speed: document.getElementById("speed"),
  step: document.getElementById("step"),
  stepOf: document.getElementById("step-of"),
};
// The page's cycle and schedule step, and whether it plays: one object, so that every
// module sees (and the controls set) the same values.
export const page = { cycle: 0, step: 0, playing: false };

export function showMessage(text) {
  document.getElementById("message").textContent = text;
  document.body.dataset.message = text;
}

export function maxCycles() {
  return Math.max(0, ...panes.filter((p) => p.field).map((p) => p.field.cycles));
}

export function maxSteps() {
  return Math.max(0, ...panes.filter((p) => p.run && p.run.schedule).map((p) => p.run.schedule.steps));
}

export function updateControls() {
  const C = maxCycles();
  document.getElementById("controls").hidden = !panes.some((p) => p.field);
  ui.cycle.max = ui.number.max = String(C);
  if (page.cycle > C) page.cycle = C;
  ui.cycle.value = ui.number.value = String(page.cycle);
  ui.of.textContent = `of ${C}`;
  const T = maxSteps();
  document.getElementById("schedule-controls").hidden = T === 0;
  ui.step.max = String(Math.max(0, T - 1));
  if (page.step > T - 1) page.step = Math.max(0, T - 1);
  ui.step.value = String(page.step);
  ui.stepOf.textContent = T ? `${page.step} of ${T - 1}` : "";
}

export function paneMessage(pane, text) {
  const m = pane.el.querySelector(".pane-message");
  m.textContent = text;
  pane.el.dataset.message = text;
}

// A read that failed (a damaged file): one line on the pane and at the top.
export function failed(pane, e) {
  const line = `${pane.name}: ${e.message}`;
  paneMessage(pane, line);
  showMessage(line);
  pane.el.dataset.status = "error";
}


// The most pixels a side of a field's canvas: a larger slice is drawn one pixel per block
// of neurons, its first (what the browser's pixelated scaling of a neuron-per-pixel
// canvas to the page would show of it anyway). In chromium (headless, software
// compositing) every frame of a changed canvas costs in proportion to its pixels, and a
// 4096 x 4096 one now and then 0.2-0.5 s (bench/README.md). ?canvas=N sets it.
export const CANVAS_MAX = Number(new URLSearchParams(location.search).get("canvas")) || 1024;

// Entries of the log a background read asks for at once: about 10 ms of marking, so the
// page answers the slider between pieces. (?piece=N sets it, for the tests: a small
// file read in many pieces.)
export const PIECE = Number(new URLSearchParams(location.search).get("piece")) || 1 << 21;
