// The transfer-function editor: the colour map (a preset, inverted or not; stops edited by hand
// or imported from ParaView's JSON), the scalar range, linear/log mapping and an opacity curve of
// draggable control points drawn over the field's histogram.
//
// Opacity points and colour stops are kept with t in [0, 1] across the range in mapping space (so
// a range change keeps their shape); toScene() turns them into the daemon's value points. A
// preset goes to the daemon by name (it renders with its own full table); edited or imported
// stops go as colour points.
// Events: 'change' {interactive} — interactive while a point is being dragged.
import {
  PRESET_NAMES, colorAt, cssColor, cssGradient, fromHex, parseParaViewColorMaps, stopsOf, toHex,
} from './colormaps.js';

const HIT_PX = 9;
export const DEFAULT_POINTS = [[0, 0], [1, 0.8]];

const mapValue = (mapping, v) => (mapping === 'log' ? Math.log10(v) : v);
const unmapValue = (mapping, m) => (mapping === 'log' ? 10 ** m : m);

export function formatNumber(v) {
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a >= 1e5 || a < 1e-3 ? v.toExponential(3) : Number(v.toPrecision(5)).toString();
}

export class TransferEditor extends EventTarget {
  // els: {preset, invert, importFile, importNote, stops, addStop, lo, hi, dataRange, log, curve
  // (canvas), colorbar, histNote}
  constructor(els) {
    super();
    this.els = els;
    // colors: null (the preset) or custom stops [[t, [r, g, b]], …]; colorName names them.
    this.state = {
      preset: 'viridis', invert: false, colors: null, colorName: null,
      range: [0, 1], mapping: 'linear', points: DEFAULT_POINTS.map((p) => [...p]),
    };
    this.imported = new Map(); // name -> stops, from ParaView JSON files
    this.data = null; // {lo, hi, positiveLo}
    this.histogram = null;
    this.selected = -1;
    this.dragging = -1;

    this.fillMapChoices();
    els.preset.addEventListener('change', () => {
      const v = els.preset.value;
      if (v.startsWith('imported:')) {
        const name = v.slice('imported:'.length);
        this.update({ colors: this.imported.get(name), colorName: name });
      } else if (PRESET_NAMES.includes(v)) this.update({ preset: v, colors: null, colorName: null });
    });
    els.invert.addEventListener('change', () => this.update({ invert: els.invert.checked }));
    els.importFile.addEventListener('change', async () => {
      const file = els.importFile.files[0];
      els.importFile.value = '';
      if (file) this.importColorMaps(await file.text(), file.name);
    });
    els.addStop.addEventListener('click', () => this.addStop());
    els.stops.addEventListener('focusout', (e) => {
      if (!els.stops.contains(e.relatedTarget)) setTimeout(() => this.renderStops(), 0);
    });
    const onRange = () => {
      const lo = Number(els.lo.value);
      const hi = Number(els.hi.value);
      if (Number.isFinite(lo) && Number.isFinite(hi)) this.update({ range: [lo, hi] });
    };
    els.lo.addEventListener('change', onRange);
    els.hi.addEventListener('change', onRange);
    els.dataRange.addEventListener('click', () => this.resetRange());
    els.log.addEventListener('change', () => this.setMapping(els.log.checked ? 'log' : 'linear'));
    this.bindCurve(els.curve);
    new ResizeObserver(() => this.draw()).observe(els.curve);
    this.render();
  }

  // Validation in plain words; null when the function can be sent.
  problem() {
    const [lo, hi] = this.state.range;
    if (!(lo < hi)) return `the range's low end (${formatNumber(lo)}) must be below its high end (${formatNumber(hi)})`;
    if (this.state.mapping === 'log' && !(lo > 0)) return `a log mapping needs a range above 0 (the low end is ${formatNumber(lo)})`;
    return null;
  }

