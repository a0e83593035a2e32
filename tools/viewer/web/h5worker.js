// The page's HDF5 reader: h5wasm in a module worker, each run file a file of Emscripten's
// MEMFS that libhdf5 reads only the hyperslabs of that the page asks for. A file the
// server serves is downloaded in one request (about 60-100 MB/s here, where range
// requests managed 20-25 MB/s) into memory shared with this worker, which reads it as
// it arrives and asks for what lies far ahead of the download by range requests
// (streamedFile); a page that is not cross-origin isolated cannot share memory, and
// hands over the whole file as one ArrayBuffer, which MEMFS keeps as it is (no copy).
// A picked or dropped File stays on disk: its 4 MiB chunks are read when
// libhdf5 first reads from them (FileReaderSync; a worker may), so opening reads the
// metadata, and a hyperslab the chunks it lies in. A File over 4 GiB, too large for
// one typed array, is mounted through WORKERFS instead (about 40 ms a read here).
//
// Datasets compressed by wenn --compress lz4 are read by h5chunks.js from the same bytes,
// since h5wasm carries no LZ4 filter: h5wasm still reads their metadata, the page's own
// reader finds and decodes their chunks.
import h5wasm from "./node_modules/h5wasm/dist/esm/hdf5_hl.js";
import { ChunkError, locateChunks, readBytes } from "./h5chunks.js";

const FORMAT_VERSIONS = [1, 2, 3];
const open = new Map(); // key -> {file, release, access}
let ready = null;

class RunFileError extends Error {}

function num(v) {
  if (typeof v === "bigint") return Number(v);
  if (ArrayBuffer.isView(v) && v.length === 1) return num(v[0]);
  if (Array.isArray(v) && v.length === 1) return num(v[0]);
  return v;
}

function vec(v) {
  if (v === null || v === undefined) return null;
  if (typeof v === "number" || typeof v === "bigint") return [Number(v)];
  return Array.from(v, Number);
}

function attr(obj, name) {
  const a = obj.attrs[name];
  return a === undefined ? undefined : a.value;
}

function text(v) {
  if (v === undefined || v === null) return undefined;
  if (Array.isArray(v)) return text(v[0]);
  return String(v);
}

// Typed arrays the page can use as they are: 64-bit integers become doubles (exact up to
// 2^53, far beyond any field wenn can hold in memory).
function plain(a) {
  if (a instanceof BigInt64Array || a instanceof BigUint64Array) return Float64Array.from(a, Number);
  return a;
}

const LZ4 = 32004;

function isLz4(ds) {
  return (ds.filters || []).some((f) => f.id === LZ4);
}

// h5wasm reads deflate and shuffle itself; LZ4 and shuffle are read by h5chunks.js.
function filterNote(ds, where) {
  const ids = (ds.filters || []).map((f) => f.id);
  for (const id of ids) {
    if (id !== 1 && id !== 2 && id !== LZ4) {
      throw new RunFileError(`${where} is stored through HDF5 filter ${id}, which this page cannot decode;` +
        " rewrite the file uncompressed (h5repack -f NONE IN OUT) to open it here");
    }
  }
  if (ids.includes(LZ4) && ids.includes(1)) {
    throw new RunFileError(`${where} is stored through deflate and LZ4 together, which wenn does not write and this page cannot decode;` +
      " rewrite the file uncompressed (h5repack -f NONE IN OUT) to open it here");
  }
}

// Typed arrays by h5wasm's dtype ("<I": little-endian uint32).
const ARRAYS = { b: Int8Array, B: Uint8Array, h: Int16Array, H: Uint16Array, i: Int32Array, I: Uint32Array,
  q: BigInt64Array, Q: BigUint64Array, f: Float32Array, d: Float64Array };

// Every steps[k]-th element along each axis of a C-order array of shape count.
function strided(data, count, steps) {
  const rank = count.length;
  const outCount = count.map((n, k) => Math.ceil(n / steps[k]));
  const out = new data.constructor(outCount.reduce((a, b) => a * b, 1));
  const stride = count.map((_, k) => count.slice(k + 1).reduce((a, b) => a * b, 1));
  const at = new Array(rank).fill(0);
  for (let o = 0; o < out.length; ++o) {
    let i = 0;
    for (let k = 0; k < rank; ++k) i += at[k] * steps[k] * stride[k];
    out[o] = data[i];
    for (let k = rank - 1; k >= 0; --k) {
      if (++at[k] < outCount[k]) break;
      at[k] = 0;
    }
  }
  return out;
}

