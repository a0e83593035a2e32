// The page's own reader of wenn's LZ4-compressed datasets (docs/RUN_FILE.md,
// "Compression"). h5wasm decodes deflate and shuffle but carries no LZ4 (HDF5 filter
// 32004, a plugin), so for a dataset whose pipeline holds it the page finds the chunks in
// the file's bytes itself and undoes the filters here: the LZ4 blocks decoded with every
// length and offset compared with the ends of its input and output before it is used,
// then HDF5's byte shuffle. It reads the structures wenn writes (and the run file's checker
// accepts, runfile/src/run_file_check*.cpp): superblock version 0 or 1 with 8-byte offsets
// and lengths, symbol-table groups, version 1 object headers, version 3 chunked layouts
// indexed by a version 1 B-tree. Anything else in such a file is refused, naming it.
//
// read(at, n) returns n bytes of the file at offset at (a Uint8Array, possibly a view of
// the file's memory: it is not written to). Node imports this module too (the tests).

export class ChunkError extends Error {}

const UNDEFINED = 2 ** 53; // addresses at or above: HDF5's undefined address (all ones)

function le(b, at, n) {
  let v = 0;
  for (let i = n - 1; i >= 0; --i) v = v * 256 + b[at + i];
  return v;
}

function be(b, at, n) {
  let v = 0;
  for (let i = 0; i < n; ++i) v = v * 256 + b[at + i];
  return v;
}

const hex = (v) => `0x${v.toString(16)}`;

// ---------------------------------------------------------------------------------
// LZ4 (lz4_Block_format.md of the LZ4 project) as HDF5's LZ4 filter frames it.

// Decodes the LZ4 block src[ip:end] into dst[op:oend], which it must fill exactly.
export function lz4Block(src, ip, end, dst, op, oend) {
  const start = op;
  const bad = (why) => new ChunkError(`an LZ4 block that ${why}`);
  for (;;) {
    if (ip >= end) throw bad("ends before its last sequence");
    const token = src[ip++];
    let lit = token >>> 4;
    if (lit === 15) {
      for (let b = 255; b === 255;) {
        if (ip >= end) throw bad("ends inside a literal length");
        b = src[ip++];
        lit += b;
      }
    }
    if (lit > end - ip) throw bad("has literals past its compressed bytes");
    if (lit > oend - op) throw bad("has literals past its size");
    if (lit < 32) {
      for (let i = 0; i < lit; ++i) dst[op + i] = src[ip + i];
    } else {
      dst.set(src.subarray(ip, ip + lit), op);
    }
    ip += lit;
    op += lit;
    if (ip === end) {
      if (op !== oend) throw bad(`ends ${oend - op} bytes short of its size`);
      return;
    }
    if (end - ip < 2) throw bad("ends inside a match offset");
    const offset = src[ip] | (src[ip + 1] << 8);
    ip += 2;
    // No dictionary: a match copies from what this block has produced.
    if (offset === 0 || offset > op - start) throw bad("has a match offset before its start");
    let len = token & 15;
    if (len === 15) {
      for (let b = 255; b === 255;) {
        if (ip >= end) throw bad("ends inside a match length");
        b = src[ip++];
        len += b;
      }
    }
    len += 4;
    if (len > oend - op) throw bad("has a match past its size");
    const from = op - offset;
    if (len < 32) {
      for (let i = 0; i < len; ++i) dst[op + i] = dst[from + i];
    } else if (offset >= len) {
      dst.copyWithin(op, from, from + len);
    } else {
      // Overlapping: the offset bytes before op repeated, each copy twice the last.
      dst.copyWithin(op, from, op);
      for (let have = offset; have < len; have *= 2) dst.copyWithin(op + have, op, op + Math.min(have, len - have));
    }
    op += len;
  }
}

