// The terrain height grid as one mesh. Each grid node owns the square of
// side spacing_m around it; its material colours that square (a nearest-
// filtered texture with one texel per node), so patches keep sharp edges.
import * as THREE from 'three';

export class Terrain {
  constructor(t) {
    this.t = t;
    this.has_grid = t.nx >= 2 && t.ny >= 2;
  }

  /** Height at (x, y): bilinear in the grid, clamped at its edges; 0 without a grid. */
  heightAt(x, y) {
    const t = this.t;
    if (!this.has_grid) return t.nx * t.ny === 1 ? t.heights_m[0] : 0;
    const fx = Math.min(Math.max((x - t.origin_x_m) / t.spacing_m, 0), t.nx - 1);
    const fy = Math.min(Math.max((y - t.origin_y_m) / t.spacing_m, 0), t.ny - 1);
    const ix = Math.min(Math.floor(fx), t.nx - 2), iy = Math.min(Math.floor(fy), t.ny - 2);
    const ax = fx - ix, ay = fy - iy;
    const h = (i, j) => t.heights_m[j * t.nx + i];
    return (1 - ay) * ((1 - ax) * h(ix, iy) + ax * h(ix + 1, iy)) +
           ay * ((1 - ax) * h(ix, iy + 1) + ax * h(ix + 1, iy + 1));
  }

  /** The materials actually present in the grid (by index), for the legend. */
  usedMaterials() {
    const used = new Set(this.t.material_id);
    if (!this.has_grid) used.clear();
    return this.materials().filter((_, i) => used.has(i));
  }

  materials() {
    return this.t.materials.length > 0
      ? this.t.materials
      : [{ name: 'ground', friction: NaN, stiffness_Npm: NaN, colour: '#9aa5a0' }];
  }

  bounds() {
    const t = this.t;
    if (!this.has_grid) return null;
    let lo = Infinity, hi = -Infinity;
    for (const h of t.heights_m) { lo = Math.min(lo, h); hi = Math.max(hi, h); }
    return {
      x0: t.origin_x_m, y0: t.origin_y_m,
      x1: t.origin_x_m + (t.nx - 1) * t.spacing_m, y1: t.origin_y_m + (t.ny - 1) * t.spacing_m,
      z0: lo, z1: hi,
    };
  }

  /** A THREE.Group: the height mesh (or a flat plane) plus a faint 1 m grid below it. */
  build() {
    const group = new THREE.Group();
    group.name = 'terrain';
    const t = this.t;
    const mats = this.materials();
    const colours = mats.map((m) => new THREE.Color(m.colour));

    if (!this.has_grid) {
      const plane = new THREE.Mesh(new THREE.PlaneGeometry(40, 40),
        new THREE.MeshLambertMaterial({ color: colours[0] }));
      plane.receiveShadow = true;
      group.add(plane);
      const grid = new THREE.GridHelper(40, 40, 0x6b7770, 0x86918b);
      grid.rotation.x = Math.PI / 2;
      grid.position.z = 0.001;
      group.add(grid);
      return group;
    }

    const n = t.nx * t.ny;
    const pos = new Float32Array(3 * n), uv = new Float32Array(2 * n);
    for (let iy = 0; iy < t.ny; ++iy) {
      for (let ix = 0; ix < t.nx; ++ix) {
        const k = iy * t.nx + ix;
        pos[3 * k] = t.origin_x_m + ix * t.spacing_m;
        pos[3 * k + 1] = t.origin_y_m + iy * t.spacing_m;
        pos[3 * k + 2] = t.heights_m[k];
        uv[2 * k] = (ix + 0.5) / t.nx;
        uv[2 * k + 1] = (iy + 0.5) / t.ny;
      }
    }
    const idx = new (n > 65535 ? Uint32Array : Uint16Array)(6 * (t.nx - 1) * (t.ny - 1));
    let w = 0;
    for (let iy = 0; iy + 1 < t.ny; ++iy) {
      for (let ix = 0; ix + 1 < t.nx; ++ix) {
        const a = iy * t.nx + ix, b = a + 1, c = a + t.nx, d = c + 1;
        idx[w++] = a; idx[w++] = b; idx[w++] = d;
        idx[w++] = a; idx[w++] = d; idx[w++] = c;
      }
    }
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    geo.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
    geo.setIndex(new THREE.BufferAttribute(idx, 1));
    geo.computeVertexNormals();

    // One texel per node: the material colour, lightly checkered every 0.5 m
    // (when the grid is fine enough) so distance and speed can be judged.
    const tex = new Uint8Array(4 * n);
    const checker = t.spacing_m <= 0.125;
    for (let iy = 0; iy < t.ny; ++iy) {
      for (let ix = 0; ix < t.nx; ++ix) {
        const k = iy * t.nx + ix;
        const c = colours[Math.min(t.material_id[k], colours.length - 1)];
        const x = t.origin_x_m + ix * t.spacing_m, y = t.origin_y_m + iy * t.spacing_m;
        const s = checker && (Math.floor(x / 0.5) + Math.floor(y / 0.5)) % 2 !== 0 ? 0.92 : 1.0;
        const srgb = c.getRGB({ r: 0, g: 0, b: 0 }, THREE.SRGBColorSpace);
        tex[4 * k] = Math.round(255 * Math.min(1, srgb.r * s));
        tex[4 * k + 1] = Math.round(255 * Math.min(1, srgb.g * s));
        tex[4 * k + 2] = Math.round(255 * Math.min(1, srgb.b * s));
        tex[4 * k + 3] = 255;
      }
    }
    const map = new THREE.DataTexture(tex, t.nx, t.ny, THREE.RGBAFormat);
    map.magFilter = THREE.NearestFilter;
    map.minFilter = THREE.NearestFilter;
    map.generateMipmaps = false;
    map.colorSpace = THREE.SRGBColorSpace;
    map.needsUpdate = true;
    const mesh = new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ map, side: THREE.DoubleSide }));
    mesh.name = 'terrain-mesh';
    mesh.receiveShadow = true;
    group.add(mesh);

    // Around the grid: plain ground with 1 m lines, a little lower, so the
    // map does not float in the sky.
    const b = this.bounds();
    const size = 2 * Math.ceil(Math.max(b.x1 - b.x0, b.y1 - b.y0) / 2 + 10);
    const cx = Math.round((b.x0 + b.x1) / 2), cy = Math.round((b.y0 + b.y1) / 2);
    const ground = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
      new THREE.MeshLambertMaterial({ color: '#c9d0cb' }));
    ground.position.set(cx, cy, b.z0 - 0.03);
    ground.receiveShadow = true;
    group.add(ground);
    const grid = new THREE.GridHelper(size, size, 0xa9b2ac, 0xb3bbb6);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(cx, cy, b.z0 - 0.029);
    group.add(grid);
    return group;
  }
}
