// TRACER episode replay: one offline page (docs/replay.md). Reads the data
// embedded by analysis/replay/replay_page.cc, draws terrain, robot, goal,
// base trail, stance contacts and ground reaction forces with three.js, and
// plays the episode against the decision series plotted with uPlot.
//
// URL hash (for links and tests): #t=SECONDS seeks there and pauses;
// &paused pauses; &follow=0|1; &speed=0.25..4; &cam=DX,DY,DZ puts the
// camera at that offset from the base (m); &probe reports, after each
// render, the robot's screen-space box and a coarse luminance grid of the
// 3-D canvas in <body> attributes (tests/replay/replay_browser_test.cc).
import './console_hook.js';
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { readReplayData, timeRange, locate, decisionIndex } from './data.js';
import { Terrain } from './terrain.js';
import { buildRobot, visibleBox } from './robot.js';
import { buildGoal, Trail, Feet, COLOURS, GRF_M_PER_N } from './markers.js';
import { Plots } from './plots.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);  // the world frame W is z-up

const SPEEDS = [0.25, 0.5, 1, 2, 4];
const CAMERA_OFFSET = new THREE.Vector3(-1.1, -1.7, 0.75);  // from the base, at start
const PROBE_CELL_PX = 16;

const $ = (id) => document.getElementById(id);
const el = (tag, cls, text) => {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text != null) e.textContent = text;
  return e;
};

function showError(msg) {
  const b = $('banner');
  if (b) { b.hidden = false; b.textContent = msg; }
  document.body.dataset.replayError = msg;
}

