// The d3dmc viewer: a stream (URL ?stream=..., a file input or a drop) decoded in the page by the
// WebAssembly decoder, played at its mesh times; optionally its original OBJ frames beside it
// with the decoded mesh coloured by vertex error; the P-mesh octree's cells by mode; bits per
// mesh. URL parameters: stream, original (a frame URL pattern with %d or %0Nd), originalStart
// (the number of the first frame, 0), autoplay (1), octree (1).
// window.viewer is the page's state, for tests and the console.
import { D3dmcLoader } from './three-loader.js';
import { createD3dmc } from './d3dmc.js';
import { ViewerScene, MODE_COLOURS } from './viewer-scene.js';
import { BitsChart } from './viewer-chart.js';
import { objPositions, naturalOrder } from './obj.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const status = (text) => { $('status').textContent = text; };

const viewer = {
  animation: null, player: null, scene: null, shown: [], error: null, name: '',
  play() { this.player.play(); last = performance.now(); updateButton(); },
  pause() { this.player.pause(); updateButton(); },
  seek(k) { this.player.show(k); frameChanged(); },
};
window.viewer = viewer;

const scene = new ViewerScene($('view'));
viewer.scene = scene;
const chart = new BitsChart($('chart'), (k) => viewer.seek(k));
const decoder = createD3dmc();
scene.controls.addEventListener('change', () => scene.render());

async function openStream(bytes, name) {
  status(`decoding ${name} ...`);
  const started = performance.now();
  const loader = new D3dmcLoader().setDecoder(decoder).setDecodeOptions({ computeMd5: true, octree: true });
  const animation = await loader.parse(bytes);
  const seconds = (performance.now() - started) / 1000;
  viewer.animation = animation;
  viewer.name = name;
  viewer.bytes = bytes.byteLength;
  viewer.player = animation.player();
  viewer.player.onFrame = (frame, k) => viewer.shown.push({ index: frame.index, k, at: performance.now() });
  if (params.get('autoplay') === '0') viewer.player.pause();
  scene.setAnimation(animation);
  const intra = animation.frames.map((frame) => frame.intra);
  const bits = animation.frames.map((_, k) => 8 * (animation.meshUnitBytes[k] || 0));
  chart.set(bits, intra);
  $('scrub').max = String(animation.frames.length - 1);
  showInfo(seconds);
  status('');
  frameChanged();
  updateButton();
}

function showInfo(seconds) {
  const a = viewer.animation;
  const i = a.info;
  const f = a.frames[0];
  const vertexFrames = a.frames.reduce((n, frame) => n + frame.vertexCount, 0);
  const tools = [i.spatialPrediction && 'spatial', i.temporalPrediction && 'temporal', i.meshLattice && 'mesh lattice'].filter(Boolean);
  $('info').innerHTML = `<b>${escapeHtml(viewer.name)}</b><br>
    version 1.${i.versionMinor}, ${a.frames.length} frames, ${f.vertexCount} vertices, ${f.faceCount} faces<br>
    ${viewer.bytes} bytes, ${((8 * viewer.bytes) / vertexFrames).toFixed(2)} bits per vertex per frame<br>
    ${(a.frames.length / a.duration).toFixed(1)} meshes per second (time scale ${i.timeScale})<br>
    lattice ${i.positionBits} bits, step ${i.latticeStep.toPrecision(4)}<br>
    tools: ${tools.length ? tools.join(', ') : 'none (version 1.0)'}<br>
    decoded in ${(seconds * 1000).toFixed(0)} ms, a first decode (the engine still compiling it; scripts/web.sh bench measures the speed)`;
}

function showLegend() {
  const counts = scene.leafCounts;
  const rows = Object.entries(MODE_COLOURS).map(([mode, colour]) =>
    `<div><span class="swatch" style="background:${colour}"></span>${mode}: ${counts[mode] || 0}</div>`).join('');
  const frame = viewer.animation.frames[viewer.animation.current];
  let html = `<p><b>octree cells of this P-mesh</b>${frame.intra ? ' (an I-mesh: none)' : ''}</p>${rows}`;
  if (scene.errors) {
    html += `<p><b>vertex error</b> (distance to the original)</p><div class="ramp"></div>
      <div>0 … ${scene.maxError.toPrecision(3)} (largest of the sequence)</div>
      <div>this frame: max ${Math.max(...scene.errors[viewer.animation.current]).toPrecision(3)}</div>`;
  }
  $('legend').innerHTML = html;
}