// A file's datasets by hyperslab: through h5wasm, or through h5chunks.js for LZ4 ones.
class Access {
  constructor(file, peek, size) {
    Object.assign(this, { file, peek, size, chunked: new Map() });
  }

  dataset(path) {
    const ds = this.file.get(path);
    if (!ds || ds.type !== "Dataset") throw new RunFileError(`no dataset ${path}`);
    return ds;
  }

  // ranges: per axis [a, b), or [] for the whole axis (as h5wasm's slice takes them).
  slice(at, ranges) {
    const path = at.replace(/^\/+/, ""); // "fields/map/...", however asked for
    const ds = this.dataset(path);
    if (!isLz4(ds)) return plain(ds.slice(ranges));
    let info = this.chunked.get(path);
    if (!info) {
      const type = ds.dtype;
      const Array = typeof type === "string" && type[0] !== ">" ? ARRAYS[type.slice(1)] : undefined;
      if (!Array) throw new RunFileError(`/${path}: LZ4-compressed ${JSON.stringify(type)} data, which this page cannot decode`);
      try {
        info = locateChunks(this.peek, this.size, path);
      } catch (e) {
        if (!(e instanceof ChunkError)) throw e;
        throw new RunFileError(`/${path} is LZ4-compressed in an HDF5 layout this page cannot read: ${e.message}`);
      }
      if (info.esize !== Array.BYTES_PER_ELEMENT) throw new RunFileError(`damaged run file (/${path}: its chunks disagree with its type)`);
      info.Array = Array;
      this.chunked.set(path, info);
    }
    let bytes;
    const whole = ranges.length ? ranges.map((r) => r.slice(0, 2)) : info.shape.map(() => []);
    try {
      bytes = readBytes(info, whole);
    } catch (e) {
      if (!(e instanceof ChunkError)) throw e;
      throw new RunFileError(`damaged run file (${e.message})`);
    }
    const data = new info.Array(bytes.buffer, bytes.byteOffset, bytes.length / info.esize);
    // Steps ([a, b, step], as h5wasm takes them) applied to what was read.
    const count = info.shape.map((n, k) => (whole[k].length ? whole[k][1] - whole[k][0] : n));
    const steps = info.shape.map((n, k) => (ranges[k] && ranges[k][2]) || 1);
    return plain(steps.some((v) => v > 1) ? strided(data, count, steps) : data);
  }

  whole(path) {
    return this.slice(path, (this.dataset(path).shape || []).map(() => []));
  }
}

function readField(f, access, name) {
  const where = `/fields/${name}`;
  const g = f.get(where);
  if (!g || g.type !== "Group") throw new RunFileError(`${where}: expected a group`);
  const keys = g.keys();
  for (const k of ["occupancy", "activation", "wavefronts"]) {
    if (!keys.includes(k)) throw new RunFileError(`${where}: no '${k}' in the field`);
  }
  const dims = vec(attr(g, "dims"));
  if (!dims || dims.length < 1) throw new RunFileError(`${where}: no 'dims' attribute`);
  const d = dims.length;
  const occ = g.get("occupancy"), act = g.get("activation");
  const neurons = g.get("wavefronts/neurons"), offsetsDs = g.get("wavefronts/offsets");
  if (!neurons || !offsetsDs) throw new RunFileError(`${where}/wavefronts: expected neurons and offsets`);
  for (const [ds, n] of [[occ, "occupancy"], [act, "activation"]]) {
    const s = ds.shape || [];
    if (s.length !== d || s.some((v, i) => Number(v) !== dims[i])) {
      throw new RunFileError(`${where}/${n}: shape [${s.join(", ")}] differs from dims [${dims.join(", ")}]`);
    }
  }
  filterNote(neurons, `${where}/wavefronts/neurons`);
  filterNote(offsetsDs, `${where}/wavefronts/offsets`);
  filterNote(occ, `${where}/occupancy`);
  const offsets = access.whole(`${where}/wavefronts/offsets`);
  const M = Number((neurons.shape || [0])[0]);
  if (offsets.length < 1 || offsets[0] !== 0 || offsets[offsets.length - 1] !== M) {
    throw new RunFileError(`${where}/wavefronts/offsets: inconsistent with neurons (${M} entries)`);
  }
  for (let k = 1; k < offsets.length; ++k) {
    if (offsets[k] < offsets[k - 1]) throw new RunFileError(`${where}/wavefronts/offsets: decreasing at ${k}`);
  }
  const axesText = text(attr(g, "axes"));
  const axes = axesText ? axesText.split(",").map((s) => s.trim()) : ["x", "y", "theta"].slice(0, d);
  const weights = keys.includes("weights") ? g.get("weights") : null;
  const orDefault = (v, def) => (v && v.length === d ? v : def);
  return {
    name, dims, axes,
    periodic: orDefault(vec(attr(g, "periodic")), new Array(d).fill(0)),
    cellSize: orDefault(vec(attr(g, "cell_size")), new Array(d).fill(1)),
    firstCentre: orDefault(vec(attr(g, "first_centre")), new Array(d).fill(0.5)),
    goal: vec(attr(g, "goal")), start: vec(attr(g, "start")),
    cycles: offsets.length - 1,
    mode: text(attr(g, "mode")) || "", neighbourhood: text(attr(g, "neighbourhood")) || "",
    fixedTheta: attr(g, "fixed_theta") === undefined ? null : Number(num(attr(g, "fixed_theta"))),
    weightEncoding: text(attr(g, "weight_encoding")) || "adapted_slot",
    weightsRank: weights ? (weights.shape || []).length : 0,
    weightsType: weights ? weights.dtype : null,
    activationType: act.dtype, neuronType: neurons.dtype, offsets,
  };
}

