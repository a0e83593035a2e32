// The replay page (tools/viewer/web/) in Debian's chromium, headless, driven through the
// DevTools protocol by puppeteer-core (which downloads no browser). Fixture run files
// come from the real `wenn simulate` and `wenn plan`; what the canvas shows at a cycle
// is compared pixel by pixel (one pixel a neuron) with `wenn replay --cycle K --export`
// read by h5py (tests/tools/replay_page_reference.py), the counts with its --csv table,
// and the schedule's poses with /schedule (on a coordination field, in the cells of
// /paths/<robot>/coordination_cells). Every wait is for a state the page sets
// (data-cycle once a cycle is drawn, data-step once the plans are), never a sleep.
// A screenshot of each case lands in OUTDIR.
//
// Usage: node test_replay_page.mjs WENN_BINARY SOURCE_DIR OUTDIR
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawn } from "node:child_process";
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";
import readline from "node:readline";

const [WENN, SOURCE, OUT] = process.argv.slice(2).map((p) => path.resolve(p));
if (!OUT) {
  console.error("usage: node test_replay_page.mjs WENN_BINARY SOURCE_DIR OUTDIR");
  process.exit(2);
}
const WEB = path.join(SOURCE, "tools/viewer/web");
const PYTHON = "/usr/bin/python3";
const REFERENCE = path.join(SOURCE, "tests/tools/replay_page_reference.py");
const CHROMIUM = "/usr/bin/chromium";
const puppeteer = createRequire(path.join(WEB, "package.json"))("puppeteer-core");

fs.rmSync(OUT, { recursive: true, force: true });
fs.mkdirSync(OUT, { recursive: true });
const WORK = path.join(OUT, "work");
fs.mkdirSync(WORK);

// Two robots crossing in a small room (tests/tools/fixtures/two_robots.ws, as
// test_viewer.py plans it): a coordinated plan with /schedule in a fraction of a second.
const TWO_ROBOTS = fs.readFileSync(path.join(SOURCE, "tests/tools/fixtures/two_robots.ws"), "utf8");

const files = {};
let browser, server, base;
const servers = []; // more servers a test started, stopped at the end

function wenn(...args) {
  return execFileSync(WENN, args, { encoding: "utf8" });
}

// tests/tools/replay_page_reference.py, one process for the whole run: a JSON line a
// question, a JSON line an answer.
let referenceProcess, referenceLines;
async function reference(...args) {
  if (!referenceProcess) {
    referenceProcess = spawn(PYTHON, [REFERENCE, "serve"], { stdio: ["pipe", "pipe", "inherit"] });
    referenceLines = readline.createInterface({ input: referenceProcess.stdout })[Symbol.asyncIterator]();
  }
  referenceProcess.stdin.write(`${JSON.stringify(args.map(String))}\n`);
  const { value, done } = await referenceLines.next();
  if (done) throw new Error("replay_page_reference.py ended");
  const answer = JSON.parse(value);
  if (answer && answer.error) throw new Error(`replay_page_reference.py ${args[0]}: ${answer.error}`);
  return answer;
}

// The server of `wenn_view.py serve`, on a free port: it prints the URL when it listens.
async function startServer(...runs) {
  const proc = spawn(PYTHON, [path.join(SOURCE, "tools/viewer/wenn_view.py"), "serve", ...runs],
    { stdio: ["ignore", "pipe", "inherit"] });
  const url = await new Promise((resolve, reject) => {
    let text = "";
    proc.stdout.on("data", (d) => {
      text += d;
      const nl = text.indexOf("\n");
      if (nl >= 0) resolve(text.slice(0, nl).trim());
    });
    proc.on("exit", (code) => reject(new Error(`wenn_view.py serve exited with ${code}`)));
  });
  return [proc, url];
}

before(async () => {
  files.map = path.join(WORK, "map.h5");
  wenn("simulate", "--map", path.join(SOURCE, "scenarios/maps/default.map"), "--goal", "8", "8",
    "--start", "120", "88", "--out", files.map);
  files.case3 = path.join(WORK, "case3.h5");
  wenn("plan", path.join(SOURCE, "scenarios/case3.ws"), "--out", files.case3);
  // A car shifting sideways in an open room: its path needs reversals
  // (tests/tools/test_viewer.py's test_figures_mark_the_reversals).
  fs.writeFileSync(path.join(WORK, "shift.ws"), "Workspace:\n0 10\n0 10\nObstacles:\n0\nRobot:\n1\nRectangle\n" +
    ".6 -.3\n.6 .3\n-.3 .3\n-.3 -.3\nStart:\n5 5 0\nGoal:\n5 6.5 0\n" +
    "Settings:\nresolution 0.5\norientations 18\nkinematics carlike\n");
  files.shift = path.join(WORK, "shift.h5");
  wenn("plan", path.join(WORK, "shift.ws"), "--out", files.shift);
  fs.writeFileSync(path.join(WORK, "two.ws"), TWO_ROBOTS);
  files.two = path.join(WORK, "two.h5");
  wenn("plan", path.join(WORK, "two.ws"), "--mode", "event", "--out", files.two);
  files.pairs = path.join(WORK, "two_pairs.h5");
  wenn("plan", path.join(SOURCE, "tests/tools/fixtures/two_pairs.ws"), "--mode", "event", "--out", files.pairs);
  files.case8 = path.join(WORK, "case8.h5");
  wenn("plan", path.join(SOURCE, "scenarios/case8.ws"), "--mode", "event", "--out", files.case8);
  files.text = path.join(WORK, "notes.h5");
  fs.writeFileSync(files.text, "not HDF5 at all\n");
  files.foreign = path.join(WORK, "foreign.h5");
  execFileSync(PYTHON, ["-c", "import h5py,sys; f=h5py.File(sys.argv[1],'w'); f['x']=[1,2,3]; f.close()", files.foreign]);
  // LZ4 (wenn --compress lz4): the map, case 3's C-space, and a 1100 x 1100 map whose
  // log and occupancy span several chunks (for the page's reader against h5py).
  files.lz4 = path.join(WORK, "lz4.h5");
  wenn("simulate", "--map", path.join(SOURCE, "scenarios/maps/default.map"), "--goal", "8", "8",
    "--compress", "lz4", "--out", files.lz4);
  files.lz4case3 = path.join(WORK, "lz4case3.h5");
  wenn("plan", path.join(SOURCE, "scenarios/case3.ws"), "--compress", "lz4", "--out", files.lz4case3);
  files.lz4big = path.join(WORK, "lz4big.h5");
  execFileSync(PYTHON, ["-c", `
import sys, numpy as np
rng = np.random.default_rng(28)
img = np.where(rng.random((1100, 1100)) < 0.2, 0, 255).astype(np.uint8)
img[:4, :4] = 255
open(sys.argv[1], "wb").write(b"P5\\n1100 1100\\n255\\n" + img.tobytes())`, path.join(WORK, "big.pgm")]);
  wenn("simulate", "--map", path.join(WORK, "big.pgm"), "--goal", "1", "1", "--mode", "event",
    "--compress", "lz4", "--out", files.lz4big);
  // The map's LZ4 occupancy damaged inside its first block: a match reaching before the
  // block's start (token 0x0f, offset 0xffff).
  files.lz4bad = path.join(WORK, "lz4bad.h5");
  fs.copyFileSync(files.lz4, files.lz4bad);
  execFileSync(PYTHON, ["-c", `
import h5py, sys
with h5py.File(sys.argv[1], "r") as f:
    info = f["fields/map/occupancy"].id.get_chunk_info(0)
with open(sys.argv[1], "r+b") as out:
    out.seek(info.byte_offset + 16)
    out.write(bytes([0x0f, 0xff, 0xff]))`, files.lz4bad]);
  // Version 2 as the format defined it (docs/RUN_FILE.md): adapted-slot weights int8, -1
  // for none and s for slot s; made here from the map's version 3 file (0 for none, k for
  // slot k - 1), which wenn writes now.
  files.v2 = path.join(WORK, "v2.h5");
  fs.copyFileSync(files.map, files.v2);
  execFileSync(PYTHON, ["-c", `
import h5py, sys, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    assert f.attrs["format_version"] == 3
    g = f["fields/map"]
    w = g["weights"][...].astype(np.int16)
    del g["weights"]
    g["weights"] = (w - 1).astype(np.int8)
    f.attrs["format_version"] = np.int64(2)`, files.v2]);
  // A run file from a later wenn: format_version 4.
  files.future = path.join(WORK, "future.h5");
  fs.copyFileSync(files.map, files.future);
  execFileSync(PYTHON, ["-c", "import h5py,sys; f=h5py.File(sys.argv[1],'r+'); f.attrs['format_version']=4; f.close()", files.future]);

  [server, base] = await startServer(files.map, files.case3);
  assert.match(base, /^http:\/\/127\.0\.0\.1:\d+\/index\.html\?file=\/files\/map\.h5&file=\/files\/case3\.h5$/);
  browser = await puppeteer.launch({
    executablePath: CHROMIUM, headless: true, userDataDir: path.join(OUT, "chromium-profile"),
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage"],
  });
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.kill();
  for (const s of servers) s.kill();
  if (referenceProcess) referenceProcess.stdin.end();
});

