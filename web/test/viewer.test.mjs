// The viewer in headless Chromium: a conformance stream decoded in the page to its expected frame
// hashes, played at its mesh times, compared with its original frames, and screenshots under
// build/web/screenshots/; then horse-gallop (the shared sequence; the bundled sample where it is
// absent), encoded here, played at its frame rate.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import test from 'node:test';
import { launchChromium } from '../tools/chromium.mjs';
import { distDir, sourceRoot } from '../tools/dist.mjs';
import { defaultSequence, encodeSequence } from '../tools/sequences.mjs';
import { startServer } from '../tools/serve.mjs';

const shots = path.join(sourceRoot, 'build/web/screenshots');
fs.mkdirSync(shots, { recursive: true });
const { server, url } = await startServer(distDir);
const browser = await launchChromium();
test.after(async () => {
  await browser.close();
  server.close();
});

async function openViewer(query) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const messages = [];
  page.on('pageerror', (error) => messages.push(String(error)));
  page.on('console', (message) => { if (message.type() === 'error') messages.push(message.text()); });
  await page.goto(`${url}index.html?${query}`);
  await page.waitForFunction(() => window.viewer && window.viewer.ready, null, { timeout: 60000 });
  await page.evaluate(() => window.viewer.ready);
  const error = await page.evaluate(() => window.viewer.error && String(window.viewer.error.message || window.viewer.error));
  assert.equal(error, null, `the viewer reports: ${error}`);
  return { page, messages };
}

test('a conformance stream decodes in the page to its expected hashes, plays and compares', async () => {
  const { page, messages } = await openViewer('stream=conformance/streams/BASIC_A_1/stream.d3dmc&autoplay=0' +
    '&original=samples/fox-walk/frame_%254d.obj'.replace('%254d', '%2504d'));
  const expected = fs.readFileSync(path.join(sourceRoot, 'conformance/streams/BASIC_A_1/expected.md5'), 'utf8')
    .trim().split('\n').filter((line) => line.startsWith('frame '));
  const hashes = await page.evaluate(() => window.viewer.animation.frames.map((f) => `frame ${f.index} ${f.md5}`));
  assert.deepEqual(hashes, expected);

  // Bits per mesh from the stream's units, octree leaves for every P-mesh.
  const summary = await page.evaluate(() => {
    const a = window.viewer.animation;
    return { units: Array.from(a.meshUnitBytes), leaves: a.frames.map((f) => f.leaves.length / 8), bytes: window.viewer.bytes };
  });
  assert.equal(summary.units.length, 22);
  assert.ok(summary.units.reduce((a, b) => a + b, 0) < summary.bytes);
  assert.equal(summary.leaves[0], 0, 'an I-mesh has no octree');
  assert.ok(summary.leaves.slice(1).every((n) => n > 0), 'every P-mesh has leaves');

  // The original beside it: per-vertex errors within the lattice's rounding and the coder's.
  const errors = await page.evaluate(() => {
    const s = window.viewer.scene;
    return { max: s.maxError, step: window.viewer.animation.info.latticeStep, frame0: Math.max(...s.errors[0]) };
  });
  assert.ok(errors.max > 0, 'a lossy stream differs from its input');
  assert.ok(errors.frame0 <= errors.step, `the I-mesh is within a lattice step (${errors.frame0} > ${errors.step})`);
  assert.ok(errors.max < 50 * errors.step, `errors stay small (${errors.max})`);

  // Seek to a P-mesh, show its cells, screenshot.
  await page.evaluate(() => window.viewer.seek(5));
  await page.screenshot({ path: path.join(shots, 'viewer-BASIC_A_1-frame5.png') });
  const label = await page.textContent('#frame-label');
  assert.match(label, /^frame 5 /);
  const legend = await page.textContent('#legend');
  assert.match(legend, /direct: \d+/);

  // Play: the frame shown follows the clock at the mesh times (1/30 s apart); on a busy machine
  // a late animation frame may skip a mesh, never show one early or out of order.
  await page.evaluate(() => { window.viewer.seek(0); window.viewer.shown.length = 0; window.viewer.play(); });
  await page.waitForTimeout(1000);
  const shown = await page.evaluate(() => { window.viewer.pause(); return window.viewer.shown; });
  assert.ok(shown.length >= 11, `frames shown in 1 s: ${shown.length} of 30`);
  let elapsedFrames = 0;
  for (let i = 1; i < shown.length; i++) {
    const step = (shown[i].k - shown[i - 1].k + 22) % 22;
    assert.ok(step >= 1, 'forward');
    elapsedFrames += step;
    const clock = (shown[i].at - shown[0].at) / 1000;
    assert.ok(Math.abs(clock - elapsedFrames / 30) < 0.1, `frame ${shown[i].k} shown at ${clock.toFixed(3)} s, its time ${(elapsedFrames / 30).toFixed(3)} s`);
  }
  assert.deepEqual(messages, []);
  await page.close();
});

