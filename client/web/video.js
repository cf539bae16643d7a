// Video frames: the moving frames (a drag's, played ones) as the daemon's H.264 or VP9 stream,
// decoded by WebCodecs' VideoDecoder. A video packet only decodes after the packets before it back
// to a keyframe, so every one is fed in arrival order (no latest-wins here, unlike JPEG); before
// the first keyframe, or once the decoder has failed, deltas are dropped and the daemon is asked
// for one keyframe. A codec the browser cannot decode is given up, and the app goes back to JPEG.

export const VIDEO_NAMES = { h264: 'H.264', vp9: 'VP9' };
export const CODEC_CHOICES = ['auto', 'h264', 'vp9', 'jpeg'];

// What isConfigSupported is asked: H.264 High at level 3.1 (libx264's profile for 8-bit 4:2:0; the
// stream's own level comes from its SPS), VP9 profile 0 at level 4.1, 8 bits.
const PROBE = { h264: 'avc1.64001f', vp9: 'vp09.00.41.08' };

// VP9's colour spaces (its header's color_space) as WebCodecs names them; 0 (unknown), 4 and 6
// are left to the decoder.
const VP9_COLOUR = {
  1: { primaries: 'bt470bg', transfer: 'smpte170m', matrix: 'bt470bg' },
  2: { primaries: 'bt709', transfer: 'bt709', matrix: 'bt709' },
  3: { primaries: 'smpte170m', transfer: 'smpte170m', matrix: 'smpte170m' },
  5: { primaries: 'bt2020', transfer: 'bt709', matrix: 'bt2020-ncl' },
  7: { primaries: 'bt709', transfer: 'iec61966-2-1', matrix: 'rgb' },
};

// After this many failures in a row with no frame decoded in between the codec is given up: a
// stream that fails on every keyframe would otherwise ask for keyframes forever.
const MAX_FAILURES = 3;
const DECODE_TIMES = 30; // decode times kept for the median

export function isVideo(encoding) {
  return encoding === 'h264' || encoding === 'vp9';
}

// `avc1.PPCCLL` (profile_idc, constraint flags, level_idc in hex) from the first SPS (NAL unit
// type 7) of an Annex B packet; null when it has none. Those three bytes follow the NAL header
// directly and cannot hold an emulation-prevention byte (profile_idc and level_idc are never 0).
export function avcCodecOf(bytes) {
  for (let i = 0; i + 6 < bytes.length; i++) {
    if (bytes[i] !== 0 || bytes[i + 1] !== 0 || bytes[i + 2] !== 1) continue;
    const nal = i + 3;
    if ((bytes[nal] & 0x1f) === 7) {
      const hex = (b) => b.toString(16).padStart(2, '0');
      return `avc1.${hex(bytes[nal + 1])}${hex(bytes[nal + 2])}${hex(bytes[nal + 3])}`;
    }
    i = nal;
  }
  return null;
}

// The decoder's configuration from a VP9 keyframe's uncompressed header: the codec string of its
// profile and bit depth, and its colour space. Chromium takes a short codec string's defaults
// (BT.709, limited range) over the header's, so a full-range stream (the daemon's) would decode
// washed out and too dark in the blues unless the header's range is passed as colorSpace.
// Null when the packet is no keyframe.
export function vp9ConfigOf(bytes) {
  let bit = 0;
  const read = (n) => {
    let v = 0;
    for (let k = 0; k < n; k++, bit++) v = (v << 1) | ((bytes[bit >> 3] >> (7 - (bit & 7))) & 1);
    return v;
  };
  if (bytes.length < 6 || read(2) !== 2) return null; // frame_marker
  const profile = read(1) | (read(1) << 1);
  if (profile === 3) read(1);
  if (read(1)) return null; // show_existing_frame
  if (read(1) !== 0) return null; // frame_type: not a keyframe
  read(2); // show_frame, error_resilient_mode
  if (read(24) !== 0x498342) return null; // frame_sync_code
  const depth = profile >= 2 ? (read(1) ? 12 : 10) : 8;
  const space = read(3);
  const fullRange = space === 7 || read(1) === 1;
  const pad = (n) => String(n).padStart(2, '0');
  const config = { codec: `vp09.${pad(profile)}.41.${pad(depth)}` };
  if (VP9_COLOUR[space]) config.colorSpace = { ...VP9_COLOUR[space], fullRange };
  return config;
}

async function supported(format) {
  if (typeof VideoDecoder === 'undefined') return false;
  try {
    const answer = await VideoDecoder.isConfigSupported({ codec: PROBE[format], optimizeForLatency: true });
    return Boolean(answer?.supported);
  } catch {
    return false;
  }
}

// The format of the moving frames for a choice of the URL (`codec`): {format: 'h264'|'vp9'|null,
// note}; null is JPEG, and `note` then says in plain words why, when video was wanted.
export async function chooseCodec(choice) {
  if (choice === 'jpeg') return { format: null, note: null };
  const wanted = choice === 'vp9' || choice === 'h264' ? [choice] : ['h264', 'vp9'];
  for (const f of wanted) if (await supported(f)) return { format: f, note: null };
  // WebCodecs exists only in a secure context (https, or http on localhost).
  const why = typeof VideoDecoder !== 'undefined' ? ''
    : window.isSecureContext ? ' (it has no WebCodecs video decoder)' : ' on a page that is not https (WebCodecs needs it)';
  const what = wanted.length > 1 ? 'neither H.264 nor VP9 is' : `${VIDEO_NAMES[wanted[0]]} is not`;
  return { format: null, note: `video: ${what} supported by this browser${why} — JPEG frames` };
}