async function openPage(query) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.errors = errors;
  await page.goto(`${base.split("?")[0]}${query}`);
  return page;
}

// The server serves the files named on its command line; others go through the picker.
function served(name) {
  return `/files/${name}`;
}

async function waitDrawn(page, pane, K) {
  await page.waitForFunction((pane, K) => {
    const el = document.getElementById(pane);
    return el && el.dataset.status === "drawn" && el.querySelector(".field-canvas").dataset.cycle === String(K);
  }, { timeout: 60000 }, pane, K);
}

// The slider, as a person moves it: its value and an input event.
async function slide(page, selector, value) {
  await page.evaluate((selector, value) => {
    const el = document.querySelector(selector);
    el.value = String(value);
    el.dispatchEvent(new Event("input", { bubbles: true }));
  }, selector, value);
}

async function canvasClasses(page, pane) {
  return page.evaluate((pane) => {
    const c = document.querySelector(`#${pane} .field-canvas`);
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let s = "";
    for (let i = 0; i < d.length; i += 4) {
      const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
      s += r === 0 && g === 0 && b === 0 ? "o" : r === 255 && g === 255 && b === 255 ? "f" :
        r === 158 && g === 158 && b === 158 ? "r" : "a";
    }
    return { W: c.width, H: c.height, classes: s, ...c.dataset,
      info: { ...document.querySelector(`#${pane} .info`).dataset } };
  }, pane);
}

function diff(expected, got, W) {
  const bad = [];
  for (let p = 0; p < expected.length && bad.length < 5; ++p) {
    if (expected[p] !== got[p]) bad.push(`(${p % W}, ${Math.floor(p / W)}): ${got[p]} for ${expected[p]}`);
  }
  return bad.join("; ");
}

// The canvas of a pane at cycle K against `wenn replay --cycle K`.
async function checkCycle(page, pane, run, K) {
  const got = await canvasClasses(page, pane);
  const fixed = JSON.parse(got.slice);
  const want = await reference("state", WENN, run, got.field, K, got.h, got.v, got.flip, JSON.stringify(fixed), WORK, got.block);
  assert.equal(got.W, want.W);
  assert.equal(got.H, want.H);
  assert.ok(got.classes === want.classes,
    `${path.basename(run)} ${got.field} cycle ${K} slice ${got.slice}: pixels differ from wenn replay: ${diff(want.classes, got.classes, want.W)}`);
  assert.equal(Number(got.info.active), want.active, "active neurons against the --csv table");
  assert.equal(Number(got.info.front), want.front, "the last wavefront's size against the --csv table");
  return want;
}

test("the page's scenario reader agrees with the Python viewer's on every bundled scenario", async () => {
  const { parseScenario } = await import(path.join(WEB, "scenario.js"));
  const dir = path.join(SOURCE, "scenarios");
  const names = fs.readdirSync(dir).filter((n) => n.endsWith(".ws"));
  assert.ok(names.length >= 8);
  const python = JSON.parse(execFileSync(PYTHON, ["-c", `
import json, sys
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, sys.argv[1])
from wennview import scenario
out = {}
for p in sys.argv[2:]:
    s = scenario.parse(open(p).read())
    out[p] = {"workspace": list(s.workspace) if s.workspace else None,
              "obstacles": [[list(v) for v in o.vertices] for o in s.obstacles],
              "robots": [[list(v) for v in r.vertices] for r in s.robots]}
print(json.dumps(out))`, path.join(SOURCE, "tools/viewer"), ...names.map((n) => path.join(dir, n))], { encoding: "utf8" }));
  for (const n of names) {
    const p = path.join(dir, n);
    assert.deepEqual(parseScenario(fs.readFileSync(p, "utf8")), python[p], n);
  }
});

