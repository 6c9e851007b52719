// Scene markers: the goal disc, the base trail, and per foot a stance marker
// and a ground-reaction-force arrow (drawn only for feet in contact).
import * as THREE from 'three';

/** Arrow length per newton of ground reaction force (1 mm / N). */
export const GRF_M_PER_N = 0.001;

export const COLOURS = {
  goal: '#1b9e4b',
  trail: '#d6336c',
  trail_future: '#c9a3b3',
  contact: '#f08c00',
  grf: '#e03131',
};

export function buildGoal(goalXY, radius, terrain) {
  const g = new THREE.Group();
  g.name = 'goal';
  const z = terrain.heightAt(goalXY[0], goalXY[1]);
  const r = Math.max(radius, 0.02);
  const disc = new THREE.Mesh(new THREE.CircleGeometry(r, 48),
    new THREE.MeshBasicMaterial({ color: COLOURS.goal, transparent: true, opacity: 0.25, depthWrite: false }));
  const ring = new THREE.Mesh(new THREE.RingGeometry(Math.max(r - 0.02, 0.001), r, 64),
    new THREE.MeshBasicMaterial({ color: COLOURS.goal, side: THREE.DoubleSide }));
  disc.position.z = 0.004;
  ring.position.z = 0.006;
  const pole = new THREE.Mesh(new THREE.CylinderGeometry(0.008, 0.008, 0.6, 12),
    new THREE.MeshStandardMaterial({ color: '#495057' }));
  pole.rotation.x = Math.PI / 2;
  pole.position.z = 0.3;
  const flag = new THREE.Mesh(new THREE.BoxGeometry(0.003, 0.14, 0.09),
    new THREE.MeshStandardMaterial({ color: COLOURS.goal }));
  flag.position.set(0, 0.07, 0.555);
  g.add(disc, ring, pole, flag);
  g.position.set(goalXY[0], goalXY[1], z);
  return g;
}

/** The base path: the whole path faint, the part already walked bright. */
export class Trail {
  constructor(frames) {
    const n = frames.n;
    const pos = new Float32Array(3 * Math.max(n, 1));
    pos.set(frames.base_p_W.subarray(0, 3 * n));
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    this.future = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: COLOURS.trail_future }));
    const geo2 = new THREE.BufferGeometry();
    geo2.setAttribute('position', new THREE.BufferAttribute(pos.slice(), 3));
    this.past = new THREE.Line(geo2, new THREE.LineBasicMaterial({ color: COLOURS.trail }));
    this.past.geometry.setDrawRange(0, 0);
    this.group = new THREE.Group();
    this.group.name = 'trail';
    this.group.add(this.future, this.past);
    this.n = n;
  }

  /** Shows the walked part up to frame i. */
  update(i) {
    this.past.geometry.setDrawRange(0, Math.min(i + 1, this.n));
  }
}

/** Stance markers and GRF arrows for the four feet. */
export class Feet {
  constructor(terrain) {
    this.terrain = terrain;
    this.group = new THREE.Group();
    this.group.name = 'feet';
    this.markers = [];
    this.arrows = [];
    const markerGeo = new THREE.RingGeometry(0.018, 0.034, 32);
    const markerMat = new THREE.MeshBasicMaterial({ color: COLOURS.contact, side: THREE.DoubleSide });
    const dotGeo = new THREE.CircleGeometry(0.012, 24);
    for (let k = 0; k < 4; ++k) {
      const m = new THREE.Group();
      m.add(new THREE.Mesh(markerGeo, markerMat), new THREE.Mesh(dotGeo, markerMat));
      m.visible = false;
      this.markers.push(m);
      const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, COLOURS.grf, 0.02, 0.012);
      a.visible = false;
      a.line.material.depthTest = false;
      a.cone.material.depthTest = false;
      a.renderOrder = 10;
      this.arrows.push(a);
      this.group.add(m, a);
    }
    this._dir = new THREE.Vector3();
  }

  /** feet: the frame's entries [{p_W, contact, f_W_N}] (up to 4). */
  update(feet) {
    for (let k = 0; k < 4; ++k) {
      const e = feet[k];
      const on = !!e && e.contact;
      const m = this.markers[k], a = this.arrows[k];
      m.visible = on;
      a.visible = false;
      if (!on) continue;
      const [x, y, z] = e.p_W;
      const zg = Math.min(z, this.terrain.heightAt(x, y));
      m.position.set(x, y, zg + 0.003);
      const [fx, fy, fz] = e.f_W_N;
      const f = Math.hypot(fx, fy, fz);
      const len = f * GRF_M_PER_N;
      if (len < 0.004) continue;
      this._dir.set(fx / f, fy / f, fz / f);
      a.position.set(x, y, zg);
      a.setDirection(this._dir);
      const head = Math.min(0.025, 0.4 * len);
      a.setLength(len, head, 0.6 * head);
      a.visible = true;
    }
  }
}
