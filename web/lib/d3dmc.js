// d3dmc in JavaScript: the normative decoder compiled to WebAssembly, with Draco's WebAssembly
// decoder for the I-meshes. Works in browsers and in node (18 and later).
//
//   import { createD3dmc } from './d3dmc.js';
//   const d3dmc = await createD3dmc();
//   const stream = d3dmc.open(bytes);            // Uint8Array or ArrayBuffer of a .d3dmc stream
//   stream.info;                                 // frameCount, latticeOrigin, latticeStep, timeScale, ...
//   for (let frame; (frame = stream.next()); ) {
//     frame.positions;   // Float32Array x y z per vertex: latticeOrigin + latticeStep * lattice
//     frame.lattice;     // Int32Array, the lattice coordinates (the canonical output of clause 8.6)
//     frame.faces;       // Uint32Array, 3 vertex indices per triangle (one array per GOM)
//     frame.texcoords;   // version 1.8, null without: { count, values (Int32Array, 2 per value),
//                        //   corners (Uint32Array, the value of each face corner), uv (Float32Array,
//                        //   origin + step * value), origin, step } (one object per GOM)
//   }
//   stream.close();
//
// A stream that does not decode throws a D3dmcError whose `kind` is the error class of the
// specification ('crc_mismatch', 'truncated', ...), with the unit and byte where it was found.
import createD3dmcWasm from './d3dmc_wasm.mjs';
import { dracoBridge } from './draco_bridge.js';

const isNode = typeof process === 'object' && process.versions != null && process.versions.node != null;

export class D3dmcError extends Error {
  constructor(kind, message, unitIndex = -1, byteOffset = 0) {
    super(message);
    this.name = 'D3dmcError';
    this.kind = kind;            // error class of clause 10, 'io' or 'settings'
    this.unitIndex = unitIndex;  // -1: before the first unit
    this.byteOffset = byteOffset;
  }
}