// The problem as numbers (/problem_*, docs/RUN_FILE.md): what the page draws of the
// scenario, without parsing its text. Polygons are rows [V, 2] split at their ends.
function readProblem(f, root) {
  const polygons = (name) => {
    if (!root.includes(name)) return [];
    const ds = f.get(name);
    const shape = (ds.shape || []).map(Number);
    if (shape.length !== 2 || shape[1] !== 2) throw new RunFileError(`/${name}: expected V x 2 vertices, found [${shape}]`);
    if (!root.includes(`${name}_ends`)) throw new RunFileError(`/${name}_ends missing beside /${name}`);
    const v = Float64Array.from(ds.value), ends = Array.from(f.get(`${name}_ends`).value, Number);
    const out = [];
    let from = 0;
    for (const end of ends) {
      if (!Number.isInteger(end) || end <= from || end > shape[0]) throw new RunFileError(`/${name}_ends: ${end} is not an end of /${name}'s ${shape[0]} rows after ${from}`);
      const poly = [];
      for (let i = from; i < end; ++i) poly.push([v[2 * i], v[2 * i + 1]]);
      out.push(poly);
      from = end;
    }
    return out;
  };
  const ws = Array.from(f.get("problem_workspace").value, Number);
  if (ws.length !== 4) throw new RunFileError(`/problem_workspace: expected 4 numbers, found ${ws.length}`);
  return { workspace: ws, obstacles: polygons("problem_obstacles"), robots: polygons("problem_robots") };
}

function readRun(f, access) {
  const fmt = text(attr(f, "format"));
  if (fmt !== "wenn run file") {
    throw new RunFileError("not a wenn run file (root attribute 'format' is not 'wenn run file')");
  }
  const version = num(attr(f, "format_version"));
  if (!FORMAT_VERSIONS.includes(Number(version))) {
    throw new RunFileError(`unsupported format_version ${version} (this page reads ${FORMAT_VERSIONS.slice(0, -1).join(", ")} and ${FORMAT_VERSIONS.at(-1)})`);
  }
  const root = f.keys();
  if (!root.includes("fields") || f.get("fields").keys().length === 0) throw new RunFileError("no fields in /fields");
  const run = { version: Number(version), wennVersion: text(attr(f, "wenn_version")) || "",
    commandLine: text(attr(f, "command_line")) || "", fields: [], scenario: null, paths: {},
    schedule: null };
  for (const name of f.get("fields").keys()) run.fields.push(readField(f, access, name));
  if (root.includes("scenario")) run.scenario = text(f.get("scenario").value);
  if (root.includes("problem_workspace")) run.problem = readProblem(f, root);
  if (root.includes("paths")) {
    for (const robot of f.get("paths").keys()) {
      run.paths[robot] = {};
      for (const kind of f.get(`paths/${robot}`).keys()) {
        const ds = f.get(`paths/${robot}/${kind}`);
        const shape = (ds.shape || []).map(Number);
        if (shape.length !== 2 || shape[1] < 2) throw new RunFileError(`/paths/${robot}/${kind}: expected K x 3 rows`);
        const attrs = {};
        for (const k of Object.keys(ds.attrs)) attrs[k] = text(ds.attrs[k].value);
        run.paths[robot][kind] = { rows: shape[0], cols: shape[1], data: Float64Array.from(ds.value), attrs };
      }
    }
  }
  if (root.includes("schedule")) {
    const ds = f.get("schedule");
    const shape = (ds.shape || []).map(Number);
    if (shape.length !== 3 || shape[2] !== 3) throw new RunFileError(`/schedule: expected T x R x 3 values, found [${shape}]`);
    const robots = text(attr(ds, "robots"));
    run.schedule = { steps: shape[0], robots: robots ? robots.split(",").map((s) => s.trim()) :
      Array.from({ length: shape[1] }, (_, i) => `robot_${i + 1}`), poses: Float64Array.from(ds.value) };
    // The groups that can meet (robots separated by ",", groups by ";"), when named.
    const groups = text(attr(ds, "groups"));
    if (groups) run.schedule.groups = groups.split(";").map((g) => g.split(",").map((s) => s.trim()));
    if (root.includes("schedule_samples")) run.schedule.samples = Float64Array.from(f.get("schedule_samples").value);
  }
  return run;
}

