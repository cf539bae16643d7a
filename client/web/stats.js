// The stats overlay: delivered frames per second, request-to-frame latency (measured here, from
// sending a request to its frame's arrival, matched by request id), bytes per frame and the
// daemon's own timings, warp error and scalar quantisation error from the frame header, and for
// a moving grid the cost of its last change of grid (grid_ms: upload, and build when first shown).
// The moving frames' codec (video.js) too: the bitrate of every frame's payload over the last two
// seconds and the decoder's time per video frame, or why the frames are JPEG when video was asked.

import { PROTOCOL } from './protocol.js';
import { VIDEO_NAMES } from './video.js';

const WINDOW_MS = 2000;

export class Stats {
  constructor(element) {
    this.el = element;
    this.frames = []; // {at, bytes, payload, latency}
    this.last = null;
    this.video = { format: null, note: null, codec: null };
    this.decodeMs = [];
    this.visible = !element.hidden;
    setInterval(() => this.render(), 500);
  }

  record({ header, sentAt, receivedAt }) {
    const latency = sentAt !== undefined && !header.playing ? receivedAt - sentAt : undefined;
    this.frames.push({ at: receivedAt, bytes: header.payload_bytes + PROTOCOL.frame.header_bytes, payload: header.payload_bytes, latency });
    this.prune(receivedAt);
    this.last = header;
    if (latency !== undefined) this.lastLatency = latency;
    if (header.grid_ms > 0) this.lastGridChange = { ms: header.grid_ms, step: header.step };
  }

  // The codec of the moving frames: format null is JPEG, with `note` saying why when video was
  // asked for; `codec` the decoder's codec string once known.
  setVideo({ format = null, note = null, codec = null }) {
    this.video = { format, note, codec };
    this.decodeMs = [];
    this.lastDecodeMs = undefined;
  }

  // A video frame's time from decode() to the decoder's output.
  recordDecode(ms, codec) {
    this.lastDecodeMs = ms;
    this.decodeMs.push(ms);
    if (this.decodeMs.length > 30) this.decodeMs.shift();
    if (codec) this.video.codec = codec;
  }

  // Payload bits per second over the last two seconds (every frame, video or not: what the
  // link carried).
  bitrate(now = performance.now()) {
    this.prune(now);
    return (8 * this.frames.reduce((sum, f) => sum + f.payload, 0)) / (WINDOW_MS / 1000);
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
      bitsPerSecond: this.bitrate(),
      video: this.video.format ? { ...this.video, decodeMs: this.lastDecodeMs, decodeMedianMs: median(this.decodeMs) } : null,
      videoNote: this.video.note,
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
    rows.push(['bitrate', bitrateText(s.bitsPerSecond)]);
    if (s.video) {
      rows.push(['video', `${VIDEO_NAMES[s.video.format]}${s.video.codec ? ` (${s.video.codec})` : ''} while moving`]);
      rows.push(['decode', s.video.decodeMedianMs === undefined ? ms(s.video.decodeMs) : `${ms(s.video.decodeMs)} (median ${ms(s.video.decodeMedianMs)})`]);
    }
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
    // Why the frames are JPEG though video was asked for: a sentence, not a row.
    if (s.videoNote) {
      const note = document.createElement('p');
      note.className = 'note';
      note.textContent = s.videoNote;
      this.el.append(note);
    }
  }
}

function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.floor(s.length / 2)] : undefined;
}

function bitrateText(bits) {
  if (!(bits > 0)) return '–';
  return bits >= 1e6 ? `${(bits / 1e6).toFixed(bits < 1e7 ? 2 : 1)} Mbit/s` : `${(bits / 1e3).toFixed(0)} kbit/s`;
}
