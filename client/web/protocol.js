// warpvis wire protocol for the browser client: a copy of protocol/ (C++), checked against it
// by the conformance test ProtocolConformanceTest.TheBrowserClientsCopyMatchesTheDefinition.
// Between the markers is plain JSON, exactly warpvis::protocol::describe().
export const PROTOCOL = /* BEGIN PROTOCOL */ {
  "error_codes": [
    "bad_message",
    "unknown_type",
    "invalid_argument",
    "not_found",
    "limit_exceeded",
    "not_open",
    "unauthorized",
    "version_mismatch",
    "unavailable",
    "internal"
  ],
  "frame": {
    "encodings": [
      "jpeg",
      "png",
      "h264",
      "vp9"
    ],
    "fields": [
      {
        "name": "magic",
        "offset": 0,
        "size": 4,
        "type": "ascii"
      },
      {
        "name": "version",
        "offset": 4,
        "size": 2,
        "type": "uint16"
      },
      {
        "name": "header_bytes",
        "offset": 6,
        "size": 2,
        "type": "uint16"
      },
      {
        "name": "request_id",
        "offset": 8,
        "size": 8,
        "type": "int64"
      },
      {
        "name": "step",
        "offset": 16,
        "size": 4,
        "type": "uint32"
      },
      {
        "name": "width",
        "offset": 20,
        "size": 2,
        "type": "uint16"
      },
      {
        "name": "height",
        "offset": 22,
        "size": 2,
        "type": "uint16"
      },
      {
        "name": "encoding",
        "offset": 24,
        "size": 1,
        "type": "uint8"
      },
      {
        "name": "flags",
        "offset": 25,
        "size": 1,
        "type": "uint8"
      },
      {
        "name": "reserved",
        "offset": 26,
        "size": 2,
        "type": "uint16"
      },
      {
        "name": "sequence",
        "offset": 28,
        "size": 4,
        "type": "uint32"
      },
      {
        "name": "time",
        "offset": 32,
        "size": 8,
        "type": "float64"
      },
      {
        "name": "queue_ms",
        "offset": 40,
        "size": 4,
        "type": "float32"
      },
      {
        "name": "render_ms",
        "offset": 44,
        "size": 4,
        "type": "float32"
      },
      {
        "name": "readback_ms",
        "offset": 48,
        "size": 4,
        "type": "float32"
      },
      {
        "name": "encode_ms",
        "offset": 52,
        "size": 4,
        "type": "float32"
      },
      {
        "name": "warp_error_px",
        "offset": 56,
        "size": 4,
        "type": "float32"
      },
      {
        "name": "payload_bytes",
        "offset": 60,
        "size": 4,
        "type": "uint32"
      },
      {
        "name": "scalar_error",
        "offset": 64,
        "size": 4,
        "type": "float32"
      },
      {
        "name": "grid_ms",
        "offset": 68,
        "size": 4,
        "type": "float32"
      }
    ],
    "flags": {
      "keyframe": 2,
      "playing": 1,
      "still": 4
    },
    "header_bytes": 72,
    "magic": "WVFR"
  },
  "messages": [
    "hello",
    "datasets",
    "progress",
    "opened",
    "play_state",
    "histogram",
    "stats",
    "error",
    "published",
    "reconnect"
  ],
  "publish": {
    "fields": [
      {
        "name": "magic",
        "offset": 0,
        "size": 4,
        "type": "ascii"
      },
      {
        "name": "version",
        "offset": 4,
        "size": 2,
        "type": "uint16"
      },
      {
        "name": "header_bytes",
        "offset": 6,
        "size": 2,
        "type": "uint16"
      },
      {
        "name": "request_id",
        "offset": 8,
        "size": 8,
        "type": "int64"
      },
      {
        "name": "payload_bytes",
        "offset": 16,
        "size": 8,
        "type": "uint64"
      }
    ],
    "header_bytes": 24,
    "magic": "WVPD"
  },
  "requests": [
    "hello",
    "list_datasets",
    "open",
    "scene",
    "play",
    "pause",
    "stats",
    "histogram",
    "publish_grid",
    "publish_step",
    "keyframe"
  ],
  "version": 2
} /* END PROTOCOL */;

const FIELDS = Object.fromEntries(PROTOCOL.frame.fields.map((f) => [f.name, f]));

// Reads the little-endian header (PROTOCOL.frame.header_bytes) of a binary frame message (an ArrayBuffer) by the
// layout above; throws an Error naming what is wrong, so a damaged frame is never drawn.
export function parseFrameHeader(buffer) {
  const bytes = new Uint8Array(buffer);
  if (bytes.length < PROTOCOL.frame.header_bytes) throw new Error(`frame: ${bytes.length} bytes is shorter than the header`);
  const view = new DataView(buffer);
  const magic = String.fromCharCode(...bytes.subarray(0, 4));
  if (magic !== PROTOCOL.frame.magic) throw new Error(`frame: magic is ${magic}`);
  const read = (name) => {
    const f = FIELDS[name];
    switch (f.type) {
      case 'uint8': return view.getUint8(f.offset);
      case 'uint16': return view.getUint16(f.offset, true);
      case 'uint32': return view.getUint32(f.offset, true);
      case 'int64': return Number(view.getBigInt64(f.offset, true));
      case 'float32': return view.getFloat32(f.offset, true);
      case 'float64': return view.getFloat64(f.offset, true);
      default: throw new Error(`frame: field ${name} has type ${f.type}`);
    }
  };
  const header = {};
  for (const f of PROTOCOL.frame.fields) if (f.type !== 'ascii') header[f.name] = read(f.name);
  if (header.version !== PROTOCOL.version) throw new Error(`frame: version ${header.version}, expected ${PROTOCOL.version}`);
  if (header.payload_bytes !== bytes.length - PROTOCOL.frame.header_bytes) throw new Error('frame: payload size mismatch');
  header.encoding = PROTOCOL.frame.encodings[header.encoding];
  header.playing = (header.flags & PROTOCOL.frame.flags.playing) !== 0;
  header.keyframe = (header.flags & PROTOCOL.frame.flags.keyframe) !== 0;
  header.still = (header.flags & PROTOCOL.frame.flags.still) !== 0;
  header.payload = bytes.subarray(PROTOCOL.frame.header_bytes);
  return header;
}