// One chunk of filter 32004: the original size (8 bytes, big-endian), the block size (4),
// then each block's compressed size (4) and bytes, stored raw when that size equals the
// block's. Returns the chunkBytes bytes it holds.
export function lz4Chunk(c, chunkBytes) {
  if (c.length < 12) throw new ChunkError(`an LZ4 chunk of ${c.length} bytes`);
  const size = be(c, 0, 8);
  let block = be(c, 8, 4);
  if (size !== chunkBytes || block === 0) {
    throw new ChunkError(`an LZ4 chunk stating ${size} bytes in blocks of ${block}, where its chunks hold ${chunkBytes}`);
  }
  if (block > size) block = size;
  const out = new Uint8Array(size);
  let at = 12;
  for (let done = 0, k = 0; done < size; ++k) {
    const want = Math.min(block, size - done);
    if (c.length - at < 4) throw new ChunkError(`an LZ4 chunk ending inside the size of block ${k}`);
    const packed = be(c, at, 4);
    at += 4;
    if (packed > c.length - at || packed > want) {
      throw new ChunkError(`an LZ4 chunk with a block of ${packed} bytes, ${c.length - at} left`);
    }
    if (packed === want) out.set(c.subarray(at, at + packed), done);
    else {
      try {
        lz4Block(c, at, at + packed, out, done, done + want);
      } catch (e) {
        throw new ChunkError(`${e.message} (block ${k} of the chunk)`);
      }
    }
    at += packed;
    done += want;
  }
  return out;
}

// HDF5's shuffle (filter 2) undone: byte j of element i was stored at j * n + i; bytes
// after the last whole element are stored as they are.
export function unshuffle(src, size) {
  const n = Math.floor(src.length / size);
  const out = new Uint8Array(src.length);
  if (size === 4) {
    // Four planes into one word each (typed arrays are little-endian in every browser).
    const w = new Uint32Array(out.buffer, 0, n);
    for (let i = 0; i < n; ++i) {
      w[i] = (src[i] | (src[n + i] << 8) | (src[2 * n + i] << 16) | (src[3 * n + i] << 24)) >>> 0;
    }
  } else {
    for (let j = 0; j < size; ++j) {
      const plane = j * n;
      for (let i = 0; i < n; ++i) out[i * size + j] = src[plane + i];
    }
  }
  out.set(src.subarray(n * size), n * size);
  return out;
}

// ---------------------------------------------------------------------------------
// The file's structures, as far as finding a dataset's chunks needs.

function fileReader(read, size) {
  return (at, n, what) => {
    if (!(at >= 0 && at < UNDEFINED && n >= 0 && at + n <= size)) {
      throw new ChunkError(`damaged HDF5 metadata: ${what} at ${hex(at)} of ${n} bytes lies outside the file's ${size} bytes`);
    }
    return read(at, n);
  };
}

const SIGNATURE = [0x89, 0x48, 0x44, 0x46, 0x0d, 0x0a, 0x1a, 0x0a];

function superblock(get) {
  const b = get(0, 24, "superblock");
  if (!SIGNATURE.every((v, i) => b[i] === v)) throw new ChunkError("a user block before the superblock");
  const version = b[8];
  if (version > 1) throw new ChunkError(`superblock version ${version}`);
  if (b[13] !== 8 || b[14] !== 8) throw new ChunkError(`offsets of ${b[13]} and lengths of ${b[14]} bytes`);
  const leafK = le(b, 16, 2), groupK = le(b, 18, 2);
  let chunkK = 32, p = 24;
  if (version === 1) {
    chunkK = le(get(24, 2, "superblock"), 0, 2);
    p = 28;
  }
  // Base address, free space, end of file, driver block; then the root's entry.
  const root = get(p + 32, 40, "root symbol table entry");
  return { leafK, groupK, chunkK, root: le(root, 8, 8) };
}

