// The 3D view of the viewer: the original frames (when given) and the decoded ones side by side,
// the decoded mesh coloured by each vertex's distance to the original, and the cells of the
// P-mesh's octree drawn over it, coloured by their mode.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const MODE_COLOURS = { zero: '#8a8f98', direct: '#e4463a', mean: '#3ac46a', trilinear: '#4686fb', predicted: '#f0a030' };
const MODE_NAMES = { '-1': 'zero', 0: 'direct', 1: 'mean', 2: 'trilinear', 3: 'predicted' };

// A turbo-like ramp from 0 (dark blue) to 1 (dark red).
const RAMP = ['#30123b', '#4686fb', '#1ae4b6', '#a2fc3c', '#faba39', '#e4460a', '#7a0403'].map((c) => new THREE.Color(c));
export function rampColour(t, out) {
  const x = Math.min(Math.max(t, 0), 1) * (RAMP.length - 1);
  const i = Math.min(Math.floor(x), RAMP.length - 2);
  return out.copy(RAMP[i]).lerp(RAMP[i + 1], x - i);
}

// The 12 edges of a cube as pairs of corners, a corner k being (k & 1, k >> 1 & 1, k >> 2 & 1).
const EDGES = [0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7];

export class ViewerScene {
  constructor(container) {
    this.container = container;
    // Antialiasing off: software WebGL (no GPU) draws the cells' many lines much faster without it.
    this.renderer = new THREE.WebGLRenderer({ antialias: false });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color('#1d1f23');
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.scene.add(new THREE.HemisphereLight('#ffffff', '#404040', 2.2));
    const sun = new THREE.DirectionalLight('#ffffff', 1.6);
    sun.position.set(1, 2, 3);
    this.scene.add(sun);
    this.decodedGroup = new THREE.Group();
    this.originalGroup = new THREE.Group();
    this.scene.add(this.decodedGroup, this.originalGroup);
    this.showOctree = true;
    this.showError = true;
    this.original = null;  // Float32Array positions per frame
    this.errors = null;    // Float32Array vertex errors per frame
    this.maxError = 0;
    this.leafCounts = {};
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(this.container.clientWidth, 1);
    const h = Math.max(this.container.clientHeight, 1);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  setAnimation(animation) {
    this.animation = animation;
    this.decodedGroup.clear();
    const geometry = animation.geometry;
    this.decodedMaterial = new THREE.MeshStandardMaterial({ color: '#c8ccd2', roughness: 0.7, side: THREE.DoubleSide, flatShading: false });
    this.decodedMesh = geometry.getIndex() && geometry.getIndex().count > 0
      ? new THREE.Mesh(geometry, this.decodedMaterial)
      : new THREE.Points(geometry, new THREE.PointsMaterial({ size: 3, sizeAttenuation: false, vertexColors: false }));
    this.octreeLines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ vertexColors: true }));
    this.decodedGroup.add(this.decodedMesh, this.octreeLines);
    this.setOriginal(null);
  }

  // positions: one Float32Array per frame (the OBJ files, in order), or null.
  setOriginal(positions) {
    const a = this.animation;
    this.original = positions;
    this.originalGroup.clear();
    this.errors = null;
    this.maxError = 0;
    if (positions) {
      this.errors = a.frames.map((frame, k) => {
        const p = positions[k];
        const q = frame.positions;
        const e = new Float32Array(frame.vertexCount);
        for (let v = 0; v < e.length; v++) {
          const dx = p[3 * v] - q[3 * v], dy = p[3 * v + 1] - q[3 * v + 1], dz = p[3 * v + 2] - q[3 * v + 2];
          e[v] = Math.sqrt(dx * dx + dy * dy + dz * dz);
          if (e[v] > this.maxError) this.maxError = e[v];
        }
        return e;
      });
      this.originalGeometry = new THREE.BufferGeometry();
      this.originalGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(positions[0]), 3));
      this.originalGeometry.setIndex(new THREE.BufferAttribute(a.frames[0].faces, 1));
      this.originalMesh = new THREE.Mesh(this.originalGeometry, new THREE.MeshStandardMaterial({ color: '#c8ccd2', roughness: 0.7, side: THREE.DoubleSide }));
      this.originalGroup.add(this.originalMesh);
    }
    this.layout();
    this.update();
  }

  // Original on the left, decoded on the right, a tenth of the width apart; the camera frames both.
  layout() {
    const box = new THREE.Box3().setFromBufferAttribute(this.animation.geometry.getAttribute('position'));
    const size = box.getSize(new THREE.Vector3());
    const centre = box.getCenter(new THREE.Vector3());
    const shift = this.original ? (size.x * 1.1) / 2 : 0;
    this.decodedGroup.position.set(shift, 0, 0);
    this.originalGroup.position.set(-shift, 0, 0);
    const radius = Math.max(size.length() / 2, 1e-6) * (this.original ? 1.6 : 1);
    this.controls.target.copy(centre);
    this.camera.near = radius / 100;
    this.camera.far = radius * 100;
    this.camera.position.copy(centre).add(new THREE.Vector3(0, radius * 0.3, radius * 3.2));
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  // After the animation shows another frame: original positions, error colours, octree cells.
  update() {
    const a = this.animation;
    if (!a) return;
    const k = a.current;
    const frame = a.frames[k];
    const geometry = a.geometry;
    if (this.original && this.originalGeometry) {
      const attribute = this.originalGeometry.getAttribute('position');
      attribute.array.set(this.original[k]);
      attribute.needsUpdate = true;
      this.originalGeometry.computeVertexNormals();
    }
    if (this.errors && this.showError) {
      let colours = geometry.getAttribute('color');
      if (!colours || colours.count !== frame.vertexCount) {
        colours = new THREE.BufferAttribute(new Float32Array(3 * frame.vertexCount), 3);
        geometry.setAttribute('color', colours);
      }
      const c = new THREE.Color();
      const e = this.errors[k];
      for (let v = 0; v < e.length; v++) {
        rampColour(this.maxError > 0 ? e[v] / this.maxError : 0, c);
        colours.setXYZ(v, c.r, c.g, c.b);
      }
      colours.needsUpdate = true;
      this.decodedMaterial.vertexColors = true;
    } else {
      this.decodedMaterial.vertexColors = false;
    }
    this.decodedMaterial.needsUpdate = true;
    this.updateOctree(frame);
    this.render();
  }

  // The cells' edges into arrays kept from frame to frame (grown when a frame has more cells).
  updateOctree(frame) {
    const leaves = frame.leaves;
    this.leafCounts = {};
    const lines = this.octreeLines;
    const count = leaves ? leaves.length / 8 : 0;
    for (let i = 0; i < count; i++) this.countLeaf(leaves[8 * i + 6]);
    lines.visible = this.showOctree && count > 0;
    if (!lines.visible) return;
    let positions = lines.geometry.getAttribute('position');
    if (!positions || positions.count < 24 * count) {
      lines.geometry.dispose();
      lines.geometry = new THREE.BufferGeometry();
      positions = new THREE.BufferAttribute(new Float32Array(72 * count), 3);
      lines.geometry.setAttribute('position', positions);
      lines.geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(72 * count), 3));
    }
    const p = positions.array;
    const colourAttribute = lines.geometry.getAttribute('color');
    const c = colourAttribute.array;
    const { latticeOrigin: o, latticeStep: step } = this.animation.info;
    const rgb = this.modeRgb || (this.modeRgb = Object.fromEntries(Object.entries(MODE_NAMES).map(([mode, name]) => {
      const colour = new THREE.Color(MODE_COLOURS[name]);
      return [mode, [colour.r, colour.g, colour.b]];
    })));
    let at = 0;
    for (let i = 0; i < count; i++) {
      const leaf = 8 * i;
      const side = 2 ** leaves[leaf + 5] * step;
      const x = o[0] + step * leaves[leaf + 2], y = o[1] + step * leaves[leaf + 3], z = o[2] + step * leaves[leaf + 4];
      const [r, g, b] = rgb[leaves[leaf + 6]];
      for (let e = 0; e < 24; e++) {
        const k = EDGES[e];
        p[at] = x + (k & 1) * side;
        p[at + 1] = y + ((k >> 1) & 1) * side;
        p[at + 2] = z + ((k >> 2) & 1) * side;
        c[at] = r;
        c[at + 1] = g;
        c[at + 2] = b;
        at += 3;
      }
    }
    lines.geometry.setDrawRange(0, 24 * count);
    positions.needsUpdate = true;
    colourAttribute.needsUpdate = true;
    lines.geometry.computeBoundingSphere();
  }

  countLeaf(mode) {
    const name = MODE_NAMES[mode];
    this.leafCounts[name] = (this.leafCounts[name] || 0) + 1;
    return name;
  }

  render() {
    if (this.animation) this.renderer.render(this.scene, this.camera);
  }
}
