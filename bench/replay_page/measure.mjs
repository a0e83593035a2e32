// Times the replay page (tools/viewer/web) in Debian's chromium, headless, on one run
// file, and weighs it:
// - open: from navigation until the first cycle is drawn and a frame holding it is
//   presented, with the page's own split (data-phases);
// - background: from the end of opening until the rest of the wavefront log is read and
//   marked (the pane's data-log="read"), after which any move costs a repaint only;
// - a jump to the last cycle made right at opening, before the background read is done;
// - slider moves once the log is read: from the input event until the page has drawn the
//   cycle (the changed pixels painted, the canvas updated) and the next frame is
//   presented; beside it ("drawn in") the time until the page has drawn it (data-cycle);
// - memory once every move is done: the page's renderer process's resident set (the page,
//   its worker, the WebAssembly heap, the canvas and what the compositor is handed), the
//   JS heaps of the page and of the worker (CDP Runtime.getHeapUsage, array buffers
//   included) and the worker's WebAssembly heap.
//
// Usage: node bench/replay_page/measure.mjs RUN.h5 [ROUNDS] [--picker | --whole]
//   --picker: the file opened through the page's file picker (read piece by piece from
//   disk) instead of the URL `wenn_view.py serve` prints (read as it downloads);
//   --whole: that URL with ?download=whole, the file fetched whole before it is opened.
import { createRequire } from "node:module";
import { spawn } from "node:child_process";
import path from "node:path";
import fs from "node:fs";
import os from "node:os";

const here = path.dirname(new URL(import.meta.url).pathname);
const source = path.resolve(here, "../..");
const picker = process.argv.includes("--picker");
const whole = process.argv.includes("--whole") ? "&download=whole" : "";
const [run, roundsArg] = process.argv.slice(2).filter((a) => !a.startsWith("--"));
if (!run) {
  console.error("usage: node bench/replay_page/measure.mjs RUN.h5 [ROUNDS] [--picker | --whole]");
  process.exit(2);
}
const rounds = Number(roundsArg || 3);
const puppeteer = createRequire(path.join(source, "tools/viewer/web/package.json"))("puppeteer-core");
const server = spawn("/usr/bin/python3", [path.join(source, "tools/viewer/wenn_view.py"), "serve", run],
  { stdio: ["ignore", "pipe", "inherit"] });
