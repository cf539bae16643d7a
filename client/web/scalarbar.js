// The scalar bar over the frame: the field's name, the colour map over the transfer function's
// range and tick marks at round values (1, 2 or 5 × a power of ten; powers of ten, and their 2
// and 5 multiples over few decades, under a log mapping), the range's ends labelled as well.
// Drawn by the browser (crisp text at any size) and, on Save image, into the saved picture.
import { colorAt, cssColor } from './colormaps.js';
import { clearedOverlay } from './display.js';
import { formatNumber } from './transfer.js';

// Round tick values inside [lo, hi] in the mapping's terms.
export function ticksFor(lo, hi, mapping, count = 5) {
  if (!(lo < hi)) return [];
  if (mapping === 'log' && lo > 0) {
    const out = [];
    const d0 = Math.floor(Math.log10(lo)), d1 = Math.ceil(Math.log10(hi));
    const multiples = d1 - d0 <= 2 ? [1, 2, 5] : [1];
    for (let d = d0; d <= d1; d++)
      for (const m of multiples) {
        const v = m * 10 ** d;
        if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) out.push(Number(v.toPrecision(12)));
      }
    return out;
  }
  const raw = (hi - lo) / count;
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw) ?? 10 * power;
  const out = [];
  for (let k = Math.ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k++) out.push(Number((k * step).toPrecision(12)));
  return out;
}

export class ScalarBar {
  constructor(canvas) {
    this.canvas = canvas;
    this.state = null; // {title, stops (colormaps.js), range, mapping}
    this.layout = null; // the last drawing: {title, ticks: [{value, label, y}], ...}
  }

  set(state) {
    this.state = state;
    this.draw();
  }

  // Where the value lies along the bar, 0 at the bottom (lo) and 1 at the top (hi).
  static position(value, [lo, hi], mapping) {
    if (mapping === 'log') return (Math.log10(value) - Math.log10(lo)) / (Math.log10(hi) - Math.log10(lo));
    return (value - lo) / (hi - lo);
  }

  // Draws into the overlay canvas at its on-screen size.
  draw() {
    const c = this.canvas;
    const { ctx, dpr } = clearedOverlay(c);
    if (!this.state) {
      this.layout = null;
      return;
    }
    this.layout = this.paint(ctx, 0, 0, c.width, c.height, dpr);
  }

  // Paints the bar into the box (x, y, w, h) of ctx, `scale` device pixels per CSS pixel;
  // returns what it drew (the tests read it from window.warpvis.scalarBar).
  paint(ctx, x, y, w, h, scale) {
    const { title, stops, range, mapping } = this.state;
    const [lo, hi] = range;
    const font = 11 * scale;
    const barW = 14 * scale, pad = 6 * scale;
    const top = y + font * 2.2, bottom = y + h - font;
    const barX = x + w - barW - pad;
    ctx.save();
    ctx.font = `${font}px system-ui, sans-serif`;
    ctx.textBaseline = 'middle';
    ctx.fillStyle = 'rgba(0, 0, 0, 0.45)';
    ctx.fillRect(x, y, w, h);
    // The colours, hi at the top.
    const rows = Math.max(1, Math.round(bottom - top));
    for (let r = 0; r < rows; r++) {
      ctx.fillStyle = cssColor(colorAt(stops, 1 - r / Math.max(rows - 1, 1)));
      ctx.fillRect(barX, top + r, barW, 1.5);
    }
    ctx.strokeStyle = 'rgba(255, 255, 255, 0.8)';
    ctx.lineWidth = Math.max(1, scale);
    ctx.strokeRect(barX, top, barW, bottom - top);
    ctx.fillStyle = '#fff';
    ctx.textAlign = 'right';
    ctx.fillText(title, x + w - pad, y + font * 0.9);
    const yOf = (v) => bottom - ScalarBar.position(v, range, mapping) * (bottom - top);
    const ticks = [];
    const mark = (v, label) => {
      const ty = yOf(v);
      ctx.beginPath();
      ctx.moveTo(barX - 4 * scale, ty);
      ctx.lineTo(barX, ty);
      ctx.stroke();
      ctx.fillText(label, barX - 6 * scale, ty);
      ticks.push({ value: v, label, y: ty });
    };
    // The ends, then the round values not too close to them to be read.
    mark(hi, formatNumber(hi));
    mark(lo, formatNumber(lo));
    for (const v of ticksFor(lo, hi, mapping)) {
      const ty = yOf(v);
      if (Math.abs(ty - yOf(lo)) > 1.2 * font && Math.abs(ty - yOf(hi)) > 1.2 * font) mark(v, formatNumber(v));
    }
    ctx.restore();
    return { title, stops, range: [lo, hi], mapping, ticks: ticks.sort((a, b) => a.value - b.value), bar: { x: barX, y: top, width: barW, height: bottom - top } };
  }
}
