// The orientation axes in a corner of the frame: the world's x (red), y (green) and z (blue)
// as the camera sees them, from the camera's own vectors (the same conventions as the daemon:
// forward = focal - position, right = forward × view up, up = right × forward).
import { clearedOverlay } from './display.js';

const AXES = [
  { name: 'x', v: [1, 0, 0], color: '#ff5a5a' },
  { name: 'y', v: [0, 1, 0], color: '#5ad75a' },
  { name: 'z', v: [0, 0, 1], color: '#6aa0ff' },
];

const sub = (a, b) => a.map((x, i) => x - b[i]);
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => {
  const n = Math.hypot(...a) || 1;
  return a.map((x) => x / n);
};

// Each axis on screen: [dx, dy] (y down) and its depth toward the viewer.
export function screenAxes(camera) {
  const forward = unit(sub(camera.focal_point, camera.position));
  const right = unit(cross(forward, camera.view_up));
  const up = cross(right, forward);
  return AXES.map((a) => ({ name: a.name, color: a.color, dx: dot(a.v, right), dy: -dot(a.v, up), depth: -dot(a.v, forward) }));
}

export class OrientationAxes {
  constructor(canvas) {
    this.canvas = canvas;
    this.axes = null;
  }

  set(camera) {
    this.axes = camera ? screenAxes(camera) : null;
    this.draw();
  }

  draw() {
    const c = this.canvas;
    const { ctx, dpr } = clearedOverlay(c);
    if (this.axes) this.paint(ctx, 0, 0, c.width, c.height, dpr);
  }

  // Paints the axes into the box (x, y, w, h), `scale` device pixels per CSS pixel; the axes
  // pointing away from the viewer are drawn first, so the near ones lie on top.
  paint(ctx, x, y, w, h, scale) {
    const cx = x + w / 2, cy = y + h / 2, len = 0.36 * Math.min(w, h);
    ctx.save();
    ctx.lineWidth = 2 * scale;
    ctx.font = `bold ${11 * scale}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    for (const a of [...this.axes].sort((p, q) => p.depth - q.depth)) {
      ctx.strokeStyle = a.color;
      ctx.fillStyle = a.color;
      ctx.beginPath();
      ctx.moveTo(cx, cy);
      ctx.lineTo(cx + a.dx * len, cy + a.dy * len);
      ctx.stroke();
      ctx.fillText(a.name, cx + a.dx * (len + 8 * scale), cy + a.dy * (len + 8 * scale));
    }
    ctx.restore();
  }
}
