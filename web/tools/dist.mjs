// Where the built module is: $D3DMC_WEB_DIST, else build/web/dist of the source tree.
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const sourceRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const distDir = process.env.D3DMC_WEB_DIST ? path.resolve(process.env.D3DMC_WEB_DIST)
  : path.join(sourceRoot, 'build/web/dist');

export async function loadDist() {
  const url = (name) => pathToFileURL(path.join(distDir, name)).href;
  try {
    return { ...(await import(url('d3dmc.js'))), ...(await import(url('canonical.js'))) };
  } catch (error) {
    throw new Error(`cannot load the WebAssembly decoder from ${distDir} (scripts/web.sh build): ${error.message}`);
  }
}
