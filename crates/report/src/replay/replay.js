// The replay page's script: draws the embedded body poses (computed by spacearm with the
// model's forward kinematics; nothing is computed here but the frame shown at a time).
import * as THREE from 'three';
import { OrbitControls } from 'three/orbit-controls';

const DATA = JSON.parse(document.getElementById('replay-data').textContent);
const $ = (id) => document.getElementById(id);

// Little-endian arrays from base64.
function bytes(b64) {
  const s = atob(b64);
  const u = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
  return new DataView(u.buffer);
}
function f32(b64) {
  if (b64 == null) return null;
  const v = bytes(b64);
  const out = new Float64Array(v.byteLength / 4);
  for (let i = 0; i < out.length; i++) out[i] = v.getFloat32(4 * i, true);
  return out;
}
function f64(b64) {
  const v = bytes(b64);
  const out = new Float64Array(v.byteLength / 8);
  for (let i = 0; i < out.length; i++) out[i] = v.getFloat64(8 * i, true);
  return out;
}

const nBodies = DATA.bodies.length;
const nEe = DATA.endEffectors;
const nq = DATA.coordinates.length;
const runs = DATA.runs.map((r) => ({
  label: r.label,
  colour: new THREE.Color(r.colour),
  frames: r.frames,
  times: f64(r.times),
  poses: f32(r.poses),
  ee: f32(r.endEffectors),
  errors: f32(r.errors),
  target: f32(r.target),
  eeError: f32(r.eeError),
}));
const tEnd = Math.max(...runs.map((r) => r.times[r.frames - 1]));

const state = { t: 0, run: 0, playing: false, speed: 1, ghosts: true, error: null };

// The frame a run shows at time t: the last at or before t.
function frameAt(run, t) {
  const times = run.times;
  let lo = 0, hi = run.frames - 1;
  if (t >= times[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t + 1e-12) lo = mid; else hi = mid - 1;
  }
  return lo;
}

// The scene.
const host = $('scene');
let renderer, webgl = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  const gl = renderer.getContext();
  webgl = (typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext) ? 'webgl2' : 'webgl';
} catch (e) {
  state.error = 'WebGL is not available in this browser: ' + e.message;
}

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f6f8);
const s = DATA.scale;
const camera = new THREE.PerspectiveCamera(40, 1, s / 100, s * 200);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(s * 3, -s * 2, s * 5);
scene.add(sun);
const grid = new THREE.GridHelper(s * 6, 12, 0xb8c2cc, 0xd5dbe1);
grid.rotation.x = Math.PI / 2;
grid.position.z = DATA.planar ? -s * 0.02 : -s * 1.2;
scene.add(grid);

function shapeMesh(shape, material) {
  let g;
  if (shape.kind === 'box') g = new THREE.BoxGeometry(...shape.size);
  else if (shape.kind === 'sphere') g = new THREE.SphereGeometry(shape.radius, 24, 16);
  else {
    // three.js cylinders run along y; URDF's along z.
    g = new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 24);
    g.rotateX(Math.PI / 2);
  }
  const m = new THREE.Mesh(g, material);
  m.position.set(...shape.p);
  m.quaternion.set(...shape.q);
  return m;
}