const CHUNK = 4 << 20;
const stats = { requests: 0, bytes: 0 };

// A MEMFS file over the bytes `data`, of which ensure(a, b) makes a..b-1 present before
// libhdf5 (or the page's LZ4 reader, through peek) reads them.
function memfsFile(FS, path, data, ensure) {
  const size = data.length;
  FS.writeFile(path, new Uint8Array(0));
  const node = FS.lookupPath(path).node;
  node.contents = data;
  node.usedBytes = size;
  node.stream_ops = { ...node.stream_ops,
    read(stream, buffer, offset, length, position) {
      if (position >= size) return 0;
      const n = Math.min(size - position, length);
      ensure(position, position + n);
      buffer.set(data.subarray(position, position + n), offset);
      return n;
    },
  };
  return { peek: (at, n) => { ensure(at, at + n); return data.subarray(at, at + n); } };
}

// A MEMFS file whose chunks are read on first use.
function lazyFile(FS, path, size, read) {
  const data = new Uint8Array(size); // untouched pages cost nothing
  const have = new Uint8Array(Math.ceil(size / CHUNK));
  const ensure = (a, b) => {
    for (let c = Math.floor(a / CHUNK), last = Math.floor((b - 1) / CHUNK); c <= last;) {
      if (have[c]) { ++c; continue; }
      let e = c;
      while (e < last && !have[e + 1]) ++e; // the missing run, in one request
      const from = c * CHUNK, to = Math.min(size, (e + 1) * CHUNK);
      data.set(read(from, to), from);
      have.fill(1, c, e + 1);
      stats.requests += 1;
      stats.bytes += to - from;
      c = e + 1;
    }
  };
  return memfsFile(FS, path, data, ensure);
}

// How far past the download's front a read waits for it rather than asking for its
// bytes by a range request: about 0.1-0.3 s of the download here.
const AHEAD = 4 * CHUNK;

// A MEMFS file over a served file being downloaded (open.js streams it into `data`, a
// SharedArrayBuffer's bytes, and stores in progress[0] how many have arrived, in
// progress[1] -1 if the download failed). A read the download is about to reach waits
// for it (Atomics.wait: this worker may block); a read far past its front is served at
// once by a synchronous range request, by 4 MiB chunks. Opening a run file reads its
// metadata, the first draw its occupancy, activations and wavefront offsets: the offsets
// lie at the file's end, the log and the weights, which the first draw does not need,
// in between, so the first draw no longer waits for the whole file.
function streamedFile(FS, path, { url, data, progress }) {
  const size = data.length;
  const have = new Uint8Array(Math.ceil(size / CHUNK));
  const range = (from, to) => {
    const xhr = new XMLHttpRequest();
    xhr.open("GET", url, false);
    xhr.responseType = "arraybuffer";
    xhr.setRequestHeader("Range", `bytes=${from}-${to - 1}`);
    xhr.send();
    const bytes = xhr.response ? new Uint8Array(xhr.response) : new Uint8Array(0);
    if (xhr.status !== 206 || bytes.length !== to - from) {
      throw new RunFileError(`bytes ${from}-${to - 1} cannot be fetched (HTTP ${xhr.status}, ${bytes.length} bytes)`);
    }
    stats.requests += 1;
    stats.bytes += to - from;
    return bytes;
  };
  const ensure = (a, b) => {
    for (let c = Math.floor(a / CHUNK), last = Math.floor((b - 1) / CHUNK); c <= last; ++c) {
      const from = c * CHUNK, to = Math.min(size, from + CHUNK);
      for (;;) {
        if (have[c]) break;
        const got = Atomics.load(progress, 0);
        if (got >= to) { have[c] = 1; break; }
        if (from >= got + AHEAD || Atomics.load(progress, 1) < 0) {
          // This chunk and the next ones asked for that the download will not reach soon.
          let e = c;
          while (e < last && !have[e + 1]) ++e;
          const end = Math.min(size, (e + 1) * CHUNK);
          data.set(range(from, end), from);
          have.fill(1, c, e + 1);
          c = e;
          break;
        }
        Atomics.wait(progress, 0, got);
      }
    }
  };
  return memfsFile(FS, path, data, ensure);
}

