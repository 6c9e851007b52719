// Reads the episode embedded in the page (<script type="application/json"
// id="replay-data">, written by analysis/replay/replay_page.cc) and answers
// "where is everything at time t" for the player. The contract is
// documented in docs/replay.md and analysis/replay/replay_data.h.

const num = (v, d = 0) => (typeof v === 'number' && Number.isFinite(v) ? v : d);
const arr = (v) => (Array.isArray(v) ? v : []);

/** Parses and normalises the embedded data: every field present, arrays sized. */
export function readReplayData(doc = document) {
  const el = doc.getElementById('replay-data');
  if (!el) throw new Error('replay: the page has no element #replay-data');
  const raw = JSON.parse(el.textContent);
  return normalise(raw);
}

export function normalise(raw) {
  const d = {
    title: String(raw.title ?? 'Episode replay'),
    experiment: String(raw.experiment ?? ''),
    condition: String(raw.condition ?? ''),
    context: String(raw.context ?? ''),
    episode_id: num(raw.episode_id, 0),
    outcome: String(raw.outcome ?? ''),
    urdf_text: String(raw.urdf_text ?? ''),
    mesh_files: raw.mesh_files && typeof raw.mesh_files === 'object' ? raw.mesh_files : {},
    joint_names: arr(raw.joint_names).map(String),
    goal_xy_m: [num(arr(raw.goal_xy_m)[0]), num(arr(raw.goal_xy_m)[1])],
    success_radius_m: num(raw.success_radius_m, 0.25),
  };

  const t = raw.terrain ?? {};
  const nx = Math.max(0, Math.floor(num(t.nx))), ny = Math.max(0, Math.floor(num(t.ny)));
  const heights = arr(t.heights_m);
  const mats = arr(t.material_id);
  d.terrain = {
    nx, ny,
    spacing_m: num(t.spacing_m, 0.05) > 0 ? num(t.spacing_m, 0.05) : 0.05,
    origin_x_m: num(t.origin_x_m), origin_y_m: num(t.origin_y_m),
    heights_m: heights.length === nx * ny ? Float32Array.from(heights, (h) => num(h)) : new Float32Array(0),
    material_id: mats.length === nx * ny ? Uint16Array.from(mats, (m) => Math.max(0, num(m))) : new Uint16Array(nx * ny),
    materials: arr(t.materials).map((m, i) => ({
      name: String(m?.name ?? `material ${i}`),
      friction: num(m?.friction, NaN),
      stiffness_Npm: num(m?.stiffness_Npm, NaN),
      colour: /^#[0-9a-fA-F]{6}$/.test(m?.colour ?? '') ? m.colour : '#9aa5a0',
    })),
  };
  if (d.terrain.heights_m.length === 0) { d.terrain.nx = 0; d.terrain.ny = 0; }

  const f = raw.frames ?? {};
  const ts = arr(f.t_s);
  const n = ts.length;
  const p = arr(f.base_p_W), q = arr(f.base_q_WB), qr = arr(f.q_rad), feet = arr(f.feet);
  const nj = d.joint_names.length;
  d.frames = {
    n,
    dt_s: num(f.dt_s, n > 1 ? (num(ts[n - 1]) - num(ts[0])) / (n - 1) : 0.02),
    t_s: Float64Array.from(ts, (x) => num(x)),
    base_p_W: new Float32Array(3 * n),
    base_q_WB: new Float32Array(4 * n),
    q_rad: new Float32Array(nj * n),
    feet: [],
  };
  for (let i = 0; i < n; ++i) {
    const pi = arr(p[i]), qi = arr(q[i]), ji = arr(qr[i]);
    for (let k = 0; k < 3; ++k) d.frames.base_p_W[3 * i + k] = num(pi[k]);
    const qv = [num(qi[0]), num(qi[1]), num(qi[2]), num(qi[3], 1)];
    const qn = Math.hypot(...qv) || 1;
    for (let k = 0; k < 4; ++k) d.frames.base_q_WB[4 * i + k] = qv[k] / qn;
    for (let k = 0; k < nj; ++k) d.frames.q_rad[nj * i + k] = num(ji[k]);
    d.frames.feet.push(arr(feet[i]).map((e) => ({
      p_W: [num(arr(e?.p_W)[0]), num(arr(e?.p_W)[1]), num(arr(e?.p_W)[2])],
      contact: e?.contact === true,
      f_W_N: [num(arr(e?.f_W_N)[0]), num(arr(e?.f_W_N)[1]), num(arr(e?.f_W_N)[2])],
    })));
  }

  // Decisions in time order (the player looks them up by binary search).
  const dec = raw.decisions ?? {};
  const dt = arr(dec.t_s).map((x) => num(x));
  const order = dt.map((_, i) => i).sort((a, b) => dt[a] - dt[b]);
  d.decisions = {
    t_s: order.map((i) => dt[i]),
    series: arr(dec.series).map((s) => ({
      name: String(s?.name ?? ''),
      unit: String(s?.unit ?? ''),
      values: order.map((i) => {
        const v = arr(s?.values)[i];
        return typeof v === 'number' && Number.isFinite(v) ? v : null;
      }),
    })),
  };
  return d;
}

/** Episode time range [t0, t1] in seconds (frames first, then decisions). */
export function timeRange(d) {
  const f = d.frames;
  if (f.n > 0) return [f.t_s[0], f.t_s[f.n - 1]];
  const dt = d.decisions.t_s;
  if (dt.length > 0) return [dt[0], dt[dt.length - 1]];
  return [0, 0];
}

/**
 * The frame interval holding t: index i with t_s[i] <= t < t_s[i+1] and the
 * fraction a in [0, 1] of the way to frame i+1 (clamped at both ends).
 */
export function locate(frames, t) {
  const ts = frames.t_s, n = frames.n;
  if (n === 0) return { i: 0, a: 0 };
  if (!(t > ts[0])) return { i: 0, a: 0 };
  if (t >= ts[n - 1]) return { i: n - 1, a: 0 };
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid; else hi = mid;
  }
  const span = ts[hi] - ts[lo];
  return { i: lo, a: span > 0 ? (t - ts[lo]) / span : 0 };
}

/** Index of the decision in force at time t (the last with t_s <= t), or -1. */
export function decisionIndex(dec, t) {
  const ts = dec.t_s;
  let lo = -1, hi = ts.length;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}