// Per run: one group per body, the base's axes, the end-effector trails, the target.
const views = runs.map((run, k) => {
  const solid = new THREE.MeshStandardMaterial({ color: run.colour, roughness: 0.6, metalness: 0.1 });
  const base = new THREE.MeshStandardMaterial({ color: run.colour.clone().lerp(new THREE.Color(0x888888), 0.55), roughness: 0.7 });
  const ghost = new THREE.MeshStandardMaterial({ color: run.colour, transparent: true, opacity: 0.22, depthWrite: false });
  const root = new THREE.Group();
  const bodies = DATA.bodies.map((b, i) => {
    const g = new THREE.Group();
    g.name = b.name;
    for (const shape of b.shapes) g.add(shapeMesh(shape, i === 0 ? base : solid));
    root.add(g);
    return g;
  });
  const axes = new THREE.AxesHelper(s * 0.35);
  axes.material.depthTest = false;
  axes.renderOrder = 2;
  bodies[0].add(axes);
  const trails = [];
  for (let e = 0; e < nEe; e++) {
    const pts = new Float32Array(run.frames * 3);
    for (let f = 0; f < run.frames; f++) for (let c = 0; c < 3; c++) pts[3 * f + c] = run.ee[(f * nEe + e) * 3 + c];
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: run.colour, transparent: true }));
    root.add(line);
    trails.push(line);
  }
  let target = null;
  if (run.target) {
    target = new THREE.Group();
    target.add(new THREE.AxesHelper(s * 0.15));
    target.add(new THREE.Mesh(new THREE.SphereGeometry(s * 0.015, 16, 12), new THREE.MeshBasicMaterial({ color: 0xcc0000 })));
    root.add(target);
  }
  scene.add(root);
  return { root, bodies, axes, trails, target, solid, base, ghost };
});

function place(k, f) {
  const run = runs[k], v = views[k];
  for (let i = 0; i < nBodies; i++) {
    const o = (f * nBodies + i) * 7, p = run.poses;
    v.bodies[i].position.set(p[o], p[o + 1], p[o + 2]);
    v.bodies[i].quaternion.set(p[o + 3], p[o + 4], p[o + 5], p[o + 6]);
  }
  for (const line of v.trails) line.geometry.setDrawRange(0, f + 1);
  if (v.target) {
    const o = f * 7, p = run.target;
    v.target.position.set(p[o], p[o + 1], p[o + 2]);
    v.target.quaternion.set(p[o + 3], p[o + 4], p[o + 5], p[o + 6]);
  }
}

function styleRuns() {
  views.forEach((v, k) => {
    const selected = k === state.run;
    v.root.visible = selected || state.ghosts;
    v.axes.visible = selected;
    if (v.target) v.target.visible = selected;
    v.bodies.forEach((g, i) => g.traverse((m) => {
      if (m.isMesh) m.material = selected ? (i === 0 ? v.base : v.solid) : v.ghost;
    }));
    for (const line of v.trails) line.material.opacity = selected ? 1 : 0.35;
  });
}

// The side panel.
$('title').textContent = DATA.name;
$('description').textContent = DATA.description;
$('notes').textContent = DATA.notes.join(' ');
const select = $('controller');
runs.forEach((r, k) => {
  const o = document.createElement('option');
  o.value = r.label; o.textContent = r.label;
  select.appendChild(o);
  const l = document.createElement('div');
  const sw = document.createElement('span');
  sw.className = 'swatch'; sw.style.background = '#' + r.colour.getHexString();
  l.appendChild(sw); l.appendChild(document.createTextNode(r.label));
  $('legend').appendChild(l);
});
const slider = $('time');
slider.max = String(tEnd);
const errorCells = [];
{
  const table = $('errors');
  const names = DATA.coordinates.map((c) => 'e (' + c + ')');
  if (runs.some((r) => r.eeError)) names.push('|end-effector position error| (m)');
  for (const name of names) {
    const tr = document.createElement('tr');
    const a = document.createElement('td'); a.textContent = name;
    const b = document.createElement('td'); b.className = 'v';
    tr.appendChild(a); tr.appendChild(b); table.appendChild(tr);
    errorCells.push(b);
  }
}

function updatePanel() {
  const run = runs[state.run];
  const f = frameAt(run, state.t);
  $('clock').textContent = 't = ' + state.t.toFixed(3) + ' s (sample ' + run.times[f].toFixed(3) + ' s)';
  slider.value = String(state.t);
  for (let i = 0; i < nq; i++) errorCells[i].textContent = run.errors[f * nq + i].toExponential(3);
  if (errorCells.length > nq) errorCells[nq].textContent = run.eeError ? run.eeError[f].toExponential(3) : '-';
}

