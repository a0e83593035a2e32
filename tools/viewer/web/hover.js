import { adaptedSlot } from "./runformat.js";
import { ask } from "./state.js";
import { coordinationOf, samplesOf } from "./coordination.js";

// Hover: the neuron under the pointer.

export async function hover(pane, e) {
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
  // On a coordination field, the samples of each robot's path the cell spans.
  const co = coordinationOf(pane.run, field);
  const spans = co ? coords.map((c, a) => samplesOf(co, a, c)) : null;
  const spanText = spans ? ` = ${spans.map(([a, b], i) => `${co.robots[i]} ${a === b ? `sample ${a}` : `samples ${a}-${b}`}`).join(", ")}` : "";
  const world = field.axes.map((a, i) => field.firstCentre[i] + coords[i] * field.cellSize[i]);
  const worldText = pane.run.scenario && !co ? ` = (${world.map((v, i) => (field.axes[i] === "theta" ?
    `${((v * 180) / Math.PI).toFixed(0)}°` : v.toFixed(2))).join(", ")})` : "";
  const offset = slot !== null && slot >= 0 && field.slots && slot < field.slots.length ? ` → (${field.slots[slot].map((v) => (v > 0 ? `+${v}` : v)).join(",")})` : "";
  if (slot !== null) {
    slotText = activeAtK ? `adapted slot ${slot}${offset}` : `adapted slot -1 (at rest; ${slot} at equilibrium)`;
  }
  const el = pane.el.querySelector(".hover");
  const status = view.look[p] & 256 ? "obstacle" : activeAtK ? `active since cycle ${w + 1} (wavefront ${w})` :
    w >= K ? `at rest at cycle ${K}; turns active in cycle ${w + 1}` :
    eqAct > 0 ? `at rest at cycle ${K}; active at equilibrium` : "never active";
  el.textContent = `(${coords.join(", ")})${worldText}${spanText}: activation ${activeAtK ? eqAct : 0}` +
    (activeAtK ? "" : ` (${eqAct} at equilibrium)`) + `, ${slotText}, ${status}`;
  Object.assign(el.dataset, { neuron: coords.join(","), activation: String(activeAtK ? eqAct : 0),
    equilibrium: String(eqAct), slot: String(slot === null ? "" : activeAtK ? slot : -1),
    wave: String(activeAtK ? w : -1), cycle: String(K) });
  if (spans) el.dataset.samples = JSON.stringify(spans); else delete el.dataset.samples;
}
