// Pointer input on the view: mouse drag orbits (right button, middle button or Shift: pan),
// the wheel zooms, one finger orbits, two fingers pinch-zoom and pan. Reports camera changes as
// functions camera → camera, framed by start/end so the app can lower quality while the hand moves.
import { orbit, pan, zoom } from './camera.js';

const DEG_PER_PX = 0.4;
const WHEEL_END_MS = 250;

export class Interaction {
  // handlers: {start(), change(transform), end()}
  constructor(element, handlers) {
    this.el = element;
    this.h = handlers;
    this.pointers = new Map(); // pointerId -> {x, y}
    this.mode = null;
    this.active = false;
    this.wheelTimer = null;

    element.addEventListener('pointerdown', (e) => this.down(e));
    element.addEventListener('pointermove', (e) => this.move(e));
    element.addEventListener('pointerup', (e) => this.up(e));
    element.addEventListener('pointercancel', (e) => this.up(e));
    element.addEventListener('contextmenu', (e) => e.preventDefault());
    element.addEventListener('wheel', (e) => this.wheel(e), { passive: false });
  }

  begin() {
    if (!this.active) {
      this.active = true;
      this.h.start();
    }
  }

  finish() {
    if (this.active && this.pointers.size === 0 && !this.wheelTimer) {
      this.active = false;
      this.h.end();
    }
  }

  height() {
    return this.el.getBoundingClientRect().height || 1;
  }

  down(e) {
    this.el.focus({ preventScroll: true });
    this.el.setPointerCapture(e.pointerId);
    this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (this.pointers.size === 1) {
      const panning = e.button === 1 || e.button === 2 || e.shiftKey || e.ctrlKey;
      this.mode = panning ? 'pan' : 'orbit';
    } else {
      this.mode = 'pinch';
    }
    this.begin();
    e.preventDefault();
  }

  move(e) {
    const p = this.pointers.get(e.pointerId);
    if (!p) return;
    if (this.mode === 'pinch' && this.pointers.size >= 2) {
      const [a, b] = [...this.pointers.values()];
      const before = { d: Math.hypot(a.x - b.x, a.y - b.y), mx: (a.x + b.x) / 2, my: (a.y + b.y) / 2 };
      p.x = e.clientX;
      p.y = e.clientY;
      const [a2, b2] = [...this.pointers.values()];
      const d = Math.hypot(a2.x - b2.x, a2.y - b2.y);
      const mx = (a2.x + b2.x) / 2;
      const my = (a2.y + b2.y) / 2;
      const factor = before.d > 0 ? d / before.d : 1;
      const h = this.height();
      this.h.change((c) => pan(zoom(c, factor), mx - before.mx, my - before.my, h));
      return;
    }
    const dx = e.clientX - p.x;
    const dy = e.clientY - p.y;
    p.x = e.clientX;
    p.y = e.clientY;
    if (dx === 0 && dy === 0) return;
    if (this.mode === 'pan') {
      const h = this.height();
      this.h.change((c) => pan(c, dx, dy, h));
    } else if (this.mode === 'orbit') {
      this.h.change((c) => orbit(c, dx * DEG_PER_PX, -dy * DEG_PER_PX));
    }
  }

  up(e) {
    if (!this.pointers.delete(e.pointerId)) return;
    // Two fingers down to one: carry on orbiting with the remaining finger.
    this.mode = this.pointers.size === 1 ? 'orbit' : this.mode;
    if (this.pointers.size === 0) this.mode = null;
    this.finish();
  }

  wheel(e) {
    e.preventDefault();
    const unit = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? 400 : 1;
    const factor = Math.exp((-e.deltaY * unit) / 600);
    this.begin();
    this.h.change((c) => zoom(c, factor));
    clearTimeout(this.wheelTimer);
    this.wheelTimer = setTimeout(() => {
      this.wheelTimer = null;
      this.finish();
    }, WHEEL_END_MS);
  }
}
