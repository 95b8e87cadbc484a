#!/usr/bin/env node
// Still images for the results page: for each sequence of the results (horse-gallop, faerie-md2,
// fox-walk from the shared sequences), the reference encoder's default stream shown by the viewer
// in headless Chromium — the decoded mesh coloured by its error against the input with the octree
// cells of a P-mesh, and without the cells — written to docs/images/web-SEQUENCE-VIEW.png, and
// a section linking them appended to docs/results.md (replaced when it is there).
//   node web/tools/stills.mjs      (scripts/web.sh stills)
import fs from 'node:fs';
import path from 'node:path';
import { launchChromium } from './chromium.mjs';
import { distDir, sourceRoot } from './dist.mjs';
import { encodeSequence, sharedData, sharedSequence } from './sequences.mjs';
import { startServer } from './serve.mjs';

const names = ['horse-gallop', 'faerie-md2', 'fox-walk'];
const sequences = names.map(sharedSequence).filter(Boolean);
if (sequences.length === 0) {
  console.error(`stills.mjs: the shared sequences are not in ${sharedData} (set D3DMC_SHARED_DATA): nothing to render`);
  process.exit(1);
}
const images = path.join(sourceRoot, 'docs/images');
fs.mkdirSync(images, { recursive: true });
const { server, url } = await startServer(distDir, 0, [['/shared/', sharedData]]);
const browser = await launchChromium();
const rows = [];
try {
  for (const sequence of sequences) {
    const stream = encodeSequence(sequence);
    const objs = fs.readdirSync(sequence.folder).filter((f) => f.endsWith('.obj'))
      .sort((a, b) => a.localeCompare(b, undefined, { numeric: true }));
    const match = /^(.*?)(\d+)(\.obj)$/.exec(objs[0]);
    if (!match) throw new Error(`${sequence.folder}: frame names without a number`);
    const pattern = `shared/${sequence.name}/${match[1]}%0${match[2].length}d${match[3]}`;
    const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
    await page.goto(`${url}index.html?autoplay=0&stream=work/${path.basename(stream)}` +
      `&original=${encodeURIComponent(pattern)}&originalStart=${Number(match[2])}`);
    await page.waitForFunction(() => window.viewer && window.viewer.ready, null, { timeout: 60000 });
    await page.evaluate(() => window.viewer.ready);
    const error = await page.evaluate(() => window.viewer.error && String(window.viewer.error.message || window.viewer.error));
    if (error) throw new Error(`${sequence.name}: ${error}`);
    const frames = await page.evaluate(() => window.viewer.animation.frames.length);
    const k = Math.floor(frames / 2);
    const shots = [];
    for (const [view, octree] of [['cells', true], ['error', false]]) {
      await page.evaluate(([k, octree]) => {
        window.viewer.scene.showOctree = octree;
        document.getElementById('show-octree').checked = octree;
        window.viewer.seek(k);
      }, [k, octree]);
      const file = `web-${sequence.name}-${view}.png`;
      await page.screenshot({ path: path.join(images, file) });
      shots.push(file);
      console.log(`wrote docs/images/${file}`);
    }
    rows.push({ name: sequence.name, frame: k, shots });
    await page.close();
  }
} finally {
  await browser.close();
  server.close();
}

const marker = '## Still images';
const section = [marker, '',
  'The reference encoder\'s default stream of each sequence in the viewer (`web/`, made by `scripts/web.sh stills`):',
  'the input on the left, the decoded mesh on the right coloured by each vertex\'s distance to it, the cells of',
  'the middle P-mesh\'s octree by mode, and the bits of every mesh.', '',
  ...rows.flatMap((r) => [`${r.name}, frame ${r.frame}:`, '', ...r.shots.map((f) => `![${r.name}](images/${f})`), '']),
].join('\n');
const page = path.join(sourceRoot, 'docs/results.md');
const text = fs.existsSync(page) ? fs.readFileSync(page, 'utf8') : '';
const at = text.indexOf(marker);
fs.writeFileSync(page, `${(at >= 0 ? text.slice(0, at) : `${text.trimEnd()}\n\n`)}${section}`);
console.log('linked them from docs/results.md');