function frameChanged() {
  const a = viewer.animation;
  const k = a.current;
  const frame = a.frames[k];
  scene.update();
  chart.draw(k);
  $('scrub').value = String(k);
  $('frame-label').textContent = `frame ${frame.index} (${k + 1}/${a.frames.length}) ${frame.intra ? 'I' : 'P'}  t ${a.times[k].toFixed(3)} s`;
  showLegend();
}

function updateButton() {
  $('play').textContent = viewer.player && viewer.player.playing ? 'pause' : 'play';
}

let last = performance.now();
function tick(now) {
  const player = viewer.player;
  if (player && player.playing) {
    const before = viewer.animation.current;
    player.update(Math.min((now - last) / 1000, 0.25));
    if (viewer.animation.current !== before) frameChanged();
    if (!player.playing) updateButton();
  }
  last = now;
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);

async function openOriginal(files) {
  const a = viewer.animation;
  if (!a) throw new Error('open a stream first, then its original frames');
  if (files.length !== a.frames.length)
    throw new Error(`${files.length} original frames for a stream of ${a.frames.length} frames`);
  const positions = [];
  for (const [k, file] of files.entries()) {
    const p = objPositions(await file.text(), file.name);
    if (p.length !== 3 * a.frames[k].vertexCount)
      throw new Error(`${file.name} has ${p.length / 3} vertices, decoded frame ${a.frames[k].index} has ${a.frames[k].vertexCount}`);
    positions.push(p);
  }
  scene.setOriginal(positions);
  $('label-original').textContent = 'original';
  $('label-decoded').textContent = 'decoded, coloured by vertex error';
  frameChanged();
}

// Files as the URL pattern names them (%d or %0Nd for the frame number).
async function fetchOriginal(pattern, start, count) {
  const files = [];
  for (let k = 0; k < count; k++) {
    const url = pattern.replace(/%(0?)(\d*)d/, (_, zero, width) => String(start + k).padStart(Number(width) || 0, zero ? '0' : ' '));
    const response = await fetch(url);
    if (!response.ok) throw new Error(`cannot load ${url}: HTTP ${response.status}`);
    const text = await response.text();
    files.push({ name: url, text: async () => text });
  }
  return files;
}

function fail(error) {
  viewer.error = error;
  status(error.kind ? `the stream does not decode: ${error.kind}: ${error.message}` : String(error.message || error));
  console.error(error);
}

async function openFiles(fileList) {
  const files = [...fileList];
  const stream = files.find((f) => f.name.endsWith('.d3dmc'));
  const objs = naturalOrder(files.filter((f) => f.name.toLowerCase().endsWith('.obj')));
  if (!stream && objs.length === 0) throw new Error('drop a .d3dmc stream and, if you like, its original .obj frames');
  if (stream) await openStream(await stream.arrayBuffer(), stream.name);
  if (objs.length) await openOriginal(objs);
}

$('stream-file').addEventListener('change', (e) => openFiles(e.target.files).catch(fail));
$('original-files').addEventListener('change', (e) => openFiles(e.target.files).catch(fail));
document.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
document.addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  openFiles(e.dataTransfer.files).catch(fail);
});
$('play').addEventListener('click', () => (viewer.player.playing ? viewer.pause() : viewer.play()));
$('scrub').addEventListener('input', (e) => { viewer.pause(); viewer.seek(Number(e.target.value)); });
$('show-octree').checked = params.get('octree') !== '0';
scene.showOctree = $('show-octree').checked;
$('show-octree').addEventListener('change', (e) => { scene.showOctree = e.target.checked; frameChanged(); });
$('show-error').addEventListener('change', (e) => { scene.showError = e.target.checked; frameChanged(); });

function escapeHtml(text) {
  return text.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
}

viewer.ready = (async () => {
  const url = params.get('stream');
  if (!url) {
    status('open or drop a .d3dmc stream');
    return;
  }
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot load ${url}: HTTP ${response.status}`);
  await openStream(await response.arrayBuffer(), url.split('/').pop());
  const original = params.get('original');
  if (original) await openOriginal(await fetchOriginal(original, Number(params.get('originalStart') || 0), viewer.animation.frames.length));
})().catch(fail);
