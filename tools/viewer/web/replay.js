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
// its field is read and marked on the view; the overlay's data-step and data-poses say
// which schedule step it draws and where (on a coordination field: each axis's robot,
// sample and cell).
//
// The modules, by job: state.js (the worker, the panes, the page's cycle and step),
// open.js (opening files), view.js (a pane's field, axes and slice), draw.js (colours,
// the log, the repaint), plans.js (obstacles, paths, the schedule's poses),
// coordination.js (the schedule in a coordination field's cells), hover.js (the neuron
// under the pointer); this one, the controls.
import { ask, panes, ui, page, maxCycles, maxSteps, updateControls } from "./state.js";
import { requestDraw } from "./draw.js";
import { drawOverlay } from "./plans.js";
import { openSource, openUrl } from "./open.js";

function setCycle(k) {
  page.cycle = Math.max(0, Math.min(maxCycles(), Math.round(k)));
  ui.cycle.value = ui.number.value = String(page.cycle);
  for (const p of panes) if (p.field) requestDraw(p);
}

function setStep(t) {
  page.step = Math.max(0, Math.min(maxSteps() - 1, Math.round(t)));
  ui.step.value = String(page.step);
  ui.stepOf.textContent = `${page.step} of ${maxSteps() - 1}`;
  for (const p of panes) if (p.field) drawOverlay(p);
}

// ---------------------------------------------------------------------------------
// Controls.

ui.cycle.addEventListener("input", () => setCycle(Number(ui.cycle.value)));
ui.number.addEventListener("change", () => setCycle(Number(ui.number.value)));
ui.step.addEventListener("input", () => setStep(Number(ui.step.value)));
document.getElementById("step-back").addEventListener("click", () => { pause(); setCycle(page.cycle - 1); });
document.getElementById("step-forward").addEventListener("click", () => { pause(); setCycle(page.cycle + 1); });
ui.play.addEventListener("click", () => (page.playing ? pause() : play()));

function pause() {
  page.playing = false;
  ui.play.textContent = "Play";
}

function play() {
  if (page.cycle >= maxCycles()) setCycle(0);
  page.playing = true;
  ui.play.textContent = "Pause";
  let last = performance.now(), carry = 0;
  const tick = (now) => {
    if (!page.playing) return;
    carry += ((now - last) / 1000) * Number(ui.speed.value);
    last = now;
    const advance = Math.floor(carry);
    if (advance > 0 && !panes.some((p) => p.busy)) {
      carry -= advance;
      setCycle(page.cycle + advance);
      if (page.cycle >= maxCycles()) { pause(); return; }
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
    setCycle(page.cycle + (e.key === "ArrowRight" ? 1 : -1) * (e.shiftKey ? 10 : 1));
  } else if (e.key === " ") {
    e.preventDefault();
    if (page.playing) pause(); else play();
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
window.wennReplay = { setCycle, setStep, panes, openSource, stats: () => ask({ op: "stats" }), get cycle() { return page.cycle; }, get step() { return page.step; } };
