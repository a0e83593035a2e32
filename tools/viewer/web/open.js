// Opening run files into panes: from the server (fetched whole) or picked or dropped.
import { parseScenario } from "./scenario.js";
import { ask, panes, updateControls, showMessage, paneMessage } from "./state.js";
import { chooseField, chooseView, viewFromControls, relayout } from "./view.js";
import { hover } from "./hover.js";


let nextKey = 1;

export function makePane(index) {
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


// source: { buffer } (a file the server served, fetched whole) or { blob } (a File picked
// or dropped, read piece by piece); h5worker.js says why.
export async function openSource(index, source, name, fetchMs = 0) {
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
    // fetch: until the response's headers (read as it downloads) or its whole body;
    // open: the worker's, with any wait for libhdf5's WebAssembly and the download.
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
  // The problem as numbers where the file has it; files written before it, their text.
  if (run.problem) {
    pane.scenario = run.problem;
  } else if (run.scenario) {
    try { pane.scenario = parseScenario(run.scenario); } catch (e) { pane.scenarioError = e.message; }
  }
  pane.el.querySelector(".view-controls").hidden = false;
  pane.el.querySelector(".stack").hidden = false;
  const select = pane.el.querySelector(".field");
  select.replaceChildren(...run.fields.map((f) => new Option(`${f.name} (${f.dims.join(" x ")})`, f.name)));
  await chooseField(pane, run.fields[0].name);
  document.body.dataset.state = "ready";
}

// A served file: streamed into shared memory that the worker reads as it arrives, and
// by range requests where it reads far ahead of the download (h5worker.js,
// streamedFile), when the page is cross-origin isolated (`wenn_view.py serve` makes it
// so) and the server takes ranges; else fetched whole first.
// ?download=0 (for the tests): no download, every read a range request; ?download=whole
// (for bench/replay_page): the whole file fetched before it is opened.
const DOWNLOAD = new URLSearchParams(location.search).get("download");
const RANGES_ONLY = DOWNLOAD === "0";

export async function openUrl(index, url) {
  const name = decodeURIComponent(url.split("/").pop());
  const t0 = performance.now();
  let source;
  try {
    const r = await fetch(url);
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    const size = Number(r.headers.get("Content-Length"));
    if (self.crossOriginIsolated && DOWNLOAD !== "whole" && r.body && r.headers.get("Accept-Ranges") === "bytes" &&
        size > 0 && size < 2 ** 31) {
      const data = new Uint8Array(new SharedArrayBuffer(size));
      const progress = new Int32Array(new SharedArrayBuffer(8));
      if (RANGES_ONLY) {
        r.body.cancel();
        Atomics.store(progress, 1, -1);
      } else {
        download(r.body, data, progress);
      }
      source = { stream: { url, data, progress } };
    } else {
      source = { buffer: await r.arrayBuffer() };
    }
  } catch (e) {
    const pane = makePane(index);
    pane.el.dataset.status = "error";
    paneMessage(pane, `${name}: cannot be fetched (${e.message})`);
    showMessage(`${name}: cannot be fetched (${e.message})`);
    return;
  }
  await openSource(index, source, name, performance.now() - t0);
}

// The body into data, progress[0] the bytes arrived so far, each piece announced to the
// worker waiting for it; progress[1] = -1 if the download fails (the worker then asks
// for what it still needs by range requests).
async function download(body, data, progress) {
  const reader = body.getReader();
  let at = 0;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      if (at + value.length > data.length) throw new Error("longer than its Content-Length");
      data.set(value, at);
      at += value.length;
      Atomics.store(progress, 0, at);
      Atomics.notify(progress, 0);
    }
    if (at !== data.length) throw new Error(`ended after ${at} of ${data.length} bytes`);
  } catch (e) {
    Atomics.store(progress, 1, -1);
    Atomics.notify(progress, 0);
  }
}