// The messages of the object header at addr: [{ type, body }].
function objectHeader(get, addr) {
  const pre = get(addr, 16, "object header");
  if (pre[0] !== 1) throw new ChunkError(`an object header of version ${pre[0]} at ${hex(addr)}`);
  const stated = le(pre, 2, 2);
  const blocks = [[addr + 16, le(pre, 8, 4)]];
  const msgs = [];
  for (let k = 0; k < blocks.length; ++k) {
    if (k > 64) throw new ChunkError(`damaged HDF5 metadata: object header at ${hex(addr)} of too many blocks`);
    const [at, size] = blocks[k];
    const b = get(at, size, "object header block");
    for (let p = 0; p + 8 <= size && msgs.length < stated;) {
      const type = le(b, p, 2), n = le(b, p + 2, 2), flags = b[p + 4];
      if (p + 8 + n > size) throw new ChunkError(`damaged HDF5 metadata: a message overrunning the object header at ${hex(addr)}`);
      if (flags & 2) throw new ChunkError(`a shared message in the object header at ${hex(addr)}`);
      const body = b.subarray(p + 8, p + 8 + n);
      msgs.push({ type, body });
      if (type === 0x10) blocks.push([le(body, 0, 8), le(body, 8, 8)]);
      p += 8 + n;
    }
  }
  return msgs;
}

// The object header address of a group's member `name`.
function member(get, sb, group, name) {
  const stab = objectHeader(get, group).find((m) => m.type === 0x11);
  if (!stab) throw new ChunkError(`a group at ${hex(group)} without a symbol table (a new-style group)`);
  const tree = le(stab.body, 0, 8), heapAt = le(stab.body, 8, 8);
  const h = get(heapAt, 32, "local heap");
  if (String.fromCharCode(...h.subarray(0, 4)) !== "HEAP") throw new ChunkError(`damaged HDF5 metadata: no local heap at ${hex(heapAt)}`);
  const heap = get(le(h, 24, 8), le(h, 8, 8), "local heap data");
  const nameAt = (off) => {
    let e = off;
    while (e < heap.length && heap[e] !== 0) ++e;
    return String.fromCharCode(...heap.subarray(off, e));
  };
  const seen = new Set();
  const visit = (addr) => {
    if (seen.has(addr) || seen.size > 4096) throw new ChunkError(`damaged HDF5 metadata: group B-tree node at ${hex(addr)} reached twice`);
    seen.add(addr);
    const head = get(addr, 8, "group B-tree node");
    if (String.fromCharCode(...head.subarray(0, 4)) !== "TREE" || head[4] !== 0) {
      throw new ChunkError(`damaged HDF5 metadata: no group B-tree node at ${hex(addr)}`);
    }
    const level = head[5], used = le(head, 6, 2);
    const b = get(addr, 24 + used * 16 + 8, "group B-tree node");
    for (let k = 0; k < used; ++k) {
      const child = le(b, 24 + k * 16 + 8, 8);
      const found = level > 0 ? visit(child) : symbols(child);
      if (found !== undefined) return found;
    }
    return undefined;
  };
  const symbols = (addr) => {
    const head = get(addr, 8, "symbol table node");
    if (String.fromCharCode(...head.subarray(0, 4)) !== "SNOD") throw new ChunkError(`damaged HDF5 metadata: no symbol table node at ${hex(addr)}`);
    const n = le(head, 6, 2);
    if (n > 2 * sb.leafK) throw new ChunkError(`damaged HDF5 metadata: symbol table node at ${hex(addr)} of ${n} entries`);
    const b = get(addr + 8, n * 40, "symbol table node");
    for (let k = 0; k < n; ++k) {
      if (nameAt(le(b, k * 40, 8)) === name) return le(b, k * 40 + 8, 8);
    }
    return undefined;
  };
  const found = visit(tree);
  if (found === undefined) throw new ChunkError(`no '${name}'`);
  return found;
}

function pipeline(body) {
  const version = body[0], count = body[1];
  if (version !== 1 && version !== 2) throw new ChunkError(`a filter pipeline of version ${version}`);
  const filters = [];
  let q = version === 1 ? 8 : 2;
  for (let k = 0; k < count; ++k) {
    if (q + 2 > body.length) throw new ChunkError("damaged HDF5 metadata: a filter pipeline overrunning its message");
    const id = le(body, q, 2);
    const named = version === 1 || id >= 256;
    const nameLen = named ? le(body, q + 2, 2) : 0;
    q += named ? 4 : 2;
    const values = le(body, q + 2, 2);
    q += 4;
    q += version === 1 ? Math.ceil(nameLen / 8) * 8 : nameLen;
    const cd = [];
    for (let v = 0; v < values; ++v) cd.push(le(body, q + 4 * v, 4));
    q += 4 * values + (version === 1 && values % 2 === 1 ? 4 : 0);
    if (q > body.length) throw new ChunkError("damaged HDF5 metadata: a filter pipeline overrunning its message");
    filters.push({ id, cd });
  }
  return filters;
}

