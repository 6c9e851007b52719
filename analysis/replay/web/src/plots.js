// One small uPlot chart per decisions.series (Θ components, C_M/C_S/C_E,
// response_error, ...), all on the episode's time axis. Values are held from
// one decision to the next (stepped lines); null leaves a gap. A red cursor
// follows the 3-D view; clicking or dragging in a chart seeks there.
import uPlot from 'uplot';

const PALETTE = ['#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22'];
const NAMED = {
  c_m: '#d62728', c_s: '#1f77b4', c_e: '#2ca02c', response_error: '#9467bd',
};

function fmt(v) {
  if (v == null || !Number.isFinite(v)) return '—';
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(2);
  return String(parseFloat(v.toPrecision(4)));
}

export class Plots {
  /**
   * panel: the element to fill; dec: normalised decisions; range: [t0, t1];
   * onSeek(t): called on click / drag.
   */
  constructor(panel, dec, range, onSeek) {
    this.panel = panel;
    this.dec = dec;
    this.charts = [];
    this.onSeek = onSeek;
    panel.textContent = '';
    if (dec.series.length === 0 || dec.t_s.length === 0) {
      const p = document.createElement('p');
      p.className = 'empty';
      p.textContent = 'This episode has no decision series.';
      panel.appendChild(p);
      return;
    }
    const [t0, t1] = range[1] > range[0] ? range : [range[0], range[0] + 1];
    const width = this.chartWidth();
    const xs = dec.t_s;  // ascending (data.js sorts them)
    dec.series.forEach((s, k) => {
      const colour = NAMED[s.name.toLowerCase()] ?? PALETTE[k % PALETTE.length];
      const box = document.createElement('section');
      box.className = 'plot';
      const head = document.createElement('div');
      head.className = 'plot-head';
      const name = document.createElement('span');
      name.className = 'plot-name';
      name.textContent = s.name;
      name.style.color = colour;
      const unit = document.createElement('span');
      unit.className = 'plot-unit';
      unit.textContent = s.unit ? `[${s.unit}]` : '';
      const value = document.createElement('span');
      value.className = 'plot-value';
      head.append(name, unit, value);
      const holder = document.createElement('div');
      box.append(head, holder);
      panel.appendChild(box);

      const ys = s.values;
      const finite = ys.filter((v) => v != null);
      const opts = {
        width, height: 96,
        legend: { show: false },
        cursor: { drag: { x: false, y: false, setScale: false }, points: { show: false }, y: false },
        scales: {
          x: { time: false, range: [t0, t1] },
          y: {
            range: (u, lo, hi) => {
              if (finite.length === 0) return [0, 1];
              if (hi - lo < 1e-9) { const m = Math.max(Math.abs(hi) * 0.1, 1e-3); return [lo - m, hi + m]; }
              const pad = 0.08 * (hi - lo);
              return [lo - pad, hi + pad];
            },
          },
        },
        axes: [
          { size: 22, font: '10px system-ui, sans-serif', ticks: { size: 3 }, gap: 2,
            values: (u, v) => v.map((x) => `${+x.toFixed(2)}`) },
          { size: 46, font: '10px system-ui, sans-serif', ticks: { size: 3 }, gap: 2,
            values: (u, v) => v.map(fmt) },
        ],
        series: [
          {},
          { stroke: colour, width: 1.5, paths: uPlot.paths.stepped({ align: 1 }), spanGaps: false,
            points: { show: xs.length <= 60, size: 3, fill: colour } },
        ],
      };
      const u = new uPlot(opts, [xs, ys], holder);
      const cursor = document.createElement('div');
      cursor.className = 'tcursor';
      u.over.appendChild(cursor);
      const seek = (e) => {
        const rect = u.over.getBoundingClientRect();
        const t = u.posToVal(e.clientX - rect.left, 'x');
        if (Number.isFinite(t)) this.onSeek(Math.min(Math.max(t, t0), t1));
      };
      u.over.addEventListener('pointerdown', (e) => {
        seek(e);
        const move = (ev) => seek(ev);
        const up = () => { window.removeEventListener('pointermove', move); window.removeEventListener('pointerup', up); };
        window.addEventListener('pointermove', move);
        window.addEventListener('pointerup', up);
      });
      this.charts.push({ u, cursor, value, series: s, unit: s.unit });
    });
    if (typeof ResizeObserver !== 'undefined') {
      // Deferred a frame, so resizing the charts cannot re-trigger the observer
      // within one notification (a console error in Chromium).
      let queued = false;
      this.ro = new ResizeObserver(() => {
        if (queued) return;
        queued = true;
        requestAnimationFrame(() => { queued = false; this.resize(); });
      });
      this.ro.observe(panel);
    }
  }

  chartWidth() {
    return Math.max(160, Math.floor(this.panel.clientWidth - 16));
  }

  resize() {
    const w = this.chartWidth();
    for (const c of this.charts) if (Math.abs(c.u.width - w) > 1) c.u.setSize({ width: w, height: 96 });
    this.update(this.t ?? 0, this.di ?? -1);
  }

  /** Moves every cursor to t; di is the decision in force (for the value read-out). */
  update(t, di) {
    this.t = t; this.di = di;
    for (const c of this.charts) {
      const x = c.u.valToPos(t, 'x');
      c.cursor.style.transform = `translateX(${x.toFixed(1)}px)`;
      const v = di >= 0 ? c.series.values[di] : null;
      c.value.textContent = `${fmt(v)}${v != null && c.unit ? ' ' + c.unit : ''}`;
    }
  }
}