const url = await new Promise((resolve) => {
  let text = "";
  server.stdout.on("data", (d) => {
    text += d;
    if (text.includes("\n")) resolve(text.split("\n")[0]);
  });
});
// A browser of its own for each round, so that the memory weighed is one page's.
let browser, profile;
async function launch() {
  profile = fs.mkdtempSync(path.join(os.tmpdir(), "wenn-replay-bench-"));
  browser = await puppeteer.launch({ executablePath: "/usr/bin/chromium", headless: true, userDataDir: profile,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage"] });
}
async function quit() {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
const median = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];
const MB = (b) => (b / 1e6).toFixed(0);

// The page's renderer process (the largest of this browser's: the others hold blank and
// spare pages of about 100 MB, mostly chromium's own code), from /proc/PID/smaps: its
// resident bytes, of which anonymous (the JS and WebAssembly heaps, their array buffers,
// the canvas's own pixels), shared memory (what the compositor is handed) and chromium's
// mapped code and data (shared with its other processes).
function renderer() {
  let best = null;
  for (const pid of fs.readdirSync("/proc").filter((d) => /^\d+$/.test(d))) {
    try {
      const cmd = fs.readFileSync(`/proc/${pid}/cmdline`, "utf8");
      if (!cmd.includes("--type=renderer") || !cmd.includes(profile)) continue;
      const m = { rss: 0, anon: 0, shm: 0, code: 0 };
      let kind = "anon";
      for (const line of fs.readFileSync(`/proc/${pid}/smaps`, "utf8").split("\n")) {
        if (/^[0-9a-f]+-[0-9a-f]+ /.test(line)) {
          const name = line.split(/\s+/).slice(5).join(" ");
          kind = name.startsWith("/memfd:") || name.startsWith("/dev/shm") ? "shm" : name.startsWith("/") ? "code" : "anon";
        } else if (line.startsWith("Rss:")) {
          const kb = Number(line.split(/\s+/)[1]) * 1024;
          m.rss += kb;
          m[kind] += kb;
        }
      }
      if (!best || m.rss > best.rss) best = m;
    } catch (e) {
      // gone meanwhile
    }
  }
  return best;
}

async function openPage(query) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const t0 = Date.now();
  if (picker) {
    await page.goto(url.split("?")[0]);
    await (await page.$("#open-a")).uploadFile(path.resolve(run));
  } else {
    await page.goto(`${url}${query}${whole}`);
  }
  await page.waitForFunction(() => document.querySelector("#pane-a .field-canvas")?.dataset.cycle === "0",
    { timeout: 300000, polling: 20 });
  // Until a frame holding the first draw is presented.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0))));
  return { page, ms: Date.now() - t0 };
}

// One slider move: from the input event to the drawn cycle and the next frame.
function move(page, K) {
  return page.evaluate((K) => new Promise((resolve) => {
    const c = document.querySelector("#pane-a .field-canvas");
    const t = performance.now();
    const obs = new MutationObserver(() => {
      if (c.dataset.cycle === String(K) && document.getElementById("pane-a").dataset.status === "drawn") {
        obs.disconnect();
        const drawn = performance.now() - t;
        requestAnimationFrame(() => setTimeout(() => resolve({ ms: performance.now() - t, drawn }), 0));
      }
    });
    obs.observe(c, { attributes: true });
    const s = document.getElementById("cycle");
    s.value = String(K);
    s.dispatchEvent(new Event("input", { bubbles: true }));
  }), K);
}

const opens = [], phases = [], background = [], early = [], redraws = {}, memory = [];
for (let r = 0; r < rounds; ++r) {
  await launch();
  const { page, ms } = await openPage("&cycle=0");
  opens.push(ms);
  const t0 = Date.now();
  await page.waitForFunction(() => document.getElementById("pane-a").dataset.log === "read", { timeout: 300000, polling: 10 });
  background.push(Date.now() - t0);
  phases.push(await page.$eval("#pane-a", (p) => p.dataset.phases));
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  const h = Math.floor(C / 2), q = Math.floor(C / 4);
  const moves = [["step +1 from 0", 1], ["jump to C/2", h], ["step +1", h + 1], ["step -1", h],
    ["jump to C", C], ["jump back to C/4", q], ["step +1 at C/4", q + 1], ["jump to 0", 0],
    ["jump 0 -> C", C], ["jump C -> 0", 0]];
  for (const [name, K] of moves) {
    const { ms: t, drawn } = await move(page, K);
    (redraws[name] ||= []).push([t, drawn]);
  }
  const st = await page.evaluate(() => window.wennReplay.stats());
  const main = await page.target().createCDPSession();
  const mainHeap = await main.send("Runtime.getHeapUsage");
  const worker = page.workers()[0];
  const workerHeap = worker ? await worker.client.send("Runtime.getHeapUsage") : null;
  memory.push({ renderer: renderer(), main: mainHeap, worker: workerHeap, read: st.bytes, wasm: st.wasmHeap });
  await page.close();
  // A jump to the end right at opening, before the background read is done.
  {
    const { page } = await openPage("&cycle=0");
    const C = Number(await page.$eval("#cycle", (e) => e.max));
    early.push((await move(page, C)).ms);
    await page.close();
  }
  await quit();
}
console.log(`${path.basename(run)}${picker ? " through the picker" : whole ? " fetched whole" : ""}:`);
console.log(`  open (navigation to the first cycle drawn and presented) ms: ${opens.join(", ")} (median ${median(opens)})`);
console.log(`    of which (ms): ${phases.join(" ")}`);
console.log(`  background read of the rest of the log, after opening, ms: ${background.join(", ")} (median ${median(background)})`);
console.log(`  jump to C right at opening (log not yet read) ms: ${early.map((v) => v.toFixed(0)).join(", ")} (median ${median(early).toFixed(0)})`);
for (const [name, list] of Object.entries(redraws)) {
  console.log(`  redraw ${name}: ${list.map(([t]) => t.toFixed(0)).join(", ")} ms (median ${median(list.map(([t]) => t)).toFixed(0)});` +
    ` drawn in ${list.map(([, d]) => d.toFixed(0)).join(", ")}`);
}
for (const m of memory) {
  const heap = (h) => (h ? `${MB(h.usedSize)} MB used of ${MB(h.totalSize)}, ${MB(h.backingStorageSize || 0)} MB array buffers` : "?");
  const r = m.renderer;
  console.log(`  memory: the page's renderer process ${MB(r.rss)} MB resident (${MB(r.anon)} anonymous, ${MB(r.shm)} shared memory, ` +
    `${MB(r.code)} chromium's mapped files); page JS heap ${heap(m.main)}; ` +
    `worker JS heap ${heap(m.worker)}, its WebAssembly heap ${MB(m.wasm)} MB${picker ? `; ${MB(m.read)} MB read from the file` : ""}`);
}
server.kill();