  // The `transfer` of a scene request: the preset (by name) or the colour stops over the range,
  // with our opacity points.
  toScene() {
    const { preset, invert, colors, range, mapping, points } = this.state;
    const [lo, hi] = range;
    const mlo = mapValue(mapping, lo);
    const mhi = mapValue(mapping, hi);
    // Values of t across the range, sorted and inside it despite rounding; the ends exact.
    const valuesOf = (ts) => {
      let last = lo;
      return ts.map((t, i) => {
        let v = t <= 0 && i === 0 ? lo : t >= 1 && i === ts.length - 1 ? hi : unmapValue(mapping, mlo + t * (mhi - mlo));
        v = Math.min(Math.max(v, last, lo), hi);
        last = v;
        return v;
      });
    };
    const ov = valuesOf(points.map(([t], i) => (i === 0 ? 0 : i === points.length - 1 ? 1 : t)));
    const opacity = points.map(([, a], i) => [ov[i], Math.round(a * 1000) / 1000]);
    if (!colors) return { preset, invert, range: [lo, hi], mapping, opacity };
    const stops = stopsOf(this.state);
    const cv = valuesOf(stops.map(([t]) => t));
    const color = stops.map(([, c], i) => [cv[i], ...c.map((x) => Math.round(x * 1e4) / 1e4)]);
    return { color, opacity, mapping };
  }

  getState() {
    const s = this.state;
    return {
      ...s, range: [...s.range], points: s.points.map((p) => [...p]),
      colors: s.colors ? s.colors.map(([t, c]) => [t, [...c]]) : null,
    };
  }

  // Replaces the state (from the URL or a restore) without emitting 'change'.
  setState(s) {
    const next = { ...this.state, ...s };
    if (!PRESET_NAMES.includes(next.preset)) next.preset = 'viridis';
    if (next.mapping !== 'log') next.mapping = 'linear';
    next.invert = Boolean(next.invert);
    next.points = normalizePoints(next.points);
    next.colors = normalizeStops(next.colors);
    if (!next.colors) next.colorName = null;
    this.state = next;
    this.render();
  }

  // --- the colour map -------------------------------------------------------------------------

  fillMapChoices() {
    const { preset } = this.els;
    const options = PRESET_NAMES.map((n) => new Option(n, n));
    for (const name of this.imported.keys()) options.push(new Option(`${name} (imported)`, `imported:${name}`));
    options.push(new Option('custom (edited)', 'custom'));
    preset.replaceChildren(...options);
    preset.lastElementChild.hidden = true;
  }

  // Adds the usable maps of a ParaView JSON file to the choices and shows the first; what could
  // not be used is said in the note under them.
  importColorMaps(text, fileName) {
    const note = this.els.importNote;
    let result;
    try {
      result = parseParaViewColorMaps(text);
    } catch (err) {
      note.textContent = `${fileName}: ${err.message}.`;
      note.classList.add('bad');
      return false;
    }
    for (const m of result.maps) this.imported.set(m.name, m.stops);
    this.fillMapChoices();
    const first = result.maps[0];
    note.textContent = `${fileName}: ${result.maps.length} map${result.maps.length > 1 ? 's' : ''} imported` +
      (result.notes.length ? `; ${result.notes.join('; ')}` : '') + '.';
    note.classList.toggle('bad', false);
    this.update({ colors: first.stops, colorName: first.name, invert: false });
    return true;
  }

  // Editing starts from the map shown (inversion included) and makes it a custom map.
  editStops(change) {
    const stops = stopsOf(this.state).map(([t, c]) => [t, [...c]]);
    change(stops);
    stops.sort((a, b) => a[0] - b[0]);
    this.update({ colors: stops, colorName: 'custom', invert: false });
  }

  // A new stop in the middle of the widest gap, with the colour the map has there.
  addStop() {
    this.editStops((stops) => {
      let at = 0;
      for (let i = 1; i < stops.length - 1; i++) if (stops[i + 1][0] - stops[i][0] > stops[at + 1][0] - stops[at][0]) at = i;
      const t = (stops[at][0] + stops[at + 1][0]) / 2;
      stops.splice(at + 1, 0, [t, colorAt(stops, t)]);
    });
  }

