// The sequences the benchmark, the viewer test and the stills encode: horse-gallop from the
// shared sequences ($D3DMC_SHARED_DATA, else ../shared/data beside the source tree), or the
// bundled fox-walk where they are absent.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { sourceRoot } from './dist.mjs';
import { workDir } from './serve.mjs';

export const sharedData = process.env.D3DMC_SHARED_DATA ? path.resolve(process.env.D3DMC_SHARED_DATA)
  : path.resolve(sourceRoot, '../shared/data');

export function sharedSequence(name) {
  const folder = path.join(sharedData, name);
  return fs.existsSync(folder) ? { name, folder, note: `shared sequence ${name}` } : null;
}

export function defaultSequence() {
  return sharedSequence('horse-gallop') ||
    { name: 'fox-walk', folder: path.join(sourceRoot, 'samples/fox-walk'), note: 'the shared sequences are absent: the bundled sample' };
}

// Encodes the sequence with the reference encoder's defaults into build/web/work/NAME.d3dmc
// (once: kept while it is newer than the encoder).
export function encodeSequence(sequence, extraArgs = []) {
  const encoder = path.join(sourceRoot, 'build/encoder/d3dmc-enc');
  if (!fs.existsSync(encoder)) throw new Error(`${encoder} is missing: run scripts/d3dmc.sh build first`);
  fs.mkdirSync(workDir, { recursive: true });
  const out = path.join(workDir, `${sequence.name}.d3dmc`);
  if (fs.existsSync(out) && fs.statSync(out).mtimeMs > fs.statSync(encoder).mtimeMs) return out;
  execFileSync(encoder, [sequence.folder, '-o', out, '-q', '-y', ...extraArgs], { stdio: ['ignore', 'inherit', 'inherit'] });
  return out;
}
