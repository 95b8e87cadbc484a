// The three.js loader under node: a conformance stream into a BufferGeometry, played at its
// mesh times by the clock-driven player and by three's AnimationMixer over morph targets.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import test from 'node:test';
import { distDir, loadDist, sourceRoot } from '../tools/dist.mjs';

const { createD3dmc } = await loadDist();
const { D3dmcLoader } = await import(pathToFileURL(path.join(distDir, 'three-loader.js')).href);
const THREE = await import(pathToFileURL(path.join(distDir, 'node_modules/three/build/three.module.js')).href);
const streamPath = (name) => path.join(sourceRoot, 'conformance/streams', name, 'stream.d3dmc');

// The frames as the decoder gives them, to compare with.
async function reference(name) {
  const stream = (await createD3dmc()).open(fs.readFileSync(streamPath(name)));
  const frames = [...stream.frames()];
  return { info: stream.info, frames };
}

test('a stream loads into a BufferGeometry that the player steps at the mesh times', async () => {
  const { info, frames } = await reference('BASIC_A_1');
  const animation = await new D3dmcLoader().parse(fs.readFileSync(streamPath('BASIC_A_1')));
  assert.equal(animation.frames.length, 22);
  const geometry = animation.geometry;
  assert.equal(geometry.getAttribute('position').count, 290);
  assert.equal(geometry.getIndex().count, 3 * 576);
  assert.deepEqual(Array.from(geometry.getIndex().array), Array.from(frames[0].faces));
  assert.ok(geometry.getAttribute('normal'), 'normals are computed');
  // 30 meshes per second: frame k from k/30 s on.
  assert.equal(info.timeScale, 30);
  assert.ok(Math.abs(animation.duration - 22 / 30) < 1e-9);
  const player = animation.player();
  const shown = [];
  player.onFrame = (frame) => shown.push(frame.index);
  for (let k = 0; k < 22; k++) {
    player.setTime(k / 30 + 0.01);
    assert.equal(animation.current, k);
    assert.deepEqual(geometry.getAttribute('position').array, frames[k].positions, `frame ${k}`);
  }
  assert.deepEqual(shown, Array.from({ length: 21 }, (_, k) => k + 1));
  // The clock: 20 ms steps from the start reach frame 3 after 0.1 s; past the end it loops.
  player.setTime(0);
  for (let i = 0; i < 5; i++) player.update(0.02);
  assert.equal(animation.current, 3);
  player.update(22 / 30);
  assert.equal(animation.current, 3, 'one duration later, the same frame');
  player.pause();
  player.update(0.5);
  assert.equal(animation.current, 3, 'paused');
  player.loop = false;
  player.play();
  player.update(10);
  assert.equal(animation.current, 21);
  assert.equal(player.playing, false, 'without loop, playback stops at the end');
});

test('uneven mesh times are kept', async () => {
  const { info, frames } = await reference('TIME_A_1');
  const animation = await new D3dmcLoader().parse(fs.readFileSync(streamPath('TIME_A_1')));
  const times = frames.map((frame) => (frame.time - frames[0].time) / info.timeScale);
  assert.deepEqual(animation.times, times);
  const player = animation.player({ loop: false });
  for (let k = 1; k < times.length; k++) {
    const between = (times[k - 1] + times[k]) / 2;
    player.setTime(between);
    assert.equal(animation.current, k - 1, `between the times of frames ${k - 1} and ${k}`);
  }
});

test('a new group of meshes brings its own faces', async () => {
  const animation = await new D3dmcLoader().parse(fs.readFileSync(streamPath('GOM_A_1')));
  const intra = animation.frames.filter((frame) => frame.intra).map((frame) => frame.index);
  assert.deepEqual(intra, [0, 4, 8]);
  animation.player().show(5);
  assert.equal(animation.geometry.getIndex().array, animation.frames[5].faces);
  assert.throws(() => animation.morphClip(), /player/);
});

test('morph targets play in an AnimationMixer', async () => {
  const { frames } = await reference('BASIC_A_1');
  const animation = await new D3dmcLoader().parse(fs.readFileSync(streamPath('BASIC_A_1')));
  const { geometry, clip } = animation.morphClip();
  assert.equal(geometry.morphAttributes.position.length, 22);
  const mesh = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial());
  mesh.updateMorphTargets();
  const mixer = new THREE.AnimationMixer(mesh);
  mixer.clipAction(clip).play();
  for (const k of [0, 7, 21]) {
    mixer.setTime(k / 30 + 0.01);
    const influences = mesh.morphTargetInfluences;
    assert.equal(influences[k], 1, `frame ${k} is on`);
    assert.equal(influences.reduce((a, b) => a + b, 0), 1, 'and only it');
    assert.deepEqual(geometry.morphAttributes.position[k].array, frames[k].positions);
  }
});

test('a corrupt stream is an error naming its class', async () => {
  const bytes = fs.readFileSync(path.join(sourceRoot, 'conformance/reject/CRC_A_1/stream.d3dmc'));
  await assert.rejects(new D3dmcLoader().parse(bytes), { name: 'D3dmcError', kind: 'crc_mismatch' });
  const error = await new Promise((resolve) => new D3dmcLoader().load('file:///nonexistent.d3dmc', () => resolve(null), undefined, resolve));
  assert.ok(error, 'a missing file reaches onError');
});