  // The stops as rows: position, colour and a remove button (at least two stay). Not rebuilt
  // while one of its inputs has the focus (a colour picker would close under the user's hand):
  // when the focus leaves the list instead.
  renderStops() {
    const list = this.els.stops;
    const active = document.activeElement;
    if (list.contains(active) && active.tagName === 'INPUT') return;
    const stops = stopsOf(this.state);
    list.replaceChildren(...stops.map(([t, c], i) => {
      const row = document.createElement('div');
      row.className = 'stop';
      const pos = Object.assign(document.createElement('input'), { type: 'number', min: 0, max: 1, step: 0.01, value: String(Number(t.toFixed(4))) });
      pos.setAttribute('aria-label', `Stop ${i + 1} position (0..1 across the range)`);
      pos.addEventListener('change', () => {
        const v = Number(pos.value);
        if (Number.isFinite(v)) this.editStops((s) => { s[i][0] = Math.min(Math.max(v, 0), 1); });
      });
      const color = Object.assign(document.createElement('input'), { type: 'color', value: toHex(c) });
      color.setAttribute('aria-label', `Stop ${i + 1} colour`);
      color.addEventListener('input', () => this.editStops((s) => { s[i][1] = fromHex(color.value); }));
      const remove = Object.assign(document.createElement('button'), { type: 'button', textContent: '×', disabled: stops.length <= 2 });
      remove.setAttribute('aria-label', `Remove stop ${i + 1}`);
      remove.addEventListener('click', () => this.editStops((s) => s.splice(i, 1)));
      row.append(pos, color, remove);
      return row;
    }));
  }

  // The field's range (from a linear histogram) and its smallest positive value (from a log one).
  setDataRange(data) {
    this.data = { ...this.data, ...data };
    this.render();
  }

  setHistogram(h) {
    this.histogram = h;
    this.draw();
  }

  resetRange() {
    if (!this.data) return;
    let lo = this.data.lo;
    if (this.state.mapping === 'log' && !(lo > 0)) lo = this.data.positiveLo ?? this.data.hi / 1000;
    this.update({ range: [lo, this.data.hi] });
  }

  setMapping(mapping) {
    const range = [...this.state.range];
    if (mapping === 'log' && !(range[0] > 0)) {
      const positive = this.data?.positiveLo;
      range[0] = positive > 0 && positive < range[1] ? positive : range[1] / 1000;
    }
    this.update({ mapping, range });
    this.dispatchEvent(new CustomEvent('mapping', { detail: { mapping } }));
  }

  update(partial, interactive = false) {
    this.state = { ...this.state, ...partial };
    this.render();
    this.dispatchEvent(new CustomEvent('change', { detail: { interactive } }));
  }

  render() {
    const { els, state } = this;
    const custom = state.colors && !this.imported.has(state.colorName);
    els.preset.lastElementChild.hidden = !custom;
    els.preset.value = !state.colors ? state.preset : custom ? 'custom' : `imported:${state.colorName}`;
    els.invert.checked = state.invert;
    if (document.activeElement !== els.lo) els.lo.value = formatNumber(state.range[0]);
    if (document.activeElement !== els.hi) els.hi.value = formatNumber(state.range[1]);
    els.log.checked = state.mapping === 'log';
    els.colorbar.style.background = cssGradient(stopsOf(state));
    this.renderStops();
    this.draw();
  }

  // --- the opacity curve -------------------------------------------------------------------

  canvasPoint(i) {
    const c = this.els.curve;
    const [t, a] = this.state.points[i];
    return [t * (c.clientWidth - 1), (1 - a) * (c.clientHeight - 1)];
  }

  hit(x, y) {
    let best = -1;
    let bestD = HIT_PX;
    this.state.points.forEach((_, i) => {
      const [px, py] = this.canvasPoint(i);
      const d = Math.hypot(px - x, py - y);
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    });
    return best;
  }

  // Moves point i to (t, a), keeping the ends at t = 0 and 1 and the order of the points.
  movePoint(i, t, a) {
    const points = this.state.points.map((p) => [...p]);
    const n = points.length;
    if (i === 0) t = 0;
    else if (i === n - 1) t = 1;
    else t = Math.min(Math.max(t, points[i - 1][0] + 1e-3), points[i + 1][0] - 1e-3);
    points[i] = [t, Math.min(Math.max(a, 0), 1)];
    return points;
  }

