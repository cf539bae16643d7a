// The stats overlay: delivered frames per second, request-to-frame latency (measured here, from
// sending a request to its frame's arrival, matched by request id), bytes per frame and the
// daemon's own timings, warp error and scalar quantisation error from the frame header, and for
// a moving grid the cost of its last change of grid (grid_ms: upload, and build when first shown).

import { PROTOCOL } from './protocol.js';

const WINDOW_MS = 2000;

export class Stats {
  constructor(element) {
    this.el = element;
    this.frames = []; // {at, bytes, latency}
    this.last = null;
    this.visible = !element.hidden;
    setInterval(() => this.render(), 500);
  }

  record({ header, sentAt, receivedAt }) {
    const latency = sentAt !== undefined && !header.playing ? receivedAt - sentAt : undefined;
    this.frames.push({ at: receivedAt, bytes: header.payload_bytes + PROTOCOL.frame.header_bytes, latency });
    this.prune(receivedAt);
    this.last = header;
    if (latency !== undefined) this.lastLatency = latency;
    if (header.grid_ms > 0) this.lastGridChange = { ms: header.grid_ms, step: header.step };
  }

  prune(now) {
    while (this.frames.length && now - this.frames[0].at > WINDOW_MS) this.frames.shift();
  }

  // Frames per second delivered over the last two seconds (0 once frames stop for a second).
  fps(now = performance.now()) {
    this.prune(now);
    const f = this.frames;
    if (f.length < 2 || now - f[f.length - 1].at > 1000) return 0;
    return ((f.length - 1) * 1000) / Math.max(f[f.length - 1].at - f[0].at, 1);
  }

  summary() {
    const lat = this.frames.map((f) => f.latency).filter((v) => v !== undefined).sort((a, b) => a - b);
    const h = this.last;
    return {
      fps: this.fps(),
      latencyMs: this.lastLatency,
      latencyMedianMs: lat.length ? lat[Math.floor(lat.length / 2)] : undefined,
      bytes: h ? h.payload_bytes + PROTOCOL.frame.header_bytes : undefined,
      size: h ? [h.width, h.height] : undefined,
      renderMs: h?.render_ms,
      serverMs: h ? h.queue_ms + h.render_ms + h.readback_ms + h.encode_ms : undefined,
      warpErrorPx: h?.warp_error_px,
      scalarError: h?.scalar_error,
      gridChange: this.lastGridChange,
    };
  }

  toggle(force) {
    this.visible = force ?? !this.visible;
    this.el.hidden = !this.visible;
    this.render();
  }

  render() {
    if (!this.visible) return;
    const s = this.summary();
    const ms = (v) => (v === undefined ? '–' : `${v.toFixed(v < 10 ? 1 : 0)} ms`);
    const rows = [
      ['fps', s.fps.toFixed(1)],
      ['latency', s.latencyMedianMs === undefined ? ms(s.latencyMs) : `${ms(s.latencyMs)} (median ${ms(s.latencyMedianMs)})`],
      ['frame', s.bytes === undefined ? '–' : `${(s.bytes / 1024).toFixed(1)} KiB, ${s.size.join('×')}`],
      ['render', s.renderMs === undefined ? '–' : `${ms(s.renderMs)} (daemon total ${ms(s.serverMs)})`],
      ['warp error', s.warpErrorPx === undefined ? '–' : `${s.warpErrorPx.toFixed(2)} px`],
      // The quantised scalars' bound (half a step, field units); 0: float32 scalars.
      ['scalar error', s.scalarError === undefined ? '–' : s.scalarError === 0 ? 'exact (float32)' : `± ${s.scalarError.toPrecision(3)}`],
    ];
    // Only a moving grid changes grid: the row would say nothing for the others.
    if (s.gridChange) rows.push(['grid change', `${ms(s.gridChange.ms)} (step ${s.gridChange.step})`]);
    this.el.replaceChildren(
      ...rows.map(([k, v]) => {
        const row = document.createElement('div');
        const key = document.createElement('span');
        key.textContent = k;
        const val = document.createElement('span');
        val.textContent = v;
        row.append(key, val);
        return row;
      }),
    );
  }
}
