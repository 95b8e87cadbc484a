#!/usr/bin/env node
// Decoding speed of the WebAssembly decoder against the native one, measured in the same run:
//   node web/tools/bench.mjs [STREAM ...] [--repeats N]
// For each stream: the native d3dmc-dec (the whole process, median of N runs), the module under
// node and in headless Chromium (median of N decodes after one warm-up), each without and with
// the MD5 of every frame, in vertex-frames per second (after three warm-up decodes), and the ratios to native. Without a
// stream it encodes horse-gallop from the shared sequences (or, where they are absent, the
// bundled fox-walk) with the reference encoder into build/web/work/.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { performance } from 'node:perf_hooks';
import { launchChromium } from './chromium.mjs';
import { distDir, loadDist, sourceRoot } from './dist.mjs';
import { startServer, workDir } from './serve.mjs';
import { defaultSequence, encodeSequence } from './sequences.mjs';

const args = process.argv.slice(2);
let repeats = 7;
const streams = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--repeats') repeats = Number(args[++i]);
  else streams.push(path.resolve(args[i]));
}
if (!(repeats >= 1)) {
  console.error('bench.mjs: --repeats needs a number of 1 or more');
  process.exit(2);
}
if (streams.length === 0) {
  const sequence = defaultSequence();
  console.log(`no stream given: encoding ${sequence.name} (${sequence.note})`);
  streams.push(encodeSequence(sequence));
}
const decoderPath = path.join(sourceRoot, 'build/decoder/d3dmc-dec');

const median = (values) => [...values].sort((a, b) => a - b)[values.length >> 1];

function nativeSeconds(stream, withMd5) {
  const times = [];
  for (let i = 0; i < repeats; i++) {
    const start = performance.now();
    execFileSync(decoderPath, withMd5 ? [stream] : [stream, '-q'], { stdio: ['ignore', 'ignore', 'inherit'] });
    times.push((performance.now() - start) / 1000);
  }
  return median(times);
}

// Decodes every frame (positions and lattice copied out), `repeats` times after a warm-up;
// the same function runs in node and, as source text, in the page.
async function decodeTimes(d3dmc, bytes, repeats, withMd5) {
  const run = () => {
    const stream = d3dmc.open(bytes, { computeMd5: withMd5, checkHashes: withMd5 });
    let vertexFrames = 0;
    let frame = null;
    while ((frame = stream.next(frame))) vertexFrames += frame.vertexCount;
    stream.close();
    return vertexFrames;
  };
  // Warm-up: the engines compile the hot functions fully only after they have run a while.
  let vertexFrames = 0;
  for (let i = 0; i < 3; i++) vertexFrames = run();
  const times = [];
  for (let i = 0; i < repeats; i++) {
    const start = performance.now();
    run();
    times.push((performance.now() - start) / 1000);
  }
  times.sort((a, b) => a - b);
  return { vertexFrames, seconds: times[times.length >> 1] };
}

const { createD3dmc } = await loadDist();
const d3dmc = await createD3dmc();
fs.mkdirSync(workDir, { recursive: true });
const { server, url } = await startServer(distDir);
const browser = await launchChromium();
const page = await browser.newPage();
await page.goto(`${url}blank.html`);
await page.evaluate(`window.decodeTimes = ${decodeTimes.toString()}`);
await page.evaluate(async () => {
  const { createD3dmc } = await import('./d3dmc.js');
  window.d3dmc = await createD3dmc();
});

try {
  for (const stream of streams) {
    const bytes = fs.readFileSync(stream);
    const served = path.join(workDir, 'bench-input.d3dmc');
    fs.copyFileSync(stream, served);
    console.log(`\n${path.relative(process.cwd(), stream)}: ${bytes.length} bytes`);
    console.log('                      native d3dmc-dec     node (wasm)          Chromium (wasm)');
    for (const withMd5 of [false, true]) {
      const nodeRun = await decodeTimes(d3dmc, bytes, repeats, withMd5);
      const pageRun = await page.evaluate(async ([repeats, withMd5]) => {
        const bytes = new Uint8Array(await (await fetch('work/bench-input.d3dmc')).arrayBuffer());
        return window.decodeTimes(window.d3dmc, bytes, repeats, withMd5);
      }, [repeats, withMd5]);
      const native = nativeSeconds(stream, withMd5);
      const rate = (s) => nodeRun.vertexFrames / s;
      const cell = (s) => `${(rate(s) / 1e6).toFixed(1).padStart(6)} M/s (${(native / s).toFixed(2)}x)`.padEnd(21);
      console.log(`${withMd5 ? 'decode + frame MD5' : 'decode only       '}    ${`${(rate(native) / 1e6).toFixed(1).padStart(6)} M/s`.padEnd(21)}${cell(nodeRun.seconds)}${cell(pageRun.seconds)}`);
    }
    console.log(`vertex-frames per second, medians of ${repeats}; (Nx): speed against native in this run`);
  }
} finally {
  await browser.close();
  server.close();
}
