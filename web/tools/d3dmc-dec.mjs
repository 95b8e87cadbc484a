#!/usr/bin/env node
// The WebAssembly decoder as a command, for the conformance runner:
//   node web/tools/d3dmc-dec.mjs STREAM [--canonical FILE] [--verify] [--start N] [--level N] [-q]
// decodes STREAM, prints one line per frame (its MD5) unless -q, and writes the canonical output
// (spec clause 8.6) to FILE only when the whole stream decoded. A stream that does not decode is
// exit status 1 and a message naming the error class; a usage error or a missing file status 2.
import fs from 'node:fs';
import { loadDist } from './dist.mjs';

function usage(message) {
  console.error(`d3dmc-dec.mjs: ${message}\nusage: d3dmc-dec.mjs STREAM [--canonical FILE] [--verify] [--start N] [--level N] [-q]`);
  process.exit(2);
}

const args = process.argv.slice(2);
let stream = null;
let canonical = null;
let quiet = false;
const options = { computeMd5: true, positions: false };
for (let i = 0; i < args.length; i++) {
  const a = args[i];
  const value = () => {
    if (i + 1 >= args.length) usage(`${a} needs a value`);
    return args[++i];
  };
  const count = (text) => {
    if (!/^[0-9]+$/.test(text)) usage(`${a} needs a whole number, not "${text}"`);
    return Number(text);
  };
  if (a === '--canonical') canonical = value();
  else if (a === '--verify') options.verify = true;
  else if (a === '--start') options.start = count(value());
  else if (a === '--level') options.level = count(value());
  else if (a === '-q' || a === '--quiet') quiet = true;
  else if (a.startsWith('-') && a !== '-') usage(`unknown option ${a}`);
  else if (stream === null) stream = a;
  else usage(`a second stream ${a}`);
}
if (stream === null) usage('no stream given');

let bytes;
try {
  bytes = fs.readFileSync(stream === '-' ? 0 : stream);
} catch (error) {
  console.error(`d3dmc-dec.mjs: cannot read ${stream}: ${error.message}`);
  process.exit(2);
}
const { createD3dmc, canonicalRecord } = await loadDist();
const d3dmc = await createD3dmc();
const records = [];
let frames = 0;
try {
  const s = d3dmc.open(bytes, options);
  for (let frame; (frame = s.next()); frames++) {
    if (canonical) records.push(canonicalRecord(frame));
    if (!quiet) console.log(`frame ${String(frame.index).padStart(6)}  time ${String(frame.time).padStart(10)}  md5 ${frame.md5}  ${frame.hash === 'match' ? 'hash ok' : 'no hash'}`);
  }
  s.close();
} catch (error) {
  if (!error.kind) throw error;
  console.error(`d3dmc-dec.mjs: ${stream}: ${error.kind}: ${error.message} (unit ${error.unitIndex}, byte ${error.byteOffset})`);
  console.error(`d3dmc-dec.mjs: ${frames} frames decoded before the error; no output written`);
  process.exit(1);
}
if (canonical) {
  const partial = `${canonical}.partial`;
  fs.writeFileSync(partial, Buffer.concat(records));
  fs.renameSync(partial, canonical);
}
if (!quiet) console.log(`${frames} frames`);
