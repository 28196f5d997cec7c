// The 3D view: markers, sticks, trails, force plates and their ground
// reaction arrows, in the lab frame of the file with its vertical axis up.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export const MARKER_COLOUR = 0xff8c1a;
const SELECTED_COLOUR = 0x4fc3ff;
const OTHER_COLOUR = 0xb070ff;
const PLATE_COLOUR = 0x8fd3ff;
const FORCE_COLOUR = 0xffee33;

// The lab axis that points up: POINT:Y_SCREEN when given ("+Z", "-Y"),
// else the axis across which the plate corners do not spread (the floor),
// else Z (the common convention).
export function verticalAxis(trial) {
  const p = trial.param('POINT:Y_SCREEN');
  const s = p && p.type === 'char' && p.values[0] ? p.values[0].trim().toUpperCase() : '';
  const m = /^([+-]?)([XYZ])$/.exec(s);
  if (m) {
    const v = [0, 0, 0];
    v['XYZ'.indexOf(m[2])] = m[1] === '-' ? -1 : 1;
    return v;
  }
  const corners = trial.plates.filter((pl) => pl.corners).flatMap((pl) => pl.corners);
  if (corners.length >= 4) {
    const spread = [0, 1, 2].map((a) => {
      const vals = corners.map((c) => c[a]);
      return Math.max(...vals) - Math.min(...vals);
    });
    const a = spread.indexOf(Math.min(...spread));
    if (spread[a] < 0.2 * Math.max(...spread)) {
      const v = [0, 0, 0];
      v[a] = 1;
      return v;
    }
  }
  return [0, 0, 1];
}

// Metres in the file's length unit (POINT:UNITS).
export function unitsPerMetre(unit) {
  const u = (unit || '').trim().toLowerCase();
  if (u === 'm') return 1;
  if (u === 'cm') return 100;
  return 1000;
}

const Y_AXIS = new THREE.Vector3(0, 1, 0);

// A solid arrow along +Y of unit length (scaled along Y to the force):
// shaft and head, the head a fixed share of the length.
function forceArrow(metre) {
  const material = new THREE.MeshBasicMaterial({ color: FORCE_COLOUR });
  const shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.006 * metre, 0.006 * metre, 0.85, 8), material);
  shaft.position.y = 0.425;
  const head = new THREE.Mesh(new THREE.ConeGeometry(0.018 * metre, 0.15, 12), material);
  head.position.y = 0.925;
  const g = new THREE.Group();
  g.add(shaft, head);
  return g;
}

// Line segments whose vertex buffer is reused from frame to frame (grown
// when a frame needs more vertices).
function lineBuffer(vertices) {
  const g = new THREE.BufferGeometry();
  const a = new THREE.BufferAttribute(new Float32Array(Math.max(vertices, 2) * 3), 3);
  a.setUsage(THREE.DynamicDrawUsage);
  g.setAttribute('position', a);
  g.setDrawRange(0, 0);
  return g;
}

function setLines(lines, pos) {
  let a = lines.geometry.getAttribute('position');
  if (a.array.length < pos.length) {
    lines.geometry.dispose();
    lines.geometry = lineBuffer(pos.length / 3 * 2);
    a = lines.geometry.getAttribute('position');
  }
  a.array.set(pos);
  a.clearUpdateRanges?.();
  a.addUpdateRange?.(0, pos.length);
  a.needsUpdate = true;
  lines.geometry.setDrawRange(0, pos.length / 3);
}