test('a corrupt stream is a clear message in the page', async () => {
  const page = await browser.newPage();
  await page.goto(`${url}index.html?stream=conformance/reject/CRC_A_1/stream.d3dmc`);
  await page.waitForFunction(() => window.viewer && window.viewer.error, null, { timeout: 30000 });
  assert.match(await page.textContent('#status'), /crc_mismatch/);
  await page.close();
});

// Without the octree's cells: software WebGL (headless, no GPU) takes tens of milliseconds to
// draw their lines; the mesh itself, decoded and coloured, is what must keep the frame rate.
test('horse-gallop plays in order, its frame cost and rate printed', async () => {
  const sequence = defaultSequence();
  const stream = encodeSequence(sequence);
  const { page, messages } = await openViewer(`stream=work/${path.basename(stream)}&autoplay=0&octree=0`);
  const info = await page.evaluate(() => {
    const a = window.viewer.animation;
    return { frames: a.frames.length, fps: a.frames.length / a.duration, vertices: a.frames[0].vertexCount };
  });
  // What a frame costs the page: the positions into the geometry, normals, error colours, and
  // drawing it (to the end of the GPU's work).
  const cost = await page.evaluate(() => {
    const { animation, scene } = window.viewer;
    const gl = scene.renderer.getContext();
    const times = [];
    for (let k = 0; k < animation.frames.length; k++) {
      const start = performance.now();
      animation.showFrame(k);
      scene.update();
      gl.finish();
      times.push(performance.now() - start);
    }
    times.sort((a, b) => a - b);
    return times[times.length >> 1];
  });
  await page.evaluate(() => { window.viewer.seek(0); window.viewer.shown.length = 0; window.viewer.play(); });
  await page.waitForTimeout(3000);
  const shown = await page.evaluate(() => { window.viewer.pause(); return window.viewer.shown; });
  const seconds = (shown[shown.length - 1].at - shown[0].at) / 1000;
  const rate = (shown.length - 1) / seconds;
  const skipped = shown.filter((s, i) => i > 0 && s.k !== (shown[i - 1].k + 1) % info.frames).length;
  console.log(`${sequence.name}: ${info.vertices} vertices x ${info.frames} frames at ${info.fps.toFixed(1)} meshes/s: ` +
    `a frame costs ${cost.toFixed(1)} ms (median); played ${rate.toFixed(1)} frames/s, ${skipped} of ${shown.length} skipped`);
  await page.screenshot({ path: path.join(shots, `viewer-${sequence.name}.png`) });
  // The figures above depend on what else the machine runs, so they are printed, not asserted
  // (speed belongs to the benchmark, scripts/web.sh bench). What is asserted: playback moves on,
  // every frame shown comes after the one before it (frames late for the clock are skipped,
  // none is shown out of order) and the page reports no error.
  assert.ok(shown.length >= 2, `playback showed ${shown.length} frames in 3 s`);
  for (let i = 1; i < shown.length; i++) {
    const step = (shown[i].k - shown[i - 1].k + info.frames) % info.frames;
    assert.ok(step >= 1, `frame ${shown[i].k} shown after frame ${shown[i - 1].k}`);
  }
  assert.deepEqual(messages, []);
  await page.close();
});