async function readBinary(url) {
  if (isNode && url.protocol === 'file:') {
    const fs = await import('node:fs/promises');
    return new Uint8Array(await fs.readFile(url));
  }
  const response = await fetch(url);
  if (!response.ok) throw new D3dmcError('io', `cannot load ${url}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

// Draco's decoder module factory: draco3d's draco_decoder_nodejs.js, next to this file as
// draco_decoder.cjs (a CommonJS file in node, a classic script in a page).
async function loadDracoFactory(base) {
  const url = new URL('draco_decoder.cjs', base);
  if (isNode) {
    const { createRequire } = await import('node:module');
    return createRequire(import.meta.url)(url.pathname);
  }
  if (globalThis.DracoDecoderModule) return globalThis.DracoDecoderModule;
  await new Promise((resolve, reject) => {
    const script = document.createElement('script');
    script.src = url.href;
    script.onload = resolve;
    script.onerror = () => reject(new D3dmcError('io', `cannot load ${url.href}`));
    document.head.appendChild(script);
  });
  return globalThis.DracoDecoderModule;
}

// Options of open(): the decoder's (d3dmc-dec) --verify, --start, --level and hashes.
const FLAG = { checkHashes: 1, computeMd5: 2, verify: 4, trace: 8, positions: 16, octree: 32 };

// The cell modes of octree leaves (cell_mode, clause 7.4.7); -1 is an all-zero cell.
export const CELL_MODES = { '-1': 'zero', 0: 'direct', 1: 'mean', 2: 'trilinear', 3: 'predicted' };

// Loads the two WebAssembly modules. options.baseUrl: where d3dmc_wasm.wasm and Draco's files
// are (default: next to this file); options.draco: an instantiated draco3d decoder module to use.
export async function createD3dmc(options = {}) {
  const base = options.baseUrl ? new URL(options.baseUrl, globalThis.location ? globalThis.location.href : undefined)
    : new URL('.', import.meta.url);
  let draco = options.draco;
  if (!draco) {
    const [factory, dracoWasm] = await Promise.all([loadDracoFactory(base), readBinary(new URL('draco_decoder.wasm', base))]);
    draco = await factory({ wasmBinary: dracoWasm });
  }
  const wasm = await createD3dmcWasm({
    wasmBinary: await readBinary(new URL('d3dmc_wasm.wasm', base)),
    d3dmcDraco: dracoBridge(draco),
  });
  return new D3dmc(wasm);
}

class D3dmc {
  constructor(wasm) {
    this.wasm = wasm;
  }

  // Opens a stream (its bytes are copied) and reads it up to its sequence header.
  //   positions (true): Float32Array positions per frame;  lattice (true): Int32Array per frame
  //   checkHashes (true): compare every frame_md5 with its frame (hash_mismatch if it differs)
  //   computeMd5 (false): the MD5 of every frame's canonical record in frame.md5
  //   verify (false): every frame must have a frame_md5 (d3dmc-dec --verify)
  //   start (0): decode from the first I-mesh at or after this mesh_index (--start)
  //   level (3): refuse streams beyond this level of clause 10.4 as limit_exceeded (--level)
  //   trace (false): keep the trace of clause 7.5, read with stream.takeTrace()
  //   octree (false): frame.leaves, the leaves of a P-mesh's octree as decoded (Int32Array, 8
  //     per leaf: mesh_index, depth, lattice origin x y z, log2 of the side, mode (CELL_MODES),
  //     vertex count)
  open(data, options = {}) {
    const bytes = data instanceof Uint8Array ? data : new Uint8Array(data);
    const o = { positions: true, lattice: true, checkHashes: true, computeMd5: false, verify: false, trace: false,
                start: 0, level: 3, ...options };
    let flags = 0;
    for (const [name, bit] of Object.entries(FLAG)) if (o[name]) flags |= bit;
    const w = this.wasm;
    const ptr = w._malloc(Math.max(bytes.length, 1));
    if (!ptr) throw new D3dmcError('limit_exceeded', `no memory for a stream of ${bytes.length} bytes`);
    w.HEAPU8.set(bytes, ptr);
    const handle = w._d3dmc_wasm_open(ptr, bytes.length, flags, o.start >>> 0, o.level | 0);
    w._free(ptr);
    return new D3dmcStream(w, handle, o);
  }
}

class D3dmcStream {
  constructor(wasm, handle, options) {
    this.w = wasm;
    this.handle = handle;
    this.options = options;
    this.faces = null;
    this.framesDecoded = 0;
    this.check();
    const h = new Float64Array(this.w.HEAPF64.buffer, this.w._d3dmc_wasm_header(handle), 12);
    this.info = {
      versionMajor: h[0], versionMinor: h[1], frameCount: h[2], positionBits: h[3],
      latticeOrigin: [h[4], h[5], h[6]], latticeStep: h[7], timeScale: h[8],
      spatialPrediction: h[9] !== 0, temporalPrediction: h[10] !== 0, meshLattice: h[11] !== 0,
    };
  }

  check() {
    if (!this.handle) throw new D3dmcError('settings', 'the stream is closed');
    const w = this.w;
    const kind = w.UTF8ToString(w._d3dmc_wasm_error_kind(this.handle));
    if (!kind) return;
    const where = new Float64Array(w.HEAPF64.buffer, w._d3dmc_wasm_error_where(this.handle), 2);
    throw new D3dmcError(kind, w.UTF8ToString(w._d3dmc_wasm_error_message(this.handle)), where[0], where[1]);
  }

  // The next frame in output order, or null at the end of a stream that passed every check.
  // into: an earlier frame whose arrays are reused when their sizes fit (no allocation per frame).
  next(into = null) {
    const w = this.w;
    const status = w._d3dmc_wasm_next(this.handle);
    if (status < 0) this.check();
    if (status === 0) return null;
    const info = new Float64Array(w.HEAPF64.buffer, w._d3dmc_wasm_frame(this.handle), 8);
    const vertexCount = info[3];
    const faceCount = info[4];
    const frame = into || {};
    frame.index = info[0];
    frame.time = info[1];
    frame.seconds = info[1] / this.info.timeScale;
    frame.intra = info[2] !== 0;
    frame.vertexCount = vertexCount;
    frame.faceCount = faceCount;
    frame.hash = info[5] === 1 ? 'match' : info[5] === 2 ? 'unchecked' : 'absent';
    frame.bins = info[6];
    if (this.options.lattice) {
      const src = new Int32Array(w.HEAP32.buffer, w._d3dmc_wasm_frame_lattice(this.handle), 3 * vertexCount);
      frame.lattice = copyInto(frame.lattice, src, Int32Array);
    }
    if (this.options.positions) {
      const src = new Float32Array(w.HEAPF32.buffer, w._d3dmc_wasm_frame_positions(this.handle), 3 * vertexCount);
      frame.positions = copyInto(frame.positions, src, Float32Array);
    }
    if (frame.intra || !this.faces) {
      this.faces = new Uint32Array(w.HEAPU32.buffer, w._d3dmc_wasm_frame_faces(this.handle), 3 * faceCount).slice();
    }
    frame.faces = this.faces;
    if (frame.intra || !this.texcoordsRead) {
      this.texcoords = null;
      this.texcoordsRead = true;
      if (w._d3dmc_wasm_frame_has_texcoords(this.handle)) {
        const count = w._d3dmc_wasm_frame_texcoord_count(this.handle);
        const values = new Int32Array(w.HEAP32.buffer, w._d3dmc_wasm_frame_texcoord_values(this.handle), 2 * count).slice();
        const corners = new Uint32Array(w.HEAPU32.buffer, w._d3dmc_wasm_frame_texcoord_corners(this.handle), 3 * faceCount).slice();
        const lattice = new Float64Array(w.HEAPF64.buffer, w._d3dmc_wasm_frame_texcoord_lattice(this.handle), 3);
        const origin = [lattice[0], lattice[1]];
        const step = lattice[2];
        const uv = new Float32Array(2 * count);
        for (let i = 0; i < 2 * count; i++) uv[i] = origin[i & 1] + step * values[i];
        this.texcoords = { count, values, corners, uv, origin, step };
      }
    }
    frame.texcoords = this.texcoords;
    const md5 = new Uint8Array(w.HEAPU8.buffer, w._d3dmc_wasm_frame_md5(this.handle), 16);
    if (this.options.octree) {
      const at = w._malloc(4);
      const count = w._d3dmc_wasm_frame_leaves(this.handle, at);
      frame.leaves = new Int32Array(w.HEAP32.buffer, w.HEAPU32[at >> 2], 8 * count).slice();
      w._free(at);
    }
    frame.md5 = this.options.computeMd5 || frame.hash === 'match' ? hex(md5) : null;
    this.framesDecoded++;
    return frame;
  }

  // Every remaining frame, each with arrays of its own.
  *frames() {
    for (let frame; (frame = this.next()); ) yield frame;
  }

  // The size in bytes of every mesh unit of the stream (i_mesh and p_mesh, header and CRC
  // included), in stream order: frame k of a decode from the start is mesh unit k.
  meshUnitBytes() {
    const w = this.w;
    const at = w._malloc(4);
    const count = w._d3dmc_wasm_mesh_unit_bytes(this.handle, at);
    const sizes = new Uint32Array(w.HEAPU32.buffer, w.HEAPU32[at >> 2], count).slice();
    w._free(at);
    return sizes;
  }

  // The trace lines (clause 7.5) decoded since the last call, with the trace option.
  takeTrace() {
    return this.w.UTF8ToString(this.w._d3dmc_wasm_take_trace(this.handle));
  }

  close() {
    if (this.handle) this.w._d3dmc_wasm_close(this.handle);
    this.handle = 0;
  }
}

function copyInto(target, src, ArrayType) {
  if (target && target.length === src.length) {
    target.set(src);
    return target;
  }
  return new ArrayType(src);
}

function hex(bytes) {
  let s = '';
  for (const b of bytes) s += b.toString(16).padStart(2, '0');
  return s;
}