export class Scene {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: false });
    this.renderer.setPixelRatio(1);
    this.renderer.setClearColor(0x1d2025);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 1, 1e6);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => { this.render(); this.onCamera?.(); });
    this.raycaster = new THREE.Raycaster();
    this.root = new THREE.Group();
    this.scene.add(this.root);
    this.frameTimes = [];
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = this.container.clientWidth || 1, h = this.container.clientHeight || 1;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
    this.onCamera?.();
  }

  clear() {
    for (const child of [...this.root.children]) {
      this.root.remove(child);
      child.traverse((o) => { o.geometry?.dispose(); o.material?.dispose?.(); });
    }
  }

  // Everything that does not change with the frame.
  load(trial, options) {
    this.clear();
    this.trial = trial;
    this.options = options;
    const up = verticalAxis(trial);
    this.up = new THREE.Vector3(...up);
    this.camera.up.copy(this.up);
    this.metre = unitsPerMetre(trial.points.unit);
    const n = trial.info.points;
    this.nPoints = n;
    this.radius = 0.014 * this.metre;

    const sphere = new THREE.SphereGeometry(1, 12, 8);
    this.markers = new THREE.InstancedMesh(sphere, new THREE.MeshBasicMaterial(), Math.max(n, 1));
    this.markers.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    this.markers.frustumCulled = false;
    for (let i = 0; i < n; i++) {
      const colour = trial.points.kinds[i] === 'marker' ? MARKER_COLOUR : OTHER_COLOUR;
      this.markers.setColorAt(i, new THREE.Color(colour));
    }
    this.root.add(this.markers);
    this.highlighted = -1;

    this.sticks = new THREE.LineSegments(lineBuffer(2 * Math.max(n, 1) * 4),
      new THREE.LineBasicMaterial({ color: 0xcccccc }));
    this.sticks.frustumCulled = false;
    this.root.add(this.sticks);
    this.trails = new THREE.LineSegments(lineBuffer(0),
      new THREE.LineBasicMaterial({ color: SELECTED_COLOUR, transparent: true, opacity: 0.7 }));
    this.trails.frustumCulled = false;
    this.root.add(this.trails);

    this.addFloor(trial);
    this.addPlates(trial);
    this.fitCamera(trial);
  }

  bounds(trial) {
    const box = new THREE.Box3();
    const d = trial.points.data;
    const n = this.nPoints, frames = trial.info.frames;
    const step = Math.max(1, Math.floor(frames / 50));
    const v = new THREE.Vector3();
    for (let f = 0; f < frames; f += step) {
      for (let i = 0; i < n; i++) {
        if (trial.points.kinds[i] !== 'marker') continue;
        const o = (f * n + i) * 3;
        if (Number.isNaN(d[o])) continue;
        box.expandByPoint(v.set(d[o], d[o + 1], d[o + 2]));
      }
    }
    for (const p of trial.plates) if (p.corners) for (const c of p.corners) box.expandByPoint(v.set(...c));
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, 0).multiplyScalar(this.metre), new THREE.Vector3(1, 1, 1).multiplyScalar(this.metre));
    return box;
  }

  addFloor(trial) {
    const box = this.bounds(trial);
    this.box = box;
    const size = box.getSize(new THREE.Vector3());
    const span = Math.max(2 * this.metre, Math.ceil((Math.max(size.x, size.y, size.z) * 1.4) / this.metre) * this.metre);
    const grid = new THREE.GridHelper(span, Math.round(span / this.metre) * 2, 0x555b66, 0x3a3f47);
    // GridHelper lies in XZ (normal +Y): turn +Y onto the file's up axis
    grid.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), this.up);
    const centre = box.getCenter(new THREE.Vector3());
    centre.sub(this.up.clone().multiplyScalar(centre.dot(this.up)));
    grid.position.copy(centre);
    this.root.add(grid);
    const axes = new THREE.AxesHelper(0.3 * this.metre);
    this.root.add(axes);
  }

  addPlates(trial) {
    this.plateArrows = [];
    for (const p of trial.plates) {
      if (!p.corners) { this.plateArrows.push(null); continue; }
      const pts = p.corners.map((c) => new THREE.Vector3(...c));
      const outline = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: PLATE_COLOUR }));
      this.root.add(outline);
      const arrow = forceArrow(this.metre);
      arrow.visible = false;
      this.root.add(arrow);
      this.plateArrows.push(arrow);
    }
  }

  fitCamera(trial) {
    const box = this.box;
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length() || this.metre;
    // look from the side (perpendicular to the longest horizontal extent), a little above
    const s = box.getSize(new THREE.Vector3());
    const horiz = [0, 1, 2].filter((a) => Math.abs(this.up.getComponent(a)) < 0.5);
    const long = s.getComponent(horiz[0]) >= s.getComponent(horiz[1]) ? horiz[0] : horiz[1];
    const side = horiz[0] === long ? horiz[1] : horiz[0];
    const dir = new THREE.Vector3();
    dir.setComponent(side, -1);
    dir.addScaledVector(this.up, 0.45).normalize();
    this.camera.near = size / 1000;
    this.camera.far = size * 100;
    this.camera.position.copy(centre).addScaledVector(dir, size * 0.9);
    this.controls.target.copy(centre);
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  // Colours point i as selected (-1: none), the previous one back to its kind's.
  highlight(i) {
    const kinds = this.trial.points.kinds;
    const colour = (k) => new THREE.Color(kinds[k] === 'marker' ? MARKER_COLOUR : OTHER_COLOUR);
    if (this.highlighted >= 0) this.markers.setColorAt(this.highlighted, colour(this.highlighted));
    if (i >= 0) this.markers.setColorAt(i, new THREE.Color(SELECTED_COLOUR));
    this.highlighted = i;
    if (this.markers.instanceColor) this.markers.instanceColor.needsUpdate = true;
  }

  // Draws frame index f (0-based) of the loaded trial.
  setFrame(f, view) {
    const t0 = performance.now();
    const trial = this.trial;
    const n = this.nPoints;
    const d = trial.points.data;
    const m = new THREE.Matrix4();
    const r = this.radius;
    const visible = view.visible;
    for (let i = 0; i < n; i++) {
      const o = (f * n + i) * 3;
      if (!visible[i] || Number.isNaN(d[o])) {
        m.makeScale(0, 0, 0);
      } else {
        const s = i === view.selected ? r * 1.5 : r;
        m.makeScale(s, s, s).setPosition(d[o], d[o + 1], d[o + 2]);
      }
      this.markers.setMatrixAt(i, m);
    }
    this.markers.count = n;
    this.markers.instanceMatrix.needsUpdate = true;
    // picking tests the instances' bounds first: computed again when needed
    this.markers.boundingSphere = null;
    this.markers.boundingBox = null;
    this.updateSticks(f, view);
    this.updateTrails(f, view);
    this.updatePlates(f, view);
    this.render();
    this.frameTimes.push(performance.now() - t0);
    if (this.frameTimes.length > 1000) this.frameTimes.shift();
  }

  updateSticks(f, view) {
    const d = this.trial.points.data, n = this.nPoints;
    const pos = [];
    if (view.showSticks) {
      for (const [a, b] of view.links) {
        const oa = (f * n + a) * 3, ob = (f * n + b) * 3;
        if (!view.visible[a] || !view.visible[b] || Number.isNaN(d[oa]) || Number.isNaN(d[ob])) continue;
        pos.push(d[oa], d[oa + 1], d[oa + 2], d[ob], d[ob + 1], d[ob + 2]);
      }
    }
    setLines(this.sticks, pos);
  }

  updateTrails(f, view) {
    const d = this.trial.points.data, n = this.nPoints, frames = this.trial.info.frames;
    const pos = [];
    for (const i of view.trailed) {
      const lo = Math.max(0, f - view.trailLength), hi = Math.min(frames - 1, f + view.trailLength);
      for (let k = lo; k < hi; k++) {
        const oa = (k * n + i) * 3, ob = ((k + 1) * n + i) * 3;
        if (Number.isNaN(d[oa]) || Number.isNaN(d[ob])) continue;
        pos.push(d[oa], d[oa + 1], d[oa + 2], d[ob], d[ob + 1], d[ob + 2]);
      }
    }
    setLines(this.trails, pos);
  }

  updatePlates(f, view) {
    const scale = this.metre / 1000; // 1000 N: one metre
    this.trial.plates.forEach((p, k) => {
      const arrow = this.plateArrows[k];
      if (!arrow) return;
      const fo = p.forces;
      if (!fo || !view.showForces) { arrow.visible = false; return; }
      const o = f * 3;
      const cop = [fo.cop[o], fo.cop[o + 1], fo.cop[o + 2]];
      const force = new THREE.Vector3(fo.force[o], fo.force[o + 1], fo.force[o + 2]);
      const len = force.length();
      if (Number.isNaN(cop[0]) || !(len > 0)) { arrow.visible = false; return; }
      arrow.visible = true;
      arrow.position.set(...cop);
      arrow.quaternion.setFromUnitVectors(Y_AXIS, force.clone().normalize());
      arrow.scale.set(1, Math.max(len * scale, 0.02 * this.metre), 1);
    });
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  // Screen position (CSS pixels in the canvas) of a lab point; null behind the camera.
  project(x, y, z) {
    const v = new THREE.Vector3(x, y, z).project(this.camera);
    if (v.z < -1 || v.z > 1) return null;
    const c = this.renderer.domElement;
    return [(v.x + 1) / 2 * c.clientWidth, (1 - v.y) / 2 * c.clientHeight];
  }

  // The point under a canvas position, or -1.
  pick(x, y) {
    const c = this.renderer.domElement;
    const ndc = new THREE.Vector2(x / c.clientWidth * 2 - 1, -(y / c.clientHeight) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hits = this.raycaster.intersectObject(this.markers);
    return hits.length ? hits[0].instanceId : -1;
  }

  // Camera matrices for tests: projection x view, column-major.
  viewProjection() {
    this.camera.updateMatrixWorld();
    return new THREE.Matrix4().multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse).toArray();
  }
}