export function parseHash(hash) {
  const out = {};
  for (const part of hash.replace(/^#/, '').split('&')) {
    if (!part) continue;
    const [k, v] = part.split('=');
    out[decodeURIComponent(k)] = v === undefined ? true : decodeURIComponent(v);
  }
  return out;
}

function fmtNum(v, unit, digits = 3) {
  return Number.isFinite(v) ? `${v.toFixed(digits)}${unit ? ' ' + unit : ''}` : '—';
}

function buildHeader(d) {
  document.title = d.title;
  $('title').textContent = d.title;
  const meta = $('meta');
  const chip = (label, value, cls) => {
    if (value === '' || value == null) return;
    const c = el('span', 'chip' + (cls ? ' ' + cls : ''));
    c.append(el('span', 'chip-label', label), el('span', 'chip-value', String(value)));
    meta.appendChild(c);
  };
  chip('experiment', d.experiment);
  chip('condition', d.condition);
  chip('context', d.context);
  chip('episode', d.episode_id);
  chip('outcome', d.outcome, `outcome outcome-${d.outcome.replace(/[^a-z]/gi, '')}`);
}

function buildLegend(d, terrain, robotInfo) {
  const lg = $('legend');
  lg.textContent = '';
  const mats = terrain.has_grid ? terrain.usedMaterials() : terrain.materials().slice(0, 1);
  lg.appendChild(el('div', 'legend-title', 'terrain'));
  for (const m of mats) {
    const row = el('div', 'legend-row material');
    const sw = el('span', 'swatch');
    sw.style.background = m.colour;
    const props = [];
    if (Number.isFinite(m.friction)) props.push(`μ ${m.friction.toFixed(2)}`);
    if (Number.isFinite(m.stiffness_Npm)) props.push(`k ${(m.stiffness_Npm / 1000).toPrecision(3)} kN/m`);
    row.append(sw, el('span', 'legend-name', m.name), el('span', 'legend-props', props.join(' · ')));
    lg.appendChild(row);
  }
  lg.appendChild(el('div', 'legend-title', 'markers'));
  const sym = (cls, colour, text) => {
    const row = el('div', 'legend-row');
    const s = el('span', 'sym ' + cls);
    s.style.setProperty('--c', colour);
    row.append(s, el('span', 'legend-name', text));
    lg.appendChild(row);
  };
  sym('line', COLOURS.trail, 'base path (walked / ahead)');
  sym('disc', COLOURS.goal, `goal, radius ${d.success_radius_m.toFixed(2)} m`);
  sym('ring', COLOURS.contact, 'foot in stance');
  sym('arrow', COLOURS.grf, `ground reaction force, ${(GRF_M_PER_N * 1000).toFixed(0)} mm per N`);
  const notes = [];
  if (robotInfo.missing_joints.length) notes.push(`joints not in the URDF: ${robotInfo.missing_joints.join(', ')}`);
  if (robotInfo.meshes_missing.length) notes.push(`${robotInfo.meshes_missing.length} mesh file(s) not embedded: collision shapes drawn instead`);
  if (robotInfo.mesh_errors.length) notes.push(`mesh errors: ${robotInfo.mesh_errors.join('; ')}`);
  if (!terrain.has_grid) notes.push('no terrain grid in the data: flat ground drawn');
  for (const n of notes) lg.appendChild(el('div', 'legend-note', n));
}

function main() {
  const d = readReplayData();
  const F = d.frames;
  const [t0, t1] = timeRange(d);
  buildHeader(d);

  // --- scene -------------------------------------------------------------
  const view = $('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.domElement.id = 'canvas3d';
  view.prepend(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color('#dde6ee');
  scene.add(new THREE.HemisphereLight('#ffffff', '#6d7a72', 1.6));
  const sun = new THREE.DirectionalLight('#ffffff', 1.9);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024);
  Object.assign(sun.shadow.camera, { left: -1.5, right: 1.5, top: 1.5, bottom: -1.5, near: 0.1, far: 8 });
  sun.shadow.bias = -0.0005;
  scene.add(sun, sun.target);
  const SUN_OFFSET = new THREE.Vector3(1.2, -1.6, 3.0);

  const terrain = new Terrain(d.terrain);
  scene.add(terrain.build());
  scene.add(buildGoal(d.goal_xy_m, d.success_radius_m, terrain));
  const trail = new Trail(F);
  scene.add(trail.group);
  const feet = new Feet(terrain);
  scene.add(feet.group);

  // A URDF that cannot be read still leaves terrain, path, contacts and
  // plots to look at: say so and go on without the robot.
  let robotInfo;
  try {
    robotInfo = buildRobot(d.urdf_text, d.mesh_files, d.joint_names);
  } catch (e) {
    showError(`The robot could not be built from urdf_text: ${e && e.message ? e.message : e}`);
    console.error(e);
    robotInfo = { robot: new THREE.Group(), joints: [], missing_joints: [], meshes_loaded: [], meshes_missing: [],
                  mesh_errors: [] };
  }
  const robot = robotInfo.robot;
  document.body.dataset.meshesLoaded = String(robotInfo.meshes_loaded.length);
  document.body.dataset.meshesMissing = String(robotInfo.meshes_missing.length + robotInfo.mesh_errors.length);
  const base0 = F.n > 0 ? new THREE.Vector3(F.base_p_W[0], F.base_p_W[1], F.base_p_W[2])
                        : new THREE.Vector3(0, 0, 0.3);
  robot.position.copy(base0);
  scene.add(robot);
  buildLegend(d, terrain, robotInfo);

  const camera = new THREE.PerspectiveCamera(45, 1, 0.02, 200);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  controls.maxPolarAngle = Math.PI * 0.495;

  // --- state -------------------------------------------------------------
  const state = { t: t0, playing: true, speed: 1, follow: true, probe: false, dirty: true, ready: false };
  const anchor = base0.clone();  // base position the camera last followed

  // Frames are drawn on demand: while playing, and once after any change
  // (an idle page uses no CPU, and a headless browser's virtual time runs on).
  let frameQueued = false, lastTick = null;
  const schedule = () => {
    if (frameQueued) return;
    frameQueued = true;
    requestAnimationFrame(tick);
  };
  const invalidate = () => { state.dirty = true; schedule(); };
  const basePos = new THREE.Vector3(), q0 = new THREE.Quaternion(), q1 = new THREE.Quaternion();

  const resetCamera = (target) => {
    controls.target.copy(target);
    camera.position.copy(target).add(CAMERA_OFFSET);
    anchor.copy(target);
    controls.update();
    invalidate();
  };
  resetCamera(base0);
  controls.addEventListener('change', invalidate);

  // --- controls ----------------------------------------------------------
  const playBtn = $('play'), scrub = $('scrub'), timeLbl = $('time'), speedSel = $('speed'),
        followBox = $('follow'), hud = $('hud');
  scrub.min = String(t0);
  scrub.max = String(t1 > t0 ? t1 : t0 + 1e-3);
  scrub.step = 'any';

  const plots = new Plots($('plots'), d.decisions, [t0, t1], (t) => setTime(t));

  const setPlaying = (on) => {
    if (on && state.t >= t1) setTime(t0);
    state.playing = on && t1 > t0;
    if (state.playing) schedule();
    playBtn.textContent = state.playing ? '❚❚ Pause' : '▶ Play';
    playBtn.setAttribute('aria-pressed', String(state.playing));
  };
  const setSpeed = (s) => {
    const v = SPEEDS.includes(+s) ? +s : 1;
    state.speed = v;
    speedSel.value = String(v);
  };
  const setFollow = (on) => {
    state.follow = !!on;
    followBox.checked = state.follow;
    anchor.copy(robot.position);
  };

  function setTime(t) {
    state.t = Math.min(Math.max(Number.isFinite(t) ? t : t0, t0), t1);
    const { i, a } = locate(F, state.t);
    const j = Math.min(i + 1, Math.max(F.n - 1, 0));
    if (F.n > 0) {
      const p = F.base_p_W, q = F.base_q_WB;
      basePos.set(p[3 * i] + a * (p[3 * j] - p[3 * i]), p[3 * i + 1] + a * (p[3 * j + 1] - p[3 * i + 1]),
                  p[3 * i + 2] + a * (p[3 * j + 2] - p[3 * i + 2]));
      q0.set(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
      q1.set(q[4 * j], q[4 * j + 1], q[4 * j + 2], q[4 * j + 3]);
      robot.position.copy(basePos);
      robot.quaternion.slerpQuaternions(q0, q1, a);
      const nj = d.joint_names.length;
      robotInfo.joints.forEach((joint, k) => {
        if (!joint) return;
        const v0 = F.q_rad[nj * i + k], v1 = F.q_rad[nj * j + k];
        joint.setJointValue(v0 + a * (v1 - v0));
      });
      const fi = a < 0.5 ? i : j;  // contacts are per frame: the nearest one
      feet.update(F.feet[fi] || []);
      trail.update(fi);
    } else {
      robot.position.copy(base0);
    }
    if (state.follow) {
      const delta = robot.position.clone().sub(anchor);
      camera.position.add(delta);
      controls.target.add(delta);
      anchor.copy(robot.position);
      controls.update();
    }
    sun.position.copy(robot.position).add(SUN_OFFSET);
    sun.target.position.copy(robot.position);

    const di = decisionIndex(d.decisions, state.t);
    plots.update(state.t, di);
    scrub.value = String(state.t);
    timeLbl.textContent = `${state.t.toFixed(2)} / ${t1.toFixed(2)} s`;
    const goalDist = Math.hypot(d.goal_xy_m[0] - robot.position.x, d.goal_xy_m[1] - robot.position.y);
    const fIdx = F.n > 0 ? locate(F, state.t).i : 0;
    hud.textContent = `t ${state.t.toFixed(2)} s · frame ${F.n > 0 ? fIdx + 1 : 0}/${F.n}` +
      ` · base (${fmtNum(robot.position.x, '', 2)}, ${fmtNum(robot.position.y, '', 2)}, ${fmtNum(robot.position.z, 'm', 2)})` +
      ` · to goal ${fmtNum(goalDist, 'm', 2)}`;
    invalidate();
  }

  playBtn.addEventListener('click', () => setPlaying(!state.playing));
  scrub.addEventListener('input', () => { setTime(parseFloat(scrub.value)); });
  speedSel.addEventListener('change', () => setSpeed(speedSel.value));
  followBox.addEventListener('change', () => setFollow(followBox.checked));
  $('reset').addEventListener('click', () => resetCamera(robot.position.clone()));
  window.addEventListener('keydown', (e) => {
    if (e.target && e.target.tagName === 'SELECT') return;
    const dt = F.n > 1 ? F.dt_s : 0.02;
    if (e.code === 'Space') { e.preventDefault(); setPlaying(!state.playing); }
    else if (e.code === 'ArrowRight') { e.preventDefault(); setPlaying(false); setTime(state.t + dt); }
    else if (e.code === 'ArrowLeft') { e.preventDefault(); setPlaying(false); setTime(state.t - dt); }
  });

  const applyHash = () => {
    const h = parseHash(window.location.hash);
    if (h.speed !== undefined) setSpeed(h.speed);
    if (h.follow !== undefined) setFollow(h.follow !== '0' && h.follow !== 'false');
    state.probe = h.probe !== undefined;
    if (typeof h.cam === 'string') {
      const c = h.cam.split(',').map(Number);
      if (c.length === 3 && c.every(Number.isFinite)) {
        CAMERA_OFFSET.set(c[0], c[1], c[2]);
        resetCamera(state.follow ? robot.position.clone() : base0);
      }
    }
    if (h.t !== undefined) {
      setTime(parseFloat(h.t));
      setPlaying(false);
    } else if (h.paused !== undefined) {
      setTime(state.t);
    }
    if (h.paused !== undefined) setPlaying(false);
    invalidate();
  };
  window.addEventListener('hashchange', applyHash);

  // --- layout and loop ---------------------------------------------------
  const resize = () => {
    const w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
    const now = renderer.getSize(new THREE.Vector2());
    if (now.x === w && now.y === h) return;
    renderer.setSize(w, h, false);  // the canvas's CSS size is the view's
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    invalidate();
  };
  // Deferred a frame: resizing inside the observer's callback would report
  // "ResizeObserver loop completed with undelivered notifications".
  let resizeQueued = false;
  const queueResize = () => {
    if (resizeQueued) return;
    resizeQueued = true;
    requestAnimationFrame(() => { resizeQueued = false; resize(); });
  };
  if (typeof ResizeObserver !== 'undefined') new ResizeObserver(queueResize).observe(view);
  window.addEventListener('resize', queueResize);
  resize();

  setSpeed(1);
  setFollow(true);
  setTime(t0);
  setPlaying(true);
  applyHash();

  function render() {
    renderer.render(scene, camera);
    state.dirty = false;
    if (state.probe) probe();
    if (!state.ready) {
      // Wait for the GPU to finish the first frame (a one-pixel read-back),
      // so "ready" means drawn: rendering is asynchronous, and a headless
      // browser could otherwise take its screenshot before the frame exists.
      const gl = renderer.getContext();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      state.ready = true;
      document.body.dataset.frames = String(F.n);
      document.body.dataset.replayReady = 'true';
    }
  }

  function probe() {
    const canvas = renderer.domElement;
    const rect = canvas.getBoundingClientRect();
    // The robot's box, projected: canvas CSS pixels, origin top left.
    const box = visibleBox(robot);
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const v = new THREE.Vector3();
    for (let k = 0; k < 8; ++k) {
      v.set(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
      v.project(camera);
      const px = (v.x + 1) / 2 * rect.width, py = (1 - v.y) / 2 * rect.height;
      x0 = Math.min(x0, px); y0 = Math.min(y0, py); x1 = Math.max(x1, px); y1 = Math.max(y1, py);
    }
    const b = document.body.dataset;
    b.probeT = state.t.toFixed(4);
    b.robotBbox = [x0, y0, x1, y1].map((x) => x.toFixed(1)).join(',');
    b.canvasRect = [rect.left, rect.top, rect.width, rect.height].map((x) => x.toFixed(1)).join(',');
    // Mean luminance of every PROBE_CELL_PX square of the canvas, row by row
    // from the top, two hex digits each: the pixels as drawn.
    const gl = renderer.getContext();
    const W = gl.drawingBufferWidth, H = gl.drawingBufferHeight;
    const px = new Uint8Array(4 * W * H);
    gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const ratio = W / Math.max(1, rect.width);
    const cell = Math.max(1, Math.round(PROBE_CELL_PX * ratio));
    const cols = Math.floor(W / cell), rows = Math.floor(H / cell);
    let hex = '';
    for (let r = 0; r < rows; ++r) {
      for (let c = 0; c < cols; ++c) {
        let s = 0;
        for (let yy = 0; yy < cell; ++yy) {
          const row = H - 1 - (r * cell + yy);  // readPixels rows start at the bottom
          for (let xx = 0; xx < cell; ++xx) {
            const o = 4 * (row * W + c * cell + xx);
            s += 0.2126 * px[o] + 0.7152 * px[o + 1] + 0.0722 * px[o + 2];
          }
        }
        hex += Math.round(s / (cell * cell)).toString(16).padStart(2, '0');
      }
    }
    b.probeGrid = `${cols},${rows},${PROBE_CELL_PX}`;
    b.probeLum = hex;
  }

  function tick(now) {
    frameQueued = false;
    if (state.playing) {
      // Wall time since the last frame, at most 0.25 s (after a hidden tab).
      const dtw = lastTick === null ? 0 : Math.min(Math.max((now - lastTick) / 1000, 0), 0.25);
      lastTick = now;
      const t = state.t + dtw * state.speed;
      setTime(t);
      if (t >= t1) setPlaying(false);
    } else {
      lastTick = null;
    }
    if (state.dirty) render();
    if (state.playing) schedule();
  }
  render();
}

try {
  main();
} catch (e) {
  showError(`The replay could not be drawn: ${e && e.message ? e.message : e}`);
  console.error(e);
}