// libhdf5 looks for its signature at 0, 512, 1024, 2048, ...; h5wasm would "open" any
// bytes and fail later, on the first attribute, with a message naming nothing.
const SIGNATURE = [0x89, 0x48, 0x44, 0x46, 0x0d, 0x0a, 0x1a, 0x0a];
function isHdf5(peek, size) {
  for (let at = 0; at + 8 <= size; at = at ? at * 2 : 512) {
    const b = peek(at, 8);
    if (SIGNATURE.every((v, i) => b[i] === v)) return true;
  }
  return false;
}

async function handle(msg) {
  const Module = await ready;
  const { FS } = Module;
  if (msg.op === "open") {
    const size = msg.buffer ? msg.buffer.byteLength : msg.stream ? msg.stream.data.length : msg.blob.size;
    const dir = `/f${msg.key}`;
    FS.mkdir(dir);
    let peek, mounted = false;
    try {
      if (msg.buffer) {
        const bytes = new Uint8Array(msg.buffer);
        FS.writeFile(`${dir}/run.h5`, bytes, { canOwn: true });
        peek = (at, n) => bytes.subarray(at, at + n);
      } else if (msg.stream) {
        peek = streamedFile(FS, `${dir}/run.h5`, msg.stream).peek;
      } else {
        const reader = new FileReaderSync();
        peek = lazyFile(FS, `${dir}/run.h5`, size,
          (from, to) => new Uint8Array(reader.readAsArrayBuffer(msg.blob.slice(from, to)))).peek;
      }
    } catch (e) {
      if (!(e instanceof RangeError) || !msg.blob) {
        FS.rmdir(dir);
        throw e instanceof RangeError ? new RunFileError(`${size} bytes: too large for the page`) : e;
      }
      FS.mount(FS.filesystems.WORKERFS, { blobs: [{ name: "run.h5", data: msg.blob }] }, dir);
      mounted = true;
      const reader = new FileReaderSync();
      peek = (at, n) => new Uint8Array(reader.readAsArrayBuffer(msg.blob.slice(at, at + n)));
    }
    const release = () => {
      if (mounted) FS.unmount(dir); else FS.unlink(`${dir}/run.h5`);
      FS.rmdir(dir);
    };
    if (!isHdf5(peek, size)) {
      release();
      throw new RunFileError("not an HDF5 file (or unreadable)");
    }
    let f;
    try {
      f = new h5wasm.File(`${dir}/run.h5`, "r");
    } catch (e) {
      release();
      throw new RunFileError("not an HDF5 file (or unreadable)");
    }
    try {
      const access = new Access(f, peek, size);
      const run = readRun(f, access);
      open.set(msg.key, { file: f, release, access });
      return run;
    } catch (e) {
      f.close();
      release();
      if (e instanceof RunFileError) throw e;
      throw new RunFileError(`damaged run file (${e.message || e})`);
    }
  }
  // What was read from a picked file, and the WebAssembly heap (libhdf5's memory: it grows
  // to the largest hyperslab read and stays so).
  if (msg.op === "stats") return { ...stats, wasmHeap: Module.HEAPU8.byteLength };
  const entry = open.get(msg.key);
  if (!entry) throw new Error(`file ${msg.key} is not open`);
  if (msg.op === "slice") return entry.access.slice(msg.path, msg.ranges);
  if (msg.op === "close") {
    entry.file.close();
    entry.release();
    open.delete(msg.key);
    return null;
  }
  throw new Error(`unknown request ${msg.op}`);
}

ready = h5wasm.ready;
self.onmessage = async (e) => {
  const msg = e.data;
  try {
    const result = await handle(msg);
    const transfer = result && ArrayBuffer.isView(result) ? [result.buffer] : [];
    self.postMessage({ id: msg.id, ok: true, result }, transfer);
  } catch (err) {
    self.postMessage({ id: msg.id, ok: false, error: err instanceof RunFileError ? err.message :
      `internal error: ${err && err.message ? err.message : err}` });
  }
};
