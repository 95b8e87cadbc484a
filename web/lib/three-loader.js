// A three.js loader for d3dmc streams: the stream decoded by the WebAssembly decoder into a
// BufferGeometry whose position attribute a player updates at the stream's mesh times, or, for
// short clips, morph attributes with an AnimationClip for three's AnimationMixer.
//
//   import { D3dmcLoader } from './three-loader.js';
//   const animation = await new D3dmcLoader().loadAsync('anim.d3dmc');
//   const mesh = new THREE.Mesh(animation.geometry, material);
//   const player = animation.player();       // clock driven: player.update(clock.getDelta())
//   // or: const { geometry, clip } = animation.morphClip(); mixer.clipAction(clip).play();
import { AnimationClip, BufferAttribute, BufferGeometry, FileLoader, InterpolateDiscrete, Loader, NumberKeyframeTrack } from 'three';
import { createD3dmc } from './d3dmc.js';

let sharedDecoder = null;

export class D3dmcLoader extends Loader {
  constructor(manager) {
    super(manager);
    this.decoder = null;
    this.decodeOptions = {};
  }

  // A decoder made by createD3dmc() (by default one is made on first use and shared).
  setDecoder(decoder) {
    this.decoder = decoder;
    return this;
  }

  // Options of the decoder's open(): verify, start, level, checkHashes, computeMd5, octree.
  setDecodeOptions(options) {
    this.decodeOptions = options;
    return this;
  }

  load(url, onLoad, onProgress, onError) {
    const loader = new FileLoader(this.manager);
    loader.setPath(this.path);
    loader.setResponseType('arraybuffer');
    loader.setRequestHeader(this.requestHeader);
    loader.setWithCredentials(this.withCredentials);
    loader.load(url, (buffer) => {
      this.parse(buffer).then(onLoad, (error) => {
        if (onError) onError(error);
        else console.error(error);
        this.manager.itemError(url);
      });
    }, onProgress, onError);
  }

  // Decodes a whole stream (ArrayBuffer or Uint8Array) into a D3dmcAnimation.
  async parse(buffer) {
    const decoder = this.decoder || (sharedDecoder ||= createD3dmc());
    const d3dmc = await decoder;
    const stream = d3dmc.open(buffer, { lattice: false, ...this.decodeOptions, positions: true });
    try {
      const frames = [];
      for (let frame; (frame = stream.next()); ) frames.push(frame);
      if (frames.length === 0) throw new Error('the stream has no frames');
      const animation = new D3dmcAnimation(stream.info, frames);
      animation.meshUnitBytes = stream.meshUnitBytes();
      return animation;
    } finally {
      stream.close();
    }
  }
}

// The decoded frames of a stream and the geometry they play on.
export class D3dmcAnimation {
  constructor(info, frames) {
    this.info = info;
    this.frames = frames;  // { index, time, seconds, intra, positions, faces, ... } per frame
    this.meshUnitBytes = null;  // bytes of each mesh unit (header and CRC included), by the loader
    const t0 = frames[0].seconds;
    this.times = frames.map((frame) => frame.seconds - t0);  // seconds from the first frame
    // The last frame lasts as long as the one before it (or 1/30 s for a single frame).
    const last = frames.length > 1 ? this.times[frames.length - 1] - this.times[frames.length - 2] : 1 / 30;
    this.duration = this.times[frames.length - 1] + last;
    this.geometry = new BufferGeometry();
    this.geometry.name = 'd3dmc';
    this.current = -1;
    this.showFrame(0);
  }

  // The frame shown at t seconds from the first: the last one whose time is not after t.
  frameAt(t) {
    let lo = 0;
    let hi = this.times.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.times[mid] <= t) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  // Puts frame i's positions (and its faces, at a new group of meshes) in the geometry.
  showFrame(i) {
    const frame = this.frames[i];
    const geometry = this.geometry;
    const position = geometry.getAttribute('position');
    if (!position || position.count !== frame.vertexCount || geometry.userData.faces !== frame.faces) {
      geometry.setAttribute('position', new BufferAttribute(new Float32Array(frame.positions), 3));
      geometry.setIndex(new BufferAttribute(frame.faces, 1));
      geometry.userData.faces = frame.faces;
    } else {
      position.array.set(frame.positions);
      position.needsUpdate = true;
    }
    if (geometry.getAttribute('normal') || frame.faceCount > 0) geometry.computeVertexNormals();
    geometry.computeBoundingSphere();
    this.current = i;
    return frame;
  }

  // A clock-driven player: update(delta) advances, setTime(t) seeks; loops by default.
  player(options = {}) {
    return new D3dmcPlayer(this, options);
  }

  // Morph targets for three's AnimationMixer, when every frame has the first frame's
  // connectivity: a geometry whose morph attribute k is frame k, and a clip stepping through
  // them at the mesh times (a mesh using the geometry needs morphTargetInfluences: call
  // mesh.updateMorphTargets()).
  morphClip(name = 'd3dmc') {
    const first = this.frames[0];
    if (this.frames.some((frame) => frame.faces !== first.faces))
      throw new Error('the stream has more than one group of meshes with other connectivity: use player()');
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(new Float32Array(first.positions), 3));
    geometry.setIndex(new BufferAttribute(first.faces, 1));
    geometry.morphAttributes.position = this.frames.map((frame) => new BufferAttribute(frame.positions, 3));
    geometry.morphTargetsRelative = false;
    geometry.computeVertexNormals();
    const n = this.frames.length;
    const tracks = [];
    for (let k = 0; k < n; k++) {
      const values = this.times.map((_, i) => (i === k ? 1 : 0));
      const track = new NumberKeyframeTrack(`.morphTargetInfluences[${k}]`, this.times, values);
      track.setInterpolation(InterpolateDiscrete);  // a frame holds until the next mesh time
      tracks.push(track);
    }
    return { geometry, clip: new AnimationClip(name, this.duration, tracks) };
  }
}

export class D3dmcPlayer {
  constructor(animation, { loop = true, speed = 1 } = {}) {
    this.animation = animation;
    this.loop = loop;
    this.speed = speed;
    this.time = 0;
    this.playing = true;
    this.onFrame = null;  // called with (frame, index) when the shown frame changes
  }

  play() { this.playing = true; }
  pause() { this.playing = false; }

  // Advances by delta seconds (times speed) when playing; returns the frame index shown.
  update(delta) {
    if (this.playing) this.setTime(this.time + delta * this.speed);
    return this.animation.current;
  }

  setTime(t) {
    const d = this.animation.duration;
    if (this.loop) t = ((t % d) + d) % d;
    else if (t >= d) {
      t = d;
      this.playing = false;
    } else if (t < 0) t = 0;
    this.time = t;
    return this.show(this.animation.frameAt(t));
  }

  // Shows frame i (and moves the clock to its time).
  show(i) {
    const a = this.animation;
    if (i !== a.current) {
      const frame = a.showFrame(i);
      if (this.onFrame) this.onFrame(frame, i);
    }
    if (a.frameAt(this.time) !== i) this.time = a.times[i];
    return i;
  }
}