// A planned run's workspace, obstacles and robot come from /problem_* (the problem as
// numbers), not its text: the same polygons as its scenario file's text, read by the
// page's own parser, to rounding.
test("a planned run's problem is read from its numbers and equals its scenario text", async () => {
  const { parseScenario } = await import(path.join(WEB, "scenario.js"));
  const page = await openPage(`?file=${served("case3.h5")}&cycle=0`);
  await waitDrawn(page, "pane-a", 0);
  const got = await page.evaluate(() => {
    const p = window.wennReplay.panes[0];
    return { fromNumbers: p.run.problem !== undefined && p.scenario === p.run.problem, scenario: p.scenario };
  });
  assert.ok(got.fromNumbers, "the pane draws /problem_*, not the parsed text");
  const want = parseScenario(fs.readFileSync(path.join(SOURCE, "scenarios/case3.ws"), "utf8"));
  const close = (a, b, what) => {
    assert.equal(a.length, b.length, `${what}: length`);
    a.forEach((x, i) => (Array.isArray(x) ? close(x, b[i], `${what}[${i}]`)
      : assert.ok(Math.abs(x - b[i]) <= 1e-12 * Math.max(1, Math.abs(b[i])), `${what}[${i}]: ${x} against ${b[i]}`)));
  };
  close(got.scenario.workspace, want.workspace, "workspace");
  assert.ok(want.obstacles.length > 0);
  close(got.scenario.obstacles, want.obstacles, "obstacles");
  close(got.scenario.robots, want.robots, "robots");
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("a 2-D map: cycles forward, back and to the end match wenn replay", async () => {
  const page = await openPage(`?file=${served("map.h5")}&cycle=0`);
  await waitDrawn(page, "pane-a", 0);
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  assert.equal(C, Number(wenn("replay", files.map, "--cycle", "0").match(/(\d+) wavefronts/)[1]));
  for (const K of [0, 1, 7, Math.floor(C / 2), C, Math.floor(C / 3), 2]) {
    await slide(page, "#cycle", K);
    await waitDrawn(page, "pane-a", K);
    await checkCycle(page, "pane-a", files.map, K);
  }
  // Step forward and back with the buttons.
  await page.click("#step-forward");
  await waitDrawn(page, "pane-a", 3);
  await checkCycle(page, "pane-a", files.map, 3);
  await page.click("#step-back");
  await page.click("#step-back");
  await waitDrawn(page, "pane-a", 1);
  await checkCycle(page, "pane-a", files.map, 1);
  await slide(page, "#cycle", 60);
  await waitDrawn(page, "pane-a", 60);
  await page.screenshot({ path: path.join(OUT, "map-cycle-60.png") });
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("a served file is read as it downloads, and by range requests alone as well", async () => {
  // The server makes the page cross-origin isolated, so the worker reads the download
  // as it arrives (open.js, h5worker.js streamedFile); with ?download=0 nothing is
  // downloaded and every read is a range request. Case 3, and as LZ4 (the page's own
  // reader, h5chunks.js, reading through the same file).
  const [lz4Server, lz4Url] = await startServer(files.lz4case3);
  servers.push(lz4Server);
  for (const [url, run, query] of [[base, files.case3, ""], [base, files.case3, "&download=0"],
    [lz4Url, files.lz4case3, ""], [lz4Url, files.lz4case3, "&download=0"]]) {
    const page = await browser.newPage();
    page.errors = [];
    page.on("pageerror", (e) => page.errors.push(e.message));
    await page.goto(`${url.split("?")[0]}?file=${served(path.basename(run))}&cycle=0${query}`);
    await waitDrawn(page, "pane-a", 0);
    assert.equal(await page.evaluate(() => self.crossOriginIsolated), true);
    const C = Number(await page.$eval("#cycle", (e) => e.max));
    for (const K of [Math.floor(C / 2), C]) {
      await slide(page, "#cycle", K);
      await waitDrawn(page, "pane-a", K);
      await checkCycle(page, "pane-a", run, K);
    }
    const stats = await page.evaluate(() => window.wennReplay.stats());
    if (query) {
      assert.ok(stats.requests > 0, JSON.stringify(stats));
      assert.ok(stats.bytes <= fs.statSync(run).size + (4 << 20), JSON.stringify(stats));
    }
    assert.deepEqual(page.errors, []);
    await page.close();
  }
  // The server's ranges: one range's bytes (206), one past the end refused (416).
  const file = `${base.split("/index.html")[0]}${served("case3.h5")}`;
  const bytes = fs.readFileSync(files.case3);
  const part = await fetch(file, { headers: { Range: "bytes=1000-1999" } });
  assert.equal(part.status, 206);
  assert.equal(part.headers.get("content-range"), `bytes 1000-1999/${bytes.length}`);
  assert.deepEqual(Buffer.from(await part.arrayBuffer()), bytes.subarray(1000, 2000));
  const past = await fetch(file, { headers: { Range: `bytes=${bytes.length}-` } });
  assert.equal(past.status, 416);
  await past.arrayBuffer();
});

test("play runs the wave to the equilibrium and stops", async () => {
  const page = await openPage(`?file=${served("map.h5")}&cycle=0`);
  await waitDrawn(page, "pane-a", 0);
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  await page.select("#speed", "2000");
  await page.click("#play");
  await page.waitForFunction(() => document.getElementById("play").textContent === "Play" &&
    document.querySelector("#pane-a .field-canvas").dataset.cycle === document.getElementById("cycle").max, { timeout: 60000 });
  await waitDrawn(page, "pane-a", C);
  await checkCycle(page, "pane-a", files.map, C);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("hover names the neuron: coordinates, activation, adapted slot, cycle it turned active", async () => {
  const page = await openPage(`?file=${served("map.h5")}&cycle=40`);
  await waitDrawn(page, "pane-a", 40);
  const want = await reference("state", WENN, files.map, "map", 40, 0, 1, 0, "[]", WORK);
  const box = await (await page.$("#pane-a .field-canvas")).boundingBox();
  const W = want.W, H = want.H;
  // One active neuron, one at rest and one obstacle.
  const picks = ["a", "r", "o"].map((c) => want.classes.indexOf(c));
  for (const p of picks) {
    const x = p % W, y = Math.floor(p / W);
    await page.mouse.move(box.x + ((x + 0.5) * box.width) / W, box.y + ((y + 0.5) * box.height) / H);
    await page.waitForFunction((n) => document.querySelector("#pane-a .hover").dataset.neuron === n, { timeout: 20000 }, `${x},${y}`);
    const hovered = await page.$eval("#pane-a .hover", (e) => ({ ...e.dataset, text: e.textContent }));
    const n = await reference("neuron", want.export, "map", `${x},${y}`);
    assert.equal(Number(hovered.activation), n.activation, hovered.text);
    assert.equal(Number(hovered.slot), n.slot, hovered.text);
    // SAPF: a neuron of wavefront k holds activation k + 1.
    assert.equal(Number(hovered.wave), n.activation > 0 ? n.activation - 1 : -1, hovered.text);
    assert.ok(hovered.text.startsWith(`(${x}, ${y}): activation ${n.activation}`), hovered.text);
  }
  await page.close();
});

test("case 3's C-space: theta slices and other axes match wenn replay", async () => {
  const page = await openPage(`?file=${served("case3.h5")}&cycle=25`);
  await waitDrawn(page, "pane-a", 25);
  await checkCycle(page, "pane-a", files.case3, 25);
  for (const theta of [0, 5, 17]) {
    await slide(page, "#pane-a .slice-2", theta);
    await page.waitForFunction((t) => {
      const c = document.querySelector("#pane-a .field-canvas");
      return c.dataset.cycle === "25" && JSON.parse(c.dataset.slice)[2] === t;
    }, { timeout: 20000 }, theta);
    await checkCycle(page, "pane-a", files.case3, 25);
  }
  await page.screenshot({ path: path.join(OUT, "case3-theta-17-cycle-25.png") });
  // x across, theta up, at y = 30.
  await page.select("#pane-a .axis-v", "2");
  await page.waitForSelector("#pane-a .slice-1");
  await slide(page, "#pane-a .slice-1", 30);
  await page.waitForFunction(() => {
    const c = document.querySelector("#pane-a .field-canvas");
    return c.dataset.v === "2" && JSON.parse(c.dataset.slice)[1] === 30 && c.dataset.cycle === "25";
  }, { timeout: 20000 });
  await checkCycle(page, "pane-a", files.case3, 25);
  for (const K of [71, 3]) {
    await slide(page, "#cycle", K);
    await waitDrawn(page, "pane-a", K);
    await checkCycle(page, "pane-a", files.case3, K);
  }
  await page.screenshot({ path: path.join(OUT, "case3-x-theta-y-30.png") });
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("two files side by side on one cycle slider", async () => {
  const page = await openPage(`?file=${served("map.h5")}&file=${served("case3.h5")}&cycle=0`);
  await waitDrawn(page, "pane-a", 0);
  await waitDrawn(page, "pane-b", 0);
  const Cmap = Number(wenn("replay", files.map, "--cycle", "0").match(/(\d+) wavefronts/)[1]);
  const C3 = Number(wenn("replay", files.case3, "--cycle", "0").match(/(\d+) wavefronts/)[1]);
  assert.equal(Number(await page.$eval("#cycle", (e) => e.max)), Math.max(Cmap, C3));
  for (const K of [30, Math.max(Cmap, C3)]) {
    await slide(page, "#cycle", K);
    await waitDrawn(page, "pane-a", Math.min(K, Cmap));
    await waitDrawn(page, "pane-b", Math.min(K, C3));
    await checkCycle(page, "pane-a", files.map, Math.min(K, Cmap));
    await checkCycle(page, "pane-b", files.case3, Math.min(K, C3));
  }
  await slide(page, "#cycle", 30);
  await waitDrawn(page, "pane-a", 30);
  await waitDrawn(page, "pane-b", 30);
  await page.screenshot({ path: path.join(OUT, "side-by-side-cycle-30.png") });
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("the file picker and drag and drop open files; the schedule's poses match /schedule", async () => {
  const page = await openPage("");
  const input = await page.$("#open-a");
  await input.uploadFile(files.two);
  await waitDrawn(page, "pane-a", 0);
  // The coordination field, then robot_1's, through the field menu.
  assert.equal(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.field), "coordination");
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  await slide(page, "#cycle", C);
  await waitDrawn(page, "pane-a", C);
  await checkCycle(page, "pane-a", files.two, C);
  const sched0 = await reference("schedule", files.two, 0);
  assert.equal(Number(await page.$eval("#step", (e) => e.max)), sched0.steps - 1);
  // The default axes: cells of several samples where the robots cannot meet.
  assert.ok(sched0.coordination.coordination.stretched, "the fixture's coordination axes have stretches");
  await checkScheduleCells(page, "pane-a", files.two, "coordination",
    [0, Math.floor(sched0.steps / 3), Math.floor(sched0.steps / 2), sched0.steps - 1]);
  await page.screenshot({ path: path.join(OUT, "two-robots-coordination.png") });

  // The second file by drag and drop onto the page: the robots' poses on robot_1's field.
  await page.evaluate(async (url) => {
    const blob = await (await fetch(url)).blob();
    const dt = new DataTransfer();
    dt.items.add(new File([blob], "shift.h5"));
    document.getElementById("panes").dispatchEvent(new DragEvent("drop", { dataTransfer: dt, bubbles: true }));
  }, "data:application/octet-stream;base64," + fs.readFileSync(files.shift).toString("base64"));
  await page.waitForFunction(() => document.querySelector("#pane-a .title").textContent === "shift.h5" &&
    document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 });
  assert.equal(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.field), "robot_1");
  const K = Number(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.cycle));
  await checkCycle(page, "pane-a", files.shift, K);
  const reversals = await page.$eval("#pane-a .overlay", (o) => Number(o.dataset.reversals));
  const dirs = JSON.parse(execFileSync(PYTHON, ["-c",
    "import h5py,sys,json; print(json.dumps(h5py.File(sys.argv[1])['paths/robot_1/carlike'][:,3].tolist()))", files.shift],
  { encoding: "utf8" }));
  const cusps = dirs.slice(1).filter((d, i) => d !== dirs[i]).length;
  assert.ok(cusps >= 1, "the fixture's car path has reversals");
  assert.equal(reversals, cusps, "reversals marked");
  await page.screenshot({ path: path.join(OUT, "shift-carlike-reversals.png") });

  // Back to the two robots, on robot_1's field: every robot's pose at each step.
  await (await page.$("#open-b")).uploadFile(files.two);
  await waitDrawn(page, "pane-b", Math.min(Number(await page.$eval("#cycle", (e) => e.value)), C));
  await page.select("#pane-b .field", "robot_1");
  await page.waitForFunction(() => document.querySelector("#pane-b .field-canvas").dataset.field === "robot_1" &&
    document.querySelector("#pane-b").dataset.status === "drawn", { timeout: 20000 });
  for (const t of [0, Math.floor(sched0.steps / 3), sched0.steps - 1]) {
    await slide(page, "#step", t);
    await page.waitForFunction((t) => document.querySelector("#pane-b .overlay").dataset.step === String(t), { timeout: 20000 }, t);
    const poses = JSON.parse(await page.$eval("#pane-b .overlay", (o) => o.dataset.poses));
    const want = await reference("schedule", files.two, t);
    assert.equal(poses.length, want.robots.length);
    const g = want.fields.robot_1;
    for (let r = 0; r < want.robots.length; ++r) {
      assert.equal(poses[r].robot, want.robots[r]);
      assert.deepEqual([poses[r].x, poses[r].y, poses[r].theta], want.poses[r], `step ${t}, ${want.robots[r]}`);
      const alpha = await poseDrawn(page, "pane-b", g, want.poses[r][0], want.poses[r][1]);
      assert.equal(alpha, 255, `step ${t}: ${want.robots[r]} drawn at its pose`);
    }
  }
  await page.screenshot({ path: path.join(OUT, "shift-and-two-robots.png") });
  assert.deepEqual(page.errors, []);
  await page.close();
});

// Where the overlay holds a pose: alpha at its cell on the field, from the file's geometry.
async function poseDrawn(page, pane, g, x, y) {
  const size = await page.$eval(`#${pane} .overlay`, (o) => ({ w: o.clientWidth, h: o.clientHeight }));
  const cx = (x - g.first_centre[0]) / g.cell_size[0] + 0.5;
  const cy = (y - g.first_centre[1]) / g.cell_size[1] + 0.5;
  const px = (cx * size.w) / g.dims[0], py = ((g.dims[1] - cy) * size.h) / g.dims[1];
  return page.evaluate((pane, px, py) => {
    const o = document.querySelector(`#${pane} .overlay`);
    return o.getContext("2d").getImageData(Math.floor(px * devicePixelRatio), Math.floor(py * devicePixelRatio), 1, 1).data[3];
  }, pane, px, py);
}

test("two groups of robots: each group's field, its schedule in its cells, every robot's pose", async () => {
  const page = await openPage("");
  await (await page.$("#open-a")).uploadFile(files.pairs);
  await waitDrawn(page, "pane-a", 0);
  const first = await reference("schedule", files.pairs, 0);
  assert.deepEqual(first.groups, [["robot_1", "robot_2"], ["robot_3", "robot_4"]]);
  assert.deepEqual(Object.keys(first.coordination).sort(), ["coordination_1", "coordination_2"]);
  const names = await page.$$eval("#pane-a .field option", (os) => os.map((o) => o.value));
  assert.ok(names.includes("coordination_1") && names.includes("coordination_2"), names.join(", "));
  for (const name of ["coordination_1", "coordination_2"]) {
    assert.ok(first.coordination[name].stretched, `${name}'s axes have stretches`);
    await page.select("#pane-a .field", name);
    await page.waitForFunction((name) => document.querySelector("#pane-a .field-canvas").dataset.field === name &&
      document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 }, name);
    assert.equal(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.flip), "1");
    const K = Number(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.cycle));
    await checkCycle(page, "pane-a", files.pairs, K);
    await checkScheduleCells(page, "pane-a", files.pairs, name, [0, Math.floor(first.steps / 2), first.steps - 1]);
    const legend = await page.$eval("#pane-a .legend-plans", (e) => e.textContent);
    const g = name === "coordination_1" ? 1 : 2;
    assert.match(legend, new RegExp(`group ${g} of 2: ${first.coordination[name].robots.join(", ")}`), legend);
    await page.screenshot({ path: path.join(OUT, `two-pairs-${name}.png`) });
  }
  await page.select("#pane-a .field", "robot_3");
  await page.waitForFunction(() => document.querySelector("#pane-a .field-canvas").dataset.field === "robot_3" &&
    document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 });
  const t = Math.floor(first.steps / 2);
  await slide(page, "#step", t);
  await page.waitForFunction((t) => document.querySelector("#pane-a .overlay").dataset.step === String(t), { timeout: 20000 }, t);
  const poses = JSON.parse(await page.$eval("#pane-a .overlay", (o) => o.dataset.poses));
  const want = await reference("schedule", files.pairs, t);
  assert.deepEqual(poses.map((p) => p.robot), want.robots);
  for (let r = 0; r < want.robots.length; ++r) {
    assert.deepEqual([poses[r].x, poses[r].y, poses[r].theta], want.poses[r], `step ${t}, ${want.robots[r]}`);
    assert.equal(await poseDrawn(page, "pane-a", want.fields.robot_3, want.poses[r][0], want.poses[r][1]), 255,
      `step ${t}: ${want.robots[r]} drawn at its pose`);
  }
  await page.screenshot({ path: path.join(OUT, "two-pairs-robot_3.png") });
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("case 8: the 3-D coordination field by slices, three robots' poses against /schedule", async () => {
  const page = await openPage("");
  await (await page.$("#open-a")).uploadFile(files.case8);
  await waitDrawn(page, "pane-a", 0);
  assert.equal(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.field), "coordination");
  // Its default axes: 69 x 64 x 63 cells, 69 cycles (fine, one cell a sample, it was
  // 190 x 217 x 219).
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  const dims = JSON.parse(execFileSync(PYTHON, ["-c",
    "import h5py,sys,json; print(json.dumps(h5py.File(sys.argv[1])['fields/coordination'].attrs['dims'].tolist()))", files.case8],
  { encoding: "utf8" }));
  const K = Math.floor(C / 2), layer = Math.floor(dims[2] / 2);
  await slide(page, "#cycle", K);
  await waitDrawn(page, "pane-a", K);
  await checkCycle(page, "pane-a", files.case8, K);
  await slide(page, "#pane-a .slice-2", layer);
  await page.waitForFunction((K, layer) => {
    const c = document.querySelector("#pane-a .field-canvas");
    return c.dataset.cycle === String(K) && JSON.parse(c.dataset.slice)[2] === layer;
  }, { timeout: 60000 }, K, layer);
  await checkCycle(page, "pane-a", files.case8, K);
  const first = await reference("schedule", files.case8, 0);
  assert.equal(first.robots.length, 3);
  assert.ok(first.coordination.coordination.stretched, "case 8's coordination axes have stretches");
  await checkScheduleCells(page, "pane-a", files.case8, "coordination", [0, Math.floor(first.steps / 2), first.steps - 1]);
  await page.screenshot({ path: path.join(OUT, "case8-coordination.png") });
  await page.select("#pane-a .field", "robot_2");
  await page.waitForFunction(() => document.querySelector("#pane-a .field-canvas").dataset.field === "robot_2" &&
    document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 });
  const K2 = Number(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.cycle));
  await checkCycle(page, "pane-a", files.case8, K2);
  for (const t of [0, 70, first.steps - 1]) {
    await slide(page, "#step", t);
    await page.waitForFunction((t) => document.querySelector("#pane-a .overlay").dataset.step === String(t), { timeout: 20000 }, t);
    const poses = JSON.parse(await page.$eval("#pane-a .overlay", (o) => o.dataset.poses));
    const want = await reference("schedule", files.case8, t);
    assert.deepEqual(poses.map((p) => p.robot), want.robots);
    for (let r = 0; r < 3; ++r) {
      assert.deepEqual([poses[r].x, poses[r].y, poses[r].theta], want.poses[r], `step ${t}, ${want.robots[r]}`);
      assert.equal(await poseDrawn(page, "pane-a", want.fields.robot_2, want.poses[r][0], want.poses[r][1]), 255,
        `step ${t}: ${want.robots[r]} drawn at its pose`);
    }
    await page.screenshot({ path: path.join(OUT, `case8-robot_2-step-${t}.png`) });
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("files of older versions open: version 1, and 2 with a deflated occupancy", async () => {
  const page = await openPage("");
  for (const name of ["format_v1_simulate.h5", "format_v1_plan_3d.h5", "format_v2_deflated_occupancy.h5"]) {
    const file = path.join(SOURCE, "tests/runfile/fixtures", name);
    await (await page.$("#open-a")).uploadFile(file);
    await page.waitForFunction((name) => document.querySelector("#pane-a .title")?.textContent === name &&
      document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 }, name);
    const C = Number(await page.$eval("#cycle", (e) => e.max));
    for (const K of [Math.floor(C / 2), C]) {
      await slide(page, "#cycle", K);
      await waitDrawn(page, "pane-a", K);
      await checkCycle(page, "pane-a", file, K);
    }
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("a file that is not a run file gets one clear line", async () => {
  const page = await openPage("");
  for (const [file, line] of [
    [files.text, "notes.h5: not an HDF5 file (or unreadable)"],
    [files.foreign, "foreign.h5: not a wenn run file (root attribute 'format' is not 'wenn run file')"],
    [files.future, "future.h5: unsupported format_version 4 (this page reads 1, 2 and 3)"],
  ]) {
    await (await page.$("#open-a")).uploadFile(file);
    await page.waitForFunction(() => document.querySelector("#pane-a") && document.querySelector("#pane-a").dataset.status === "error",
      { timeout: 20000 });
    assert.equal(await page.$eval("#message", (e) => e.textContent), line);
    assert.equal(await page.$eval("#pane-a .pane-message", (e) => e.textContent), line);
    await page.screenshot({ path: path.join(OUT, `refused-${path.basename(file)}.png`) });
    await page.evaluate(() => { document.querySelector("#pane-a").dataset.status = "checked"; });
  }
  // And the command line refuses it before serving, on one line, exit 2.
  let failure;
  try {
    execFileSync(PYTHON, [path.join(SOURCE, "tools/viewer/wenn_view.py"), "serve", files.foreign], { encoding: "utf8", stdio: "pipe" });
  } catch (e) {
    failure = e;
  }
  assert.ok(failure, "serve accepted a foreign file");
  assert.equal(failure.status, 2);
  assert.equal(failure.stderr, `wenn_view: ${files.foreign}: not a wenn run file (root attribute 'format' is not 'wenn run file')\n`);
  assert.equal(failure.stdout, "");
  assert.deepEqual(page.errors, []);
  await page.close();
});

// On a coordination field drawn with axes 0 and 1 across and up: at each schedule step,
// the point the overlay draws against /schedule_samples and the cells
// /paths/<robot>/coordination_cells puts those samples in (replay_page_reference.py),
// the dot at that cell, and the hover over the cell naming its samples. Returns the
// reference at the last step.
async function checkScheduleCells(page, pane, file, name, steps) {
  let want;
  for (const t of steps) {
    await slide(page, "#step", t);
    await page.waitForFunction((pane, t) => document.querySelector(`#${pane} .overlay`).dataset.step === String(t),
      { timeout: 20000 }, pane, t);
    const poses = JSON.parse(await page.$eval(`#${pane} .overlay`, (o) => o.dataset.poses));
    want = await reference("schedule", file, t);
    const on = want.coordination[name];
    assert.equal(poses.length, 1, `step ${t}: one point on ${name}`);
    assert.deepEqual(poses[0].robots, on.robots, `step ${t}: ${name}'s robots`);
    assert.deepEqual(poses[0].samples, on.samples, `step ${t}: the schedule's samples on ${name}`);
    assert.deepEqual(poses[0].cells, on.cells, `step ${t}: the cells holding them`);
    const g = want.fields[name];
    assert.equal(await poseDrawn(page, pane, g, on.cells[0], on.cells[1]), 255, `step ${t}: the dot at its cell`);
    const fixed = JSON.parse(await page.$eval(`#${pane} .field-canvas`, (c) => c.dataset.slice));
    const neuron = on.cells.slice(0, 2).concat(fixed.slice(2)).join(",");
    const hovered = await hoverNeuron(page, pane, on.cells[0], g.dims[1] - 1 - on.cells[1], g.dims[0], g.dims[1], neuron);
    const spans = JSON.parse(hovered.samples);
    assert.deepEqual(spans.slice(0, 2), on.spans.slice(0, 2), `step ${t}: the hovered cell's samples`);
  }
  return want;
}

// The pointer over pixel (x, y) of a pane's canvas of W x H pixels; the hover line once
// it names the neuron (that pixel's unless given).
async function hoverNeuron(page, pane, x, y, W, H, neuron = `${x},${y}`) {
  const box = await (await page.$(`#${pane} .field-canvas`)).boundingBox();
  await page.mouse.move(box.x + ((x + 0.5) * box.width) / W, box.y + ((y + 0.5) * box.height) / H);
  await page.waitForFunction((pane, n) => document.querySelector(`#${pane} .hover`).dataset.neuron === n,
    { timeout: 20000 }, pane, neuron);
  return page.$eval(`#${pane} .hover`, (e) => ({ ...e.dataset, text: e.textContent }));
}

test("a jump over unread wavefronts, while the rest of the log is read in the background and after, matches wenn replay", async () => {
  // The log read 300 entries a piece (?piece=300), so that the background read is still
  // going when the slider jumps; whichever comes first, every drawn cycle must match.
  const page = await openPage(`?file=${served("map.h5")}&cycle=0&piece=300`);
  await waitDrawn(page, "pane-a", 0);
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  await slide(page, "#cycle", C);
  await waitDrawn(page, "pane-a", C);
  await checkCycle(page, "pane-a", files.map, C);
  await slide(page, "#cycle", 0);
  await waitDrawn(page, "pane-a", 0);
  await checkCycle(page, "pane-a", files.map, 0);
  await page.waitForFunction(() => document.getElementById("pane-a").dataset.log === "read", { timeout: 60000 });
  for (const K of [C, 0, Math.floor(C / 2), 1, C - 1]) {
    await slide(page, "#cycle", K);
    await waitDrawn(page, "pane-a", K);
    await checkCycle(page, "pane-a", files.map, K);
  }
  // Hover knows when a neuron turns active from the log read in the background.
  await slide(page, "#cycle", 20);
  await waitDrawn(page, "pane-a", 20);
  const want = await reference("state", WENN, files.map, "map", C, 0, 1, 0, "[]", WORK);
  const p = want.classes.indexOf("f"); // a neuron of the last wavefront: at rest at cycle 20
  const hovered = await hoverNeuron(page, "pane-a", p % want.W, Math.floor(p / want.W), want.W, want.H);
  assert.match(hovered.text, new RegExp(`at rest at cycle 20; turns active in cycle ${C}$`));
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("LZ4 run files open (the page's own decoder): a map and case 3's C-space match wenn replay", async () => {
  const page = await openPage("");
  await (await page.$("#open-a")).uploadFile(files.lz4);
  await page.waitForFunction(() => document.querySelector("#pane-a .title")?.textContent === "lz4.h5" &&
    document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 });
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  assert.equal(C, Number(wenn("replay", files.lz4, "--cycle", "0").match(/(\d+) wavefronts/)[1]));
  for (const K of [C, 1, Math.floor(C / 2), 0, 7]) {
    await slide(page, "#cycle", K);
    await waitDrawn(page, "pane-a", K);
    await checkCycle(page, "pane-a", files.lz4, K);
  }
  await page.screenshot({ path: path.join(OUT, "lz4-map.png") });
  await (await page.$("#open-a")).uploadFile(files.lz4case3);
  await page.waitForFunction(() => document.querySelector("#pane-a .title")?.textContent === "lz4case3.h5" &&
    document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 });
  await slide(page, "#cycle", 25);
  await waitDrawn(page, "pane-a", 25);
  await checkCycle(page, "pane-a", files.lz4case3, 25);
  await slide(page, "#pane-a .slice-2", 5);
  await page.waitForFunction(() => JSON.parse(document.querySelector("#pane-a .field-canvas").dataset.slice)[2] === 5 &&
    document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 });
  await checkCycle(page, "pane-a", files.lz4case3, 25);
  // x across, theta up, at y = 30: the occupancy's hyperslab across its last axis.
  await page.select("#pane-a .axis-v", "2");
  await page.waitForSelector("#pane-a .slice-1");
  await slide(page, "#pane-a .slice-1", 30);
  await page.waitForFunction(() => {
    const c = document.querySelector("#pane-a .field-canvas");
    return c.dataset.v === "2" && JSON.parse(c.dataset.slice)[1] === 30 && c.dataset.cycle === "25" &&
      document.querySelector("#pane-a").dataset.status === "drawn";
  }, { timeout: 20000 });
  await checkCycle(page, "pane-a", files.lz4case3, 25);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("the page's LZ4 reader agrees with h5py on datasets of several chunks, and refuses damaged blocks", async () => {
  const { locateChunks, readBytes, lz4Block, ChunkError } = await import(path.join(WEB, "h5chunks.js"));
  const bytes = new Uint8Array(fs.readFileSync(files.lz4big));
  const read = (at, n) => bytes.subarray(at, at + n);
  const cases = [["fields/map/wavefronts/neurons", [[]], "[...]"], ["fields/map/wavefronts/neurons", [[500000, 600001]], "[500000:600001]"],
    ["fields/map/wavefronts/offsets", [[]], "[...]"], ["fields/map/occupancy", [[], []], "[...]"],
    ["fields/map/occupancy", [[300, 900], [5, 1000]], "[300:900, 5:1000]"], ["fields/map/occupancy", [[549, 551], [0, 1]], "[549:551, 0:1]"]];
  const dumps = JSON.parse(execFileSync(PYTHON, ["-c", `
import h5py, sys, json, base64
out = []
with h5py.File(sys.argv[1], "r") as f:
    for path, index in json.loads(sys.argv[2]):
        ds = f[path]
        assert "32004" in ds._filters, path
        out.append({"chunks": ds.id.get_num_chunks(), "data": base64.b64encode(eval("ds" + index).tobytes()).decode()})
print(json.dumps(out))`, files.lz4big, JSON.stringify(cases.map(([p, , i]) => [p, i]))], { encoding: "utf8", maxBuffer: 1 << 26 }));
  for (let c = 0; c < cases.length; ++c) {
    const [p, ranges, index] = cases[c];
    const info = locateChunks(read, bytes.length, p);
    assert.equal(info.chunks.size, dumps[c].chunks, `${p}: chunks found`);
    const got = Buffer.from(readBytes(info, ranges));
    assert.ok(got.equals(Buffer.from(dumps[c].data, "base64")), `${p}${index}: bytes differ from h5py's`);
  }
  assert.ok(dumps[0].chunks > 1 && dumps[3].chunks > 1, "the fixture spans several chunks");
  // Blocks that would read or write past an end, or copy from before the start.
  const out = new Uint8Array(64);
  for (const [block, why] of [[[0x50, 1, 2], /literals past its compressed bytes/], [[0x0f, 0xff, 0xff], /match offset before its start/],
    [[0x10, 7, 0x01], /ends inside a match offset/], [[0x1f, 7, 1, 0, 255], /ends inside a match length/],
    [[0x10, 7, 1, 0], /ends before its last sequence/], [[0x1f, 7, 1, 0, 200, 0x00], /match past its size/]]) {
    assert.throws(() => lz4Block(new Uint8Array(block), 0, block.length, out, 0, out.length), (e) => e instanceof ChunkError && why.test(e.message),
      `block [${block}]`);
  }
  // And well-formed ones: "ab", a 10-byte match at offset 2, 5 literals; "abc", a 40-byte
  // match at offset 3 (a run copied by doubling), 5 literals.
  for (const [block, text] of [[[0x26, 97, 98, 2, 0, 0x50, 99, 100, 101, 102, 103], "ababababababcdefg"],
    [[0x3f, 97, 98, 99, 3, 0, 21, 0x50, 118, 119, 120, 121, 122], `${"abc".repeat(15).slice(0, 43)}vwxyz`]]) {
    const dst = new Uint8Array(text.length);
    lz4Block(new Uint8Array(block), 0, block.length, dst, 0, dst.length);
    assert.equal(Buffer.from(dst).toString(), text);
  }
});

test("a damaged LZ4 chunk gets one clear line, as wenn refuses it", async () => {
  let failure;
  try {
    execFileSync(WENN, ["replay", files.lz4bad, "--cycle", "3"], { encoding: "utf8", stdio: "pipe" });
  } catch (e) {
    failure = e;
  }
  assert.ok(failure && failure.status === 2, "wenn replay reads the damaged file");
  assert.match(failure.stderr, /damaged LZ4 data/);
  const page = await openPage("");
  await (await page.$("#open-a")).uploadFile(files.lz4bad);
  await page.waitForFunction(() => document.querySelector("#pane-a")?.dataset.status === "error", { timeout: 20000 });
  const line = await page.$eval("#message", (e) => e.textContent);
  assert.match(line, /^lz4bad\.h5: damaged run file \(\/fields\/map\/occupancy: the chunk at 0x[0-9a-f]+: an LZ4 block that has a match offset before its start \(block 0 of the chunk\)\)$/);
  assert.equal(await page.$eval("#pane-a .pane-message", (e) => e.textContent), line);
  await page.screenshot({ path: path.join(OUT, "refused-lz4bad.h5.png") });
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("format version 2: adapted slots stored as int8 (-1 none) read as version 3's", async () => {
  const { adaptedSlot } = await import(path.join(WEB, "runformat.js"));
  for (const version of [1, 2]) {
    assert.deepEqual([-1, 0, 3, 7, 125].map((v) => adaptedSlot(v, version)), [-1, 0, 3, 7, 125]);
  }
  assert.deepEqual([0, 1, 4, 8, 255, 256, 65535].map((v) => adaptedSlot(v, 3)), [-1, 0, 3, 7, 254, 255, 65534]);
  const page = await openPage("");
  await (await page.$("#open-a")).uploadFile(files.v2);
  await page.waitForFunction(() => document.querySelector("#pane-a .title")?.textContent === "v2.h5" &&
    document.querySelector("#pane-a").dataset.status === "drawn", { timeout: 20000 });
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  await slide(page, "#cycle", C);
  await waitDrawn(page, "pane-a", C);
  await checkCycle(page, "pane-a", files.v2, C);
  const want = await reference("state", WENN, files.map, "map", C, 0, 1, 0, "[]", WORK);
  // Active neurons with each slot, one never active and one obstacle: against the
  // version 3 file the version 2 one was made from.
  const picks = [];
  for (let p = 0, seen = new Set(); p < want.classes.length && seen.size < 4; p += 37) {
    if (want.classes[p] !== "a") continue;
    const n = await reference("neuron", files.map, "map", `${p % want.W},${Math.floor(p / want.W)}`);
    if (n.slot >= 0 && !seen.has(n.slot)) {
      seen.add(n.slot);
      picks.push(p);
    }
  }
  assert.ok(picks.length >= 2, "the map's active neurons take several slots");
  picks.push(want.classes.indexOf("o"), want.classes.indexOf("r"));
  for (const p of picks.filter((q) => q >= 0)) {
    const x = p % want.W, y = Math.floor(p / want.W);
    const hovered = await hoverNeuron(page, "pane-a", x, y, want.W, want.H);
    const n = await reference("neuron", files.map, "map", `${x},${y}`);
    assert.equal(Number(hovered.slot), n.slot, hovered.text);
    assert.equal(Number(hovered.activation), n.activation, hovered.text);
    if (n.slot >= 0) assert.match(hovered.text, new RegExp(`adapted slot ${n.slot} → \\(`));
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

test("a slice larger than the canvas is drawn a pixel per block of neurons, each its block's first", async () => {
  // The canvas at most 40 pixels a side (?canvas=40): the 128 x 96 map in blocks of 4.
  const page = await openPage(`?file=${served("map.h5")}&cycle=0&canvas=40`);
  await waitDrawn(page, "pane-a", 0);
  assert.equal(await page.$eval("#pane-a .field-canvas", (c) => c.dataset.block), "4");
  const C = Number(await page.$eval("#cycle", (e) => e.max));
  for (const K of [C, 9, Math.floor(C / 2), 0]) {
    await slide(page, "#cycle", K);
    await waitDrawn(page, "pane-a", K);
    const want = await checkCycle(page, "pane-a", files.map, K);
    assert.equal(want.W, 32);
  }
  await slide(page, "#cycle", C);
  await waitDrawn(page, "pane-a", C);
  // Pixel (5, 7) shows neuron (20, 28), the first of its block.
  const hovered = await hoverNeuron(page, "pane-a", 5, 7, 32, 24, "20,28");
  assert.equal(hovered.text.slice(0, hovered.text.indexOf(":")), "(20, 28)");
  const n = await reference("neuron", files.map, "map", "20,28");
  assert.equal(Number(hovered.activation), n.activation, hovered.text);
  await page.close();
  // Case 3's C-space, its y axis upwards, in blocks; then x across and theta up.
  const p3 = await openPage(`?file=${served("case3.h5")}&cycle=25&canvas=30`);
  await waitDrawn(p3, "pane-a", 25);
  assert.ok(Number(await p3.$eval("#pane-a .field-canvas", (c) => c.dataset.block)) > 1);
  await checkCycle(p3, "pane-a", files.case3, 25);
  await p3.select("#pane-a .axis-v", "2");
  await p3.waitForSelector("#pane-a .slice-1");
  await slide(p3, "#pane-a .slice-1", 30);
  await p3.waitForFunction(() => {
    const c = document.querySelector("#pane-a .field-canvas");
    return c.dataset.v === "2" && JSON.parse(c.dataset.slice)[1] === 30 && c.dataset.cycle === "25";
  }, { timeout: 20000 });
  await checkCycle(p3, "pane-a", files.case3, 25);
  assert.deepEqual(p3.errors, []);
  await p3.close();
  // And an LZ4 file's occupancy, whose every s-th neuron the page picks itself.
  const p4 = await openPage("?canvas=40");
  await (await p4.$("#open-a")).uploadFile(files.lz4);
  await p4.waitForFunction(() => document.querySelector("#pane-a")?.dataset.status === "drawn", { timeout: 20000 });
  assert.equal(await p4.$eval("#pane-a .field-canvas", (c) => c.dataset.block), "4");
  await slide(p4, "#cycle", 50);
  await waitDrawn(p4, "pane-a", 50);
  await checkCycle(p4, "pane-a", files.lz4, 50);
  assert.deepEqual(p4.errors, []);
  await p4.close();
});