  bindCurve(canvas) {
    const pos = (e) => {
      const r = canvas.getBoundingClientRect();
      return [e.clientX - r.left, e.clientY - r.top, r.width, r.height];
    };
    canvas.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      const [x, y, w, h] = pos(e);
      let i = this.hit(x, y);
      if (i < 0) {
        // A new point on the curve's x, where the pointer is.
        const t = Math.min(Math.max(x / w, 0), 1);
        const points = this.state.points.map((p) => [...p]);
        i = points.findIndex((p) => p[0] > t);
        if (i <= 0) return;
        points.splice(i, 0, [t, Math.min(Math.max(1 - y / h, 0), 1)]);
        this.state.points = points;
      }
      this.selected = i;
      this.dragging = i;
      canvas.setPointerCapture(e.pointerId);
      this.update({}, true);
      e.preventDefault();
    });
    canvas.addEventListener('pointermove', (e) => {
      if (this.dragging < 0) return;
      const [x, y, w, h] = pos(e);
      this.update({ points: this.movePoint(this.dragging, x / w, 1 - y / h) }, true);
    });
    const end = () => {
      if (this.dragging < 0) return;
      this.dragging = -1;
      this.update({});
    };
    canvas.addEventListener('pointerup', end);
    canvas.addEventListener('pointercancel', end);
    const remove = (e) => {
      const [x, y] = pos(e);
      const i = this.hit(x, y);
      if (i > 0 && i < this.state.points.length - 1) {
        e.preventDefault();
        this.removePoint(i);
      }
    };
    canvas.addEventListener('dblclick', remove);
    canvas.addEventListener('contextmenu', remove);
    canvas.addEventListener('keydown', (e) => this.onKey(e));
  }

  removePoint(i) {
    const points = this.state.points.filter((_, k) => k !== i);
    this.selected = Math.min(i, points.length - 1);
    this.update({ points });
  }

  // Keyboard: PageUp/PageDown pick a point, arrows move it, Insert adds one, Delete removes it.
  onKey(e) {
    const n = this.state.points.length;
    if (this.selected < 0 || this.selected >= n) this.selected = 0;
    const i = this.selected;
    const [t, a] = this.state.points[i];
    const step = e.shiftKey ? 0.1 : 0.02;
    let handled = true;
    switch (e.key) {
      case 'PageUp': this.selected = (i + 1) % n; this.draw(); break;
      case 'PageDown': this.selected = (i + n - 1) % n; this.draw(); break;
      case 'ArrowLeft': this.update({ points: this.movePoint(i, t - step, a) }); break;
      case 'ArrowRight': this.update({ points: this.movePoint(i, t + step, a) }); break;
      case 'ArrowUp': this.update({ points: this.movePoint(i, t, a + step) }); break;
      case 'ArrowDown': this.update({ points: this.movePoint(i, t, a - step) }); break;
      case 'Insert': {
        const j = i === n - 1 ? i - 1 : i;
        const points = this.state.points.map((p) => [...p]);
        const mid = [(points[j][0] + points[j + 1][0]) / 2, (points[j][1] + points[j + 1][1]) / 2];
        points.splice(j + 1, 0, mid);
        this.selected = j + 1;
        this.update({ points });
        break;
      }
      case 'Delete':
      case 'Backspace':
        if (i > 0 && i < n - 1) this.removePoint(i);
        break;
      default: handled = false;
    }
    if (handled) {
      e.preventDefault();
      e.stopPropagation();
    }
  }

  draw() {
    const canvas = this.els.curve;
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    if (!w || !h) return;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    this.drawHistogram(ctx, w, h);

    // The curve, filled with the colour map's colours weighted by opacity.
    const pts = this.state.points.map((_, i) => this.canvasPoint(i));
    const grad = ctx.createLinearGradient(0, 0, w, 0);
    const stops = stopsOf(this.state);
    for (let k = 0; k <= 10; k++) grad.addColorStop(k / 10, cssColor(colorAt(stops, k / 10), 0.55));
    ctx.beginPath();
    ctx.moveTo(0, h);
    for (const [x, y] of pts) ctx.lineTo(x, y);
    ctx.lineTo(w, h);
    ctx.closePath();
    ctx.fillStyle = grad;
    ctx.fill();
    ctx.beginPath();
    pts.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.strokeStyle = '#e6e6e6';
    ctx.lineWidth = 1.5;
    ctx.stroke();
    pts.forEach(([x, y], i) => {
      ctx.beginPath();
      ctx.arc(x, y, i === this.selected ? 5.5 : 4, 0, 2 * Math.PI);
      ctx.fillStyle = i === this.selected ? '#ffd54f' : '#ffffff';
      ctx.fill();
      ctx.strokeStyle = '#111418';
      ctx.lineWidth = 1;
      ctx.stroke();
    });
  }

  // Bars of log(1 + count), placed on the editor's axis (the range in mapping space).
  drawHistogram(ctx, w, h) {
    const hist = this.histogram;
    if (this.els.histNote) this.els.histNote.textContent = hist ? `histogram of ${hist.field}, step ${hist.step}${hist.log ? ' (log10 values)' : ''}; bar heights log scale` : 'no histogram yet';
    if (!hist || !hist.counts?.length) return;
    const { mapping, range } = this.state;
    if (mapping === 'log' && !(range[0] > 0)) return;
    const mlo = mapValue(mapping, range[0]);
    const mhi = mapValue(mapping, range[1]);
    if (!(mhi > mlo)) return;
    const hlo = hist.log ? Math.log10(hist.lo) : hist.lo;
    const hhi = hist.log ? Math.log10(hist.hi) : hist.hi;
    // A histogram of the other mapping (still loading) is drawn on its own axis, not ours.
    const sameAxis = hist.log === (mapping === 'log');
    const n = hist.counts.length;
    const top = Math.log1p(Math.max(...hist.counts));
    ctx.fillStyle = 'rgb(159 179 200 / 0.35)';
    for (let i = 0; i < n; i++) {
      const a = hlo + (i / n) * (hhi - hlo);
      const b = hlo + ((i + 1) / n) * (hhi - hlo);
      const x0 = sameAxis ? ((a - mlo) / (mhi - mlo)) * w : (i / n) * w;
      const x1 = sameAxis ? ((b - mlo) / (mhi - mlo)) * w : ((i + 1) / n) * w;
      if (x1 < 0 || x0 > w) continue;
      const bh = top > 0 ? (Math.log1p(hist.counts[i]) / top) * (h - 2) : 0;
      ctx.fillRect(x0, h - bh, Math.max(1, x1 - x0 - 0.5), bh);
    }
  }
}

