// Drawing a pane's field at a cycle: the colours, the wavefront log read by hyperslab
// (as the slider asks, then the rest in the background) and marked on the view, and the
// repaint of the neurons that changed (or of every pixel in one pass).
import { ask, page, failed, PIECE } from "./state.js";

const REST = [158, 158, 158];
const OBSTACLE = [0, 0, 0];
const FRONT = [255, 255, 255];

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

// Neuron index -> pixel of the view, or -1 when the neuron is off the slice.
export function pixelMapper(field, view) {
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
export function catchUp(pane) {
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
export async function requestDraw(pane) {
  if (pane.busy) { pane.again = true; return; }
  pane.busy = true;
  pane.el.dataset.status = "drawing";
  try {
    do {
      pane.again = false;
      const view = pane.view;
      const K = Math.min(page.cycle, pane.field.cycles);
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
