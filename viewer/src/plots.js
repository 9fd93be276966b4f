// Time plots of log.csv columns on 2D canvases: the curve (min/max per pixel column, so 20 000
// rows draw as fast as 200), an optional limit line, and a cursor at the current frame's time.
// Clicking or dragging on a plot calls onPick(t).

const PAD = { left: 46, right: 8, top: 18, bottom: 18 };

function niceRange(lo, hi) {
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [0, 1];
  if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
    const d = Math.abs(hi) > 0 ? Math.abs(hi) * 0.1 : 1;
    return [lo - d, hi + d];
  }
  const pad = 0.05 * (hi - lo);
  return [lo - pad, hi + pad];
}

function fmt(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e4 || a < 1e-3) return v.toExponential(1);
  return Number(v.toPrecision(3)).toString();
}

export class Plot {
  constructor(parent, { title, t, y, limit, color, onPick }) {
    this.title = title;
    this.t = t;
    this.y = y;
    this.limit = limit;
    this.color = color || '#4aa3ff';
    this.onPick = onPick;
    this.cursorT = t.length ? t[0] : 0;
    this.el = document.createElement('div');
    this.el.className = 'plot';
    this.canvas = document.createElement('canvas');
    this.el.appendChild(this.canvas);
    parent.appendChild(this.el);
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < y.length; ++i) {
      const v = y[i];
      if (Number.isFinite(v)) {
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
    if (limit !== undefined && Number.isFinite(limit)) hi = Math.max(hi, limit), lo = Math.min(lo, limit);
    this.finite = lo <= hi;
    this.yRange = niceRange(lo, hi);
    this.tRange = t.length ? [t[0], t[t.length - 1] > t[0] ? t[t.length - 1] : t[0] + 1] : [0, 1];
    let dragging = false;
    const pick = (ev) => {
      const r = this.canvas.getBoundingClientRect();
      const x = ev.clientX - r.left;
      const u = (x - PAD.left) / Math.max(1, r.width - PAD.left - PAD.right);
      const tt = this.tRange[0] + Math.min(1, Math.max(0, u)) * (this.tRange[1] - this.tRange[0]);
      if (this.onPick) this.onPick(tt);
    };
    this.canvas.addEventListener('pointerdown', (ev) => {
      dragging = true;
      this.canvas.setPointerCapture(ev.pointerId);
      pick(ev);
    });
    this.canvas.addEventListener('pointermove', (ev) => dragging && pick(ev));
    this.canvas.addEventListener('pointerup', () => (dragging = false));
    this.resize();
  }

  resize() {
    const r = this.el.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.w = Math.max(50, Math.floor(r.width));
    this.h = Math.max(40, Math.floor(r.height));
    this.canvas.width = Math.floor(this.w * dpr);
    this.canvas.height = Math.floor(this.h * dpr);
    this.canvas.style.width = this.w + 'px';
    this.canvas.style.height = this.h + 'px';
    this.dpr = dpr;
    this.columns();
    this.draw();
  }

  xOf(t) {
    const [a, b] = this.tRange;
    return PAD.left + ((t - a) / (b - a)) * (this.w - PAD.left - PAD.right);
  }
  yOf(v) {
    const [a, b] = this.yRange;
    return this.h - PAD.bottom - ((v - a) / (b - a)) * (this.h - PAD.top - PAD.bottom);
  }

  // Min and max of the finite values per pixel column (NaN where a column has none).
  columns() {
    const n = Math.max(1, Math.floor(this.w - PAD.left - PAD.right));
    this.colMin = new Float32Array(n).fill(NaN);
    this.colMax = new Float32Array(n).fill(NaN);
    const { t, y } = this;
    const [a, b] = this.tRange;
    for (let i = 0; i < t.length; ++i) {
      const v = y[i];
      if (!Number.isFinite(v)) continue;
      const c = Math.min(n - 1, Math.max(0, Math.floor(((t[i] - a) / (b - a)) * n)));
      if (!(this.colMin[c] <= v)) this.colMin[c] = v;
      if (!(this.colMax[c] >= v)) this.colMax[c] = v;
    }
  }

  setCursor(t) {
    this.cursorT = t;
    this.draw();
  }

  cursorX() {
    return this.xOf(this.cursorT);
  }

  draw() {
    const g = this.canvas.getContext('2d');
    g.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    g.clearRect(0, 0, this.w, this.h);
    g.fillStyle = '#15181d';
    g.fillRect(0, 0, this.w, this.h);
    g.font = '11px system-ui, sans-serif';
    g.fillStyle = '#c8ccd2';
    g.textBaseline = 'top';
    g.fillText(this.title, PAD.left, 3);
    // Axes and y labels.
    g.strokeStyle = '#3a3f47';
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(PAD.left, PAD.top);
    g.lineTo(PAD.left, this.h - PAD.bottom);
    g.lineTo(this.w - PAD.right, this.h - PAD.bottom);
    g.stroke();
    g.fillStyle = '#8b919a';
    g.textBaseline = 'middle';
    g.textAlign = 'right';
    const [ya, yb] = this.yRange;
    for (const v of [ya, (ya + yb) / 2, yb]) g.fillText(fmt(v), PAD.left - 4, this.yOf(v));
    g.textAlign = 'left';
    g.textBaseline = 'top';
    g.fillText(fmt(this.tRange[0]) + ' s', PAD.left, this.h - PAD.bottom + 3);
    g.textAlign = 'right';
    g.fillText(fmt(this.tRange[1]) + ' s', this.w - PAD.right, this.h - PAD.bottom + 3);
    g.textAlign = 'left';
    if (!this.finite) {
      g.fillStyle = '#8b919a';
      g.fillText('no finite values', PAD.left + 8, this.h / 2);
    }
    if (this.limit !== undefined && Number.isFinite(this.limit)) {
      g.strokeStyle = '#d9534f';
      g.setLineDash([4, 3]);
      g.beginPath();
      g.moveTo(PAD.left, this.yOf(this.limit));
      g.lineTo(this.w - PAD.right, this.yOf(this.limit));
      g.stroke();
      g.setLineDash([]);
    }
    // The curve: a vertical stroke per column from min to max, joined to the next column.
    g.strokeStyle = this.color;
    g.lineWidth = 1.25;
    g.beginPath();
    let open = false;
    for (let c = 0; c < this.colMin.length; ++c) {
      const lo = this.colMin[c];
      if (Number.isNaN(lo)) continue;
      const x = PAD.left + c + 0.5;
      if (!open) g.moveTo(x, this.yOf(lo)), (open = true);
      else g.lineTo(x, this.yOf(lo));
      g.lineTo(x, this.yOf(this.colMax[c]));
    }
    g.stroke();
    // Cursor: two device-independent pixels wide, on whole pixels, so that it stays crisp.
    const x = Math.round(this.cursorX());
    g.fillStyle = '#ffcc33';
    g.fillRect(x - 1, PAD.top, 2, this.h - PAD.top - PAD.bottom);
  }
}