// Sorted [t, alpha] points in [0, 1] with the ends at t = 0 and 1; the default when unusable.
export function normalizePoints(points) {
  if (!Array.isArray(points) || points.length < 2) return DEFAULT_POINTS.map((p) => [...p]);
  const clean = points
    .filter((p) => Array.isArray(p) && p.length === 2 && p.every(Number.isFinite))
    .map(([t, a]) => [Math.min(Math.max(t, 0), 1), Math.min(Math.max(a, 0), 1)])
    .sort((p, q) => p[0] - q[0]);
  if (clean.length < 2) return DEFAULT_POINTS.map((p) => [...p]);
  clean[0][0] = 0;
  clean[clean.length - 1][0] = 1;
  return clean;
}

// Sorted colour stops [t, [r, g, b]] in [0, 1] (at least two); null when unusable or absent.
export function normalizeStops(stops) {
  if (!Array.isArray(stops)) return null;
  const clean = stops
    .filter((s) => Array.isArray(s) && s.length === 2 && Number.isFinite(s[0]) && Array.isArray(s[1]) &&
      s[1].length === 3 && s[1].every(Number.isFinite))
    .map(([t, c]) => [Math.min(Math.max(t, 0), 1), c.map((v) => Math.min(Math.max(v, 0), 1))])
    .sort((a, b) => a[0] - b[0]);
  return clean.length >= 2 ? clean : null;
}