// Where the chunks of the dataset at path ("fields/map/wavefronts/neurons") lie:
// { shape, esize, chunk (its extent per axis), filters, chunks: Map(grid index -> {addr,
// size, mask}) }.
export function locateChunks(read, fileSize, path) {
  const get = fileReader(read, fileSize);
  const sb = superblock(get);
  let addr = sb.root;
  for (const name of path.split("/").filter((s) => s)) addr = member(get, sb, addr, name);
  const msgs = objectHeader(get, addr);
  const one = (type, what) => {
    const m = msgs.find((x) => x.type === type);
    if (!m) throw new ChunkError(`/${path} has no ${what} message`);
    return m.body;
  };
  const sp = one(0x01, "dataspace"), dt = one(0x03, "datatype"), lay = one(0x08, "layout");
  const rank = sp[1];
  const dimsAt = sp[0] === 1 ? 8 : 4;
  const shape = [];
  for (let k = 0; k < rank; ++k) shape.push(le(sp, dimsAt + 8 * k, 8));
  const esize = le(dt, 4, 4);
  if (lay[0] !== 3 || lay[1] !== 2) throw new ChunkError(`/${path}: a layout of version ${lay[0]}, class ${lay[1]} (wenn writes chunked ones of version 3)`);
  const dims = lay[2];
  if (dims !== rank + 1) throw new ChunkError(`damaged HDF5 metadata: /${path} has chunks of ${dims - 1} axes, ${rank} in its dataspace`);
  const tree = le(lay, 3, 8);
  const chunk = [];
  for (let k = 0; k < rank; ++k) chunk.push(le(lay, 11 + 4 * k, 4));
  if (le(lay, 11 + 4 * rank, 4) !== esize || chunk.some((c) => c === 0)) {
    throw new ChunkError(`damaged HDF5 metadata: /${path} has chunks inconsistent with its datatype`);
  }
  const pm = msgs.find((x) => x.type === 0x0b);
  const filters = pm ? pipeline(pm.body) : [];
  const grid = shape.map((n, k) => Math.ceil(n / chunk[k]));
  const chunks = new Map();
  if (tree < UNDEFINED) {
    const keySize = 8 + 8 * dims;
    const seen = new Set();
    const visit = (at) => {
      if (seen.has(at) || seen.size > 1 << 20) throw new ChunkError(`damaged HDF5 metadata: chunk B-tree node at ${hex(at)} reached twice`);
      seen.add(at);
      const head = get(at, 8, "chunk B-tree node");
      if (String.fromCharCode(...head.subarray(0, 4)) !== "TREE" || head[4] !== 1) {
        throw new ChunkError(`damaged HDF5 metadata: no chunk B-tree node at ${hex(at)}`);
      }
      const level = head[5], used = le(head, 6, 2);
      if (used > 2 * sb.chunkK) throw new ChunkError(`damaged HDF5 metadata: chunk B-tree node at ${hex(at)} of ${used} entries`);
      const b = get(at, 24 + used * (keySize + 8) + keySize, "chunk B-tree node");
      for (let k = 0; k < used; ++k) {
        const key = 24 + k * (keySize + 8);
        const child = le(b, key + keySize, 8);
        if (level > 0) {
          visit(child);
          continue;
        }
        let index = 0;
        for (let d = 0; d < rank; ++d) {
          const off = le(b, key + 8 + 8 * d, 8);
          if (off % chunk[d] !== 0 || off >= shape[d]) {
            throw new ChunkError(`damaged HDF5 metadata: a chunk at offset ${off} on axis ${d} of /${path}`);
          }
          index = index * grid[d] + off / chunk[d];
        }
        chunks.set(index, { addr: child, size: le(b, key, 4), mask: le(b, key + 4, 4) });
      }
    };
    visit(tree);
  }
  return { path, shape, esize, chunk, grid, filters, chunks, get, cache: new Map() };
}