function render() {
  runs.forEach((run, k) => place(k, frameAt(run, state.t)));
  updatePanel();
  if (renderer) renderer.render(scene, camera);
}

function resize() {
  const w = host.clientWidth || 800, h = host.clientHeight || 600;
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  if (renderer) renderer.setSize(w, h);
  render();
}

let controls = null;
if (renderer) {
  host.appendChild(renderer.domElement);
  controls = new OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', () => renderer.render(scene, camera));
}
// The camera looks at the bodies' mean position at the first frame, from the side and above.
{
  const p = runs[0].poses;
  const c = new THREE.Vector3();
  for (let i = 0; i < nBodies; i++) c.add(new THREE.Vector3(p[7 * i], p[7 * i + 1], p[7 * i + 2]));
  c.divideScalar(nBodies);
  if (DATA.planar) camera.position.set(c.x, c.y - s * 0.9, c.z + s * 1.6);
  else camera.position.set(c.x + s * 1.1, c.y - s * 1.5, c.z + s * 0.9);
  camera.lookAt(c);
  if (controls) { controls.target.copy(c); controls.update(); }
}

function setTime(t) {
  const v = Number(t);
  state.t = Number.isFinite(v) ? Math.min(Math.max(v, 0), tEnd) : 0;
  render();
  return state.t;
}
function setController(label) {
  const k = runs.findIndex((r) => r.label === label);
  if (k < 0) throw new Error('no controller `' + label + '` (controllers: ' + runs.map((r) => r.label).join(', ') + ')');
  state.run = k;
  select.value = label;
  styleRuns();
  render();
  return label;
}

let last = null;
function tick(now) {
  if (!state.playing) return;
  if (last !== null) setTime(state.t + (now - last) / 1000 * state.speed);
  last = now;
  if (state.t >= tEnd) { state.playing = false; $('play').textContent = 'Play'; return; }
  requestAnimationFrame(tick);
}
$('play').addEventListener('click', () => {
  state.playing = !state.playing;
  $('play').textContent = state.playing ? 'Pause' : 'Play';
  if (state.playing) { if (state.t >= tEnd) setTime(0); last = null; requestAnimationFrame(tick); }
});
$('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });
slider.addEventListener('input', () => setTime(slider.value));
select.addEventListener('change', () => setController(select.value));
$('ghosts').addEventListener('change', (e) => { state.ghosts = e.target.checked; styleRuns(); render(); });
window.addEventListener('resize', resize);

// URL parameters: ?t=SECONDS&controller=LABEL.
const params = new URLSearchParams(location.search);
if (params.has('controller')) {
  const label = params.get('controller');
  if (runs.some((r) => r.label === label)) state.run = runs.findIndex((r) => r.label === label);
  else {
    $('message').style.display = 'block';
    $('message').textContent = 'No controller `' + label + '` in this run; showing ' + runs[0].label + '.';
  }
}
select.value = runs[state.run].label;
if (state.error) { $('message').style.display = 'block'; $('message').textContent = state.error; }
styleRuns();
state.t = Math.min(Math.max(Number(params.get('t')) || 0, 0), tEnd);
resize();

// For tests and scripts.
window.spacearmReplay = {
  ready: true,
  webgl,
  error: state.error,
  controllers: () => runs.map((r) => r.label),
  controller: () => runs[state.run].label,
  time: () => state.t,
  endTime: () => tEnd,
  setTime,
  setController,
  // Moves the scene to time t and returns what it draws for the selected controller: the
  // shown sample's time and every body's world pose (position m, quaternion x y z w).
  linkPoses(t) {
    setTime(t);
    const run = runs[state.run];
    const f = frameAt(run, state.t);
    return {
      controller: run.label,
      t: run.times[f],
      bodies: views[state.run].bodies.map((g) => ({
        name: g.name,
        position: g.position.toArray(),
        quaternion: g.quaternion.toArray(),
      })),
    };
  },
  frameTimes: () => Array.from(runs[state.run].times),
};
document.body.setAttribute('data-replay', state.error ? 'error' : 'ready');
