// Times the replay page (tools/viewer/web) in Debian's chromium, headless, on one run
// file: how long it takes to open (from navigation until the first cycle is drawn), and
// how long the slider takes to redraw (from the input event until the page has drawn
// the cycle: the wavefronts read, the changed pixels painted, the canvas updated).
//
// Usage: node bench/replay_page/measure.mjs RUN.h5 [ROUNDS] [--picker]
//   --picker: the file opened through the page's file picker (read piece by piece from
//   disk) instead of the URL `wenn_view.py serve` prints (fetched whole).
import { createRequire } from "node:module";
import { spawn } from "node:child_process";
import path from "node:path";
import fs from "node:fs";
import os from "node:os";

const here = path.dirname(new URL(import.meta.url).pathname);
const source = path.resolve(here, "../..");
const picker = process.argv.includes("--picker");
const [run, roundsArg] = process.argv.slice(2).filter((a) => a !== "--picker");
if (!run) {
  console.error("usage: node bench/replay_page/measure.mjs RUN.h5 [ROUNDS]");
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
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "wenn-replay-bench-"));
const browser = await puppeteer.launch({ executablePath: "/usr/bin/chromium", headless: true, userDataDir: profile,
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage"] });
const median = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];

const opens = [];
const phases = [];
const redraws = {};
for (let r = 0; r < rounds; ++r) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const t0 = Date.now();
  if (picker) {
    await page.goto(url.split("?")[0]);
    await (await page.$("#open-a")).uploadFile(path.resolve(run));
  } else {
    await page.goto(`${url}&cycle=0`);
  }
  await page.waitForFunction(() => document.querySelector("#pane-a .field-canvas")?.dataset.cycle === "0",
    { timeout: 300000, polling: 20 });
  opens.push(Date.now() - t0);
  phases.push(await page.$eval("#pane-a", (p) => p.dataset.phases));
  const st = await page.evaluate(() => window.wennReplay.stats());
  phases.push(`(read ${(st.bytes / 1e6).toFixed(1)} MB in ${st.requests} requests at cycle 0)`);
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  // Each move: from the input event to the drawn cycle, timed in the page.
  const moves = [["step +1 from 0", 1], ["jump to C/2", Math.floor(C / 2)], ["step +1", Math.floor(C / 2) + 1],
    ["step -1", Math.floor(C / 2)], ["jump to C", C], ["jump back to C/4", Math.floor(C / 4)],
    ["step +1 (read before)", Math.floor(C / 4) + 1], ["to C/2 again (read before)", Math.floor(C / 2)]];
  for (const [name, K] of moves) {
    const ms = await page.evaluate((K) => new Promise((resolve) => {
      const c = document.querySelector("#pane-a .field-canvas");
      const t = performance.now();
      const obs = new MutationObserver(() => {
        if (c.dataset.cycle === String(K) && document.getElementById("pane-a").dataset.status === "drawn") {
          obs.disconnect();
          // Until the frame with the new pixels is presented.
          requestAnimationFrame(() => resolve(performance.now() - t));
        }
      });
      obs.observe(c, { attributes: true });
      const s = document.getElementById("cycle");
      s.value = String(K);
      s.dispatchEvent(new Event("input", { bubbles: true }));
    }), K);
    (redraws[name] ||= []).push(ms);
  }
  const end = await page.evaluate(() => window.wennReplay.stats());
  phases.push(`(${(end.bytes / 1e6).toFixed(1)} MB after the moves)`);
  await page.close();
}
console.log(`${path.basename(run)}${picker ? " through the picker" : ""}: open (navigation to first drawn cycle) ms: ${opens.join(", ")} (median ${median(opens)})`);
console.log(`  of which (ms): ${phases.join(" ")}`);
for (const [name, list] of Object.entries(redraws)) {
  console.log(`  redraw ${name}: ${list.map((v) => v.toFixed(0)).join(", ")} ms (median ${median(list).toFixed(0)})`);
}
await browser.close();
server.kill();
fs.rmSync(profile, { recursive: true, force: true });