// The bytes of chunk `index` (a grid index), its filters undone.
function chunkBytes(info, index) {
  const hit = info.cache.get(index);
  if (hit) return hit;
  const where = info.chunks.get(index);
  const total = info.chunk.reduce((a, b) => a * b, info.esize);
  let bytes;
  if (!where) {
    bytes = new Uint8Array(total); // never written: HDF5's fill value, 0
  } else {
    bytes = info.get(where.addr, where.size, "chunk");
    for (let k = info.filters.length - 1; k >= 0; --k) {
      if ((where.mask >>> k) & 1) continue; // the writer skipped this filter on this chunk
      const { id } = info.filters[k];
      try {
        if (id === 32004) bytes = lz4Chunk(bytes, total);
        else if (id === 2) bytes = unshuffle(bytes, info.esize);
        else throw new ChunkError(`HDF5 filter ${id} beside LZ4`);
      } catch (e) {
        throw new ChunkError(`/${info.path}: the chunk at ${hex(where.addr)}: ${e.message}`);
      }
    }
    if (bytes.length !== total) {
      throw new ChunkError(`/${info.path}: the chunk at ${hex(where.addr)} holds ${bytes.length} bytes, its chunks ${total}`);
    }
  }
  // The last few chunks: a hyperslab's neighbours share them, a read in order reads each once.
  if (info.cache.size >= 4) info.cache.delete(info.cache.keys().next().value);
  info.cache.set(index, bytes);
  return bytes;
}

// The hyperslab ranges (per axis [a, b), or [] for the whole axis) as bytes, C order.
export function readBytes(info, ranges) {
  const { shape, chunk, esize, grid } = info;
  const rank = shape.length;
  const lo = shape.map((n, k) => (ranges[k] && ranges[k].length ? ranges[k][0] : 0));
  const hi = shape.map((n, k) => (ranges[k] && ranges[k].length ? ranges[k][1] : n));
  for (let k = 0; k < rank; ++k) {
    if (!(lo[k] >= 0 && lo[k] <= hi[k] && hi[k] <= shape[k])) throw new ChunkError(`/${info.path}: a hyperslab outside its shape`);
  }
  const count = lo.map((a, k) => hi[k] - a);
  const total = count.reduce((a, b) => a * b, 1);
  const out = new Uint8Array(total * esize);
  if (total === 0) return out;
  const outStride = count.map((_, k) => count.slice(k + 1).reduce((a, b) => a * b, 1));
  const inStride = chunk.map((_, k) => chunk.slice(k + 1).reduce((a, b) => a * b, 1));
  const c0 = lo.map((a, k) => Math.floor(a / chunk[k])), c1 = hi.map((b, k) => Math.floor((b - 1) / chunk[k]));
  const c = c0.slice();
  for (;;) {
    let index = 0;
    for (let k = 0; k < rank; ++k) index = index * grid[k] + c[k];
    const bytes = chunkBytes(info, index);
    // The part of the hyperslab in this chunk, a run along the last axis at a time.
    const from = c.map((ck, k) => Math.max(lo[k], ck * chunk[k]));
    const to = c.map((ck, k) => Math.min(hi[k], (ck + 1) * chunk[k]));
    const run = (to[rank - 1] - from[rank - 1]) * esize;
    const at = from.slice();
    for (;;) {
      let src = 0, dst = 0;
      for (let k = 0; k < rank; ++k) {
        src += (at[k] - c[k] * chunk[k]) * inStride[k];
        dst += (at[k] - lo[k]) * outStride[k];
      }
      out.set(bytes.subarray(src * esize, src * esize + run), dst * esize);
      let k = rank - 2;
      for (; k >= 0; --k) {
        if (++at[k] < to[k]) break;
        at[k] = from[k];
      }
      if (k < 0) break;
    }
    let k = rank - 1;
    for (; k >= 0; --k) {
      if (++c[k] <= c1[k]) break;
      c[k] = c0[k];
    }
    if (k < 0) break;
  }
  return out;
}