// One session's stream of one format. `draw(frame, header, context, ms)` gets each decoded
// VideoFrame (and must close it) with the header and context given to decode() and the decode
// time; `keyframe()` asks the daemon for a keyframe; `refused(note)`: the codec cannot be decoded.
export class VideoPath {
  constructor(format, { draw, keyframe, refused }) {
    this.format = format;
    this.callbacks = { draw, keyframe, refused };
    this.decoder = null;
    this.codec = null; // the codec string of the stream's last keyframe
    this.configured = null; // the decoder's configuration (JSON)
    this.waitingForKey = true;
    this.asked = false; // a keyframe was asked for since the last one arrived
    this.failures = 0;
    this.nextTimestamp = 0;
    this.pending = new Map(); // chunk timestamp -> {header, context, at}
    this.decodeMs = [];
    this.gaveUp = false;
    this.counts = { fed: 0, decoded: 0, dropped: 0, keyframes: 0, keyframesAsked: 0, errors: 0 };
  }

  // The next packet of the stream, in arrival order.
  decode(header, context) {
    if (this.gaveUp || header.encoding !== this.format) return;
    if (this.decoder && this.decoder.state === 'closed') this.lost();
    if (header.keyframe) {
      // H.264's colour space is in its SPS (the decoder reads it); VP9's is passed on.
      const config = this.format === 'h264' ? { codec: avcCodecOf(header.payload) } : vp9ConfigOf(header.payload);
      if (!config?.codec) return this.drop(); // a keyframe without its SPS or header: ask for another
      if (!this.configure(config)) return;
      this.waitingForKey = false;
      this.asked = false;
      this.counts.keyframes += 1;
    } else if (this.waitingForKey) {
      return this.drop();
    }
    const timestamp = this.nextTimestamp++;
    this.pending.set(timestamp, { header, context, at: performance.now() });
    try {
      this.decoder.decode(new EncodedVideoChunk({ type: header.keyframe ? 'key' : 'delta', timestamp, data: header.payload }));
      this.counts.fed += 1;
    } catch (err) {
      this.pending.delete(timestamp);
      this.failed(err);
    }
  }

  // A decoder configured for `config` (a new one after a failure); false when it is refused.
  configure(config) {
    if (!this.decoder) {
      this.decoder = new VideoDecoder({ output: (frame) => this.output(frame), error: (err) => this.failed(err) });
      this.configured = null;
    }
    const key = JSON.stringify(config);
    if (this.configured === key && this.decoder.state === 'configured') return true;
    try {
      this.decoder.configure({ ...config, optimizeForLatency: true });
    } catch (err) {
      this.refuse(`${config.codec}: ${err.message}`);
      return false;
    }
    this.configured = key;
    this.codec = config.codec;
    return true;
  }

  output(frame) {
    const p = this.pending.get(frame.timestamp);
    if (!p) {
      frame.close(); // of a decoder since reset
      return;
    }
    this.pending.delete(frame.timestamp);
    this.failures = 0;
    this.counts.decoded += 1;
    const ms = performance.now() - p.at;
    this.decodeMs.push(ms);
    if (this.decodeMs.length > DECODE_TIMES) this.decodeMs.shift();
    this.callbacks.draw(frame, p.header, p.context, ms);
  }

  // The decoder failed (its error callback: it is closed now). NotSupportedError is the codec or
  // its configuration refused: no keyframe will help. Anything else: a new decoder from the next
  // keyframe, asked for at once.
  failed(err) {
    if (this.gaveUp) return;
    this.counts.errors += 1;
    this.failures += 1;
    if (err?.name === 'NotSupportedError' || this.failures >= MAX_FAILURES) {
      this.refuse(err?.message ?? String(err));
      return;
    }
    this.lost();
    this.askKeyframe();
  }

  // The decoder is gone: the deltas up to the next keyframe cannot be decoded.
  lost() {
    if (this.decoder && this.decoder.state !== 'closed') this.decoder.close();
    this.decoder = null;
    this.configured = null;
    this.pending.clear();
    this.waitingForKey = true;
  }

  drop() {
    this.counts.dropped += 1;
    this.askKeyframe();
  }

  // Once until the keyframe arrives: the deltas meanwhile would each ask again.
  askKeyframe() {
    if (!this.asked) {
      this.asked = true;
      this.counts.keyframesAsked += 1;
      this.callbacks.keyframe();
    }
  }

  refuse(message) {
    this.close();
    this.gaveUp = true;
    this.callbacks.refused(`video: ${VIDEO_NAMES[this.format]} could not be decoded by this browser (${message}) — JPEG frames`);
  }

  // A new session: its stream starts again with a keyframe; nothing of the old one is drawn.
  reset() {
    if (this.decoder && this.decoder.state !== 'closed') this.decoder.reset(); // unconfigured, queue dropped
    this.configured = null;
    this.pending.clear();
    this.waitingForKey = true;
    this.asked = false;
  }

  close() {
    this.lost();
  }

  // For tests: the decoder breaks as a failed GPU process or a closed decoder would leave it.
  breakDecoder() {
    if (this.decoder && this.decoder.state !== 'closed') this.decoder.close();
  }

  get decodeMedianMs() {
    const s = [...this.decodeMs].sort((a, b) => a - b);
    return s.length ? s[Math.floor(s.length / 2)] : undefined;
  }
}
