// Video frames in a real browser: with #codec=h264 or vp9 a drag's frames arrive as one stream,
// WebCodecs decodes every one and the canvas shows them as the JPEG of the same picture would
// look; a browser that cannot decode the codec gets JPEG and the stats say why; a broken decoder
// asks for one keyframe and draws again. Each test opens its own page (the codec is chosen when
// the page loads) against the demo that run.sh serves.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { launch, openViewer, screenshot, settled, URL_ } from './harness.mjs';

// The mean absolute difference (0..255, per channel, over the pixels lit in either picture) of
// the canvas showing a decoded video frame and the JPEG (q90, 4:4:4) of the same scene drawn the
// same way. Measured on the demo (240×129 frames on a 480×259 canvas, crf 28): 2.96 for H.264 and
// 2.98 for VP9 — a few grey levels, the two lossy codecs' errors on one picture, mostly at the
// volume's edges (against the lossless PNG: H.264 2.71, VP9 2.72, and the JPEG q50 drag frames
// of codec=jpeg 4.07). A full-range stream decoded as limited range measured 7.4 (VP9 with its
// short codec string's default range), and the JPEG of the camera before the 80 px drag 8.4–8.6:
// 5 passes a codec's own error and fails either.
const SAME_PICTURE_MAE = 5;

let browser;

before(async () => {
  assert.ok(URL_, 'WARPVIS_URL is not set: run the tests through tests/browser/run.sh');
  browser = await launch();
});

after(async () => {
  await browser?.close();
});

// A viewer page whose every frame header (without its payload, but the first bytes of a
// keyframe's) is appended to the returned list as it arrives.
async function viewer(options) {
  const page = await openViewer(browser, options);
  await settled(page, { timeout: 90000 });
  const frames = [];
  await page.exposeFunction('noteFrame', (f) => frames.push(f));
  await page.evaluate(() => window.warpvis.conn.addEventListener('frame', (e) => {
    const h = e.detail.header;
    window.noteFrame({
      encoding: h.encoding, keyframe: h.keyframe, still: h.still, width: h.width, sequence: h.sequence,
      head: h.keyframe ? Array.from(h.payload.subarray(0, 64)) : null,
    });
  }));
  return { page, frames };
}

// Presses the mouse on the view and moves it `steps` times (the button stays down: no still).
async function press(page) {
  const box = await page.locator('#view').boundingBox();
  const at = { x: box.x + box.width / 2 - 60, y: box.y + box.height / 2 };
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  return at;
}

async function moveBy(page, at, steps) {
  for (let i = 0; i < steps; i++) {
    at.x += 10;
    at.y += i % 2 ? 2 : -2;
    await page.mouse.move(at.x, at.y);
    await page.waitForTimeout(40);
  }
}

// Until the newest scene's frame is a drawn frame of `encoding` and nothing is pending.
async function quiet(page, encoding, { decodedAbove = -1, sequenceAbove = -1 } = {}) {
  await page.waitForFunction(({ encoding, decodedAbove, sequenceAbove }) => {
    const w = window.warpvis;
    return !w.busy && w.lastFrame?.encoding === encoding && w.lastFrame.request_id >= w.lastSceneId &&
      w.lastFrame.sequence > sequenceAbove && (w.video.decoded ?? 0) > decodedAbove;
  }, { encoding, decodedAbove, sequenceAbove }, { timeout: 30000, polling: 50 });
}

// The mean absolute difference (see SAME_PICTURE_MAE) of the canvas and the JPEG of `scene`,
// which a session of its own (a socket opened here, beside the viewer's) renders.
function canvasAgainstJpeg(page, scene) {
  return page.evaluate(async (scene) => {
    const { socketUrl } = await import('./connection.js');
    const { PROTOCOL, parseFrameHeader } = await import('./protocol.js');
    const ws = new WebSocket(socketUrl(location, null));
    ws.binaryType = 'arraybuffer';
    const inbox = [];
    let wake = () => {};
    ws.onmessage = (e) => {
      inbox.push(typeof e.data === 'string' ? JSON.parse(e.data) : e.data);
      wake();
    };
    await new Promise((resolve, reject) => {
      ws.onopen = resolve;
      ws.onerror = () => reject(new Error('the second socket did not open'));
    });
    const next = async (wanted) => {
      for (;;) {
        const i = inbox.findIndex((m) => (wanted === 'frame' ? m instanceof ArrayBuffer : m.type === wanted || m.type === 'error'));
        if (i >= 0) {
          const m = inbox.splice(i, 1)[0];
          if (m.type === 'error') throw new Error(`${m.code}: ${m.message}`);
          return m;
        }
        await new Promise((resolve) => (wake = resolve));
      }
    };
    ws.send(JSON.stringify({ type: 'hello', id: 1, version: PROTOCOL.version, client: 'video.test' }));
    await next('hello');
    ws.send(JSON.stringify({ type: 'open', id: 2, dataset: 'demo' }));
    await next('opened');
    ws.send(JSON.stringify({ ...scene, id: 3, quality: { format: 'jpeg', jpeg_quality: 90, subsampling: '444' } }));
    const header = parseFrameHeader(await next('frame'));
    ws.close();
    const view = document.getElementById('view');
    const bitmap = await createImageBitmap(new Blob([header.payload], { type: 'image/jpeg' }));
    const ref = new OffscreenCanvas(view.width, view.height).getContext('2d');
    ref.imageSmoothingEnabled = true;
    ref.imageSmoothingQuality = 'high';
    ref.drawImage(bitmap, 0, 0, view.width, view.height); // as display.js draws a frame
    const a = view.getContext('2d').getImageData(0, 0, view.width, view.height).data;
    const b = ref.getImageData(0, 0, view.width, view.height).data;
    let sum = 0;
    let lit = 0;
    for (let i = 0; i < a.length; i += 4) {
      if (a[i] + a[i + 1] + a[i + 2] <= 24 && b[i] + b[i + 1] + b[i + 2] <= 24) continue;
      lit += 1;
      for (let j = 0; j < 3; j++) sum += Math.abs(a[i + j] - b[i + j]);
    }
    return { mae: lit ? sum / (3 * lit) : 0, litFraction: lit / (a.length / 4), size: [header.width, header.height] };
  }, scene);
}

// Whether this Chromium decodes `codec` at all (asked directly, not through the page): a build
// without H.264 skips its tests rather than failing them.
function decodes(page, codec) {
  return page.evaluate(async (c) => typeof VideoDecoder !== 'undefined' &&
    (await VideoDecoder.isConfigSupported({ codec: c, optimizeForLatency: true })).supported,
  codec === 'h264' ? 'avc1.64001f' : 'vp09.00.41.08');
}

// The codec string of an Annex B keyframe's SPS, read here on its own: the bytes after 00 00 01 67.
function spsCodec(head) {
  for (let i = 0; i + 7 < head.length; i++) {
    if (head[i] === 0 && head[i + 1] === 0 && head[i + 2] === 1 && (head[i + 3] & 0x1f) === 7) {
      return `avc1.${head.slice(i + 4, i + 7).map((b) => b.toString(16).padStart(2, '0')).join('')}`;
    }
  }
  return null;
}

for (const codec of ['h264', 'vp9']) {
  test(`a drag arrives as ${codec} video, every frame decoded, and the canvas shows the JPEG's picture`, async (t) => {
    const { page, frames } = await viewer({ hash: `#codec=${codec}` });
    try {
      if (!(await decodes(page, codec))) return t.skip(`this browser has no ${codec} decoder`);
      await page.waitForFunction((c) => window.warpvis.video.format === c, codec, { timeout: 10000 });
      const start = await page.evaluate(() => window.warpvis.lastScene);
      assert.equal(start.quality.format, 'jpeg', 'the first frame is a still: JPEG');
      const at = await press(page);
      await moveBy(page, at, 8);
      await quiet(page, codec);
      await screenshot(page, `video-${codec}-held`);
      const moving = frames.filter((f) => f.encoding === codec);
      assert.ok(moving.length >= 2, `only ${moving.length} ${codec} frames: ${JSON.stringify(frames.map((f) => f.encoding))}`);
      assert.equal(moving[0].keyframe, true, 'the stream starts with a keyframe');
      assert.ok(moving.slice(1).some((f) => !f.keyframe), 'no delta frames: every frame a keyframe');
      assert.ok(!frames.some((f) => f.encoding === 'jpeg' && f.sequence > moving[0].sequence), 'a JPEG frame while the button was down');
      const v = await page.evaluate(() => window.warpvis.video);
      assert.equal(v.fed, moving.length, 'every video frame is fed to the decoder');
      assert.equal(v.decoded, moving.length, 'and decoded');
      assert.deepEqual([v.dropped, v.keyframesAsked, v.errors], [0, 0, 0]);
      if (codec === 'h264') {
        assert.equal(v.codec, spsCodec(moving[0].head), 'the decoder\'s codec string is the SPS\'s');
        assert.match(v.codec, /^avc1\.[0-9a-f]{6}$/);
      } else {
        assert.equal(v.codec, 'vp09.00.41.08');
      }
      const scene = await page.evaluate(() => window.warpvis.lastScene);
      assert.equal(scene.quality.format, codec);
      const same = await canvasAgainstJpeg(page, scene);
      const other = await canvasAgainstJpeg(page, { ...scene, camera: start.camera });
      console.log(`${codec}: canvas against the JPEG of the same scene ${same.mae.toFixed(2)}, of the scene before the drag ${other.mae.toFixed(2)} (lit ${(100 * same.litFraction).toFixed(1)} %)`);
      assert.ok(same.litFraction > 0.01, 'the picture is almost empty: the comparison would say nothing');
      assert.ok(same.mae < SAME_PICTURE_MAE, `the canvas differs from the JPEG of its scene by ${same.mae.toFixed(2)} grey levels`);
      assert.ok(other.mae > SAME_PICTURE_MAE, `the JPEG of the camera before the drag is as close (${other.mae.toFixed(2)}): the bound tells nothing apart`);
      // The overlay says which codec and what it costs (it redraws twice a second).
      await page.waitForFunction(() => /decode\s*[0-9.]+ ms/.test(document.getElementById('stats').textContent), null, { timeout: 5000 });
      const overlay = await page.locator('#stats').textContent();
      assert.match(overlay, new RegExp(`video\\s*${codec === 'h264' ? 'H\\.264' : 'VP9'} \\(${v.codec.replace('.', '\\.')}\\)`));
      assert.match(overlay, /bitrate\s*[0-9.]+ (kbit|Mbit)\/s/);
      // Released: the still is the page's full-size JPEG, as without video.
      await page.mouse.up();
      await quiet(page, 'jpeg');
      const last = await page.evaluate(() => ({ frame: window.warpvis.lastFrame, width: document.getElementById('view').width }));
      assert.equal(last.frame.width, last.width);
      assert.equal(last.frame.still, false, 'the page\'s own still, not the daemon\'s');
      assert.deepEqual(page.problems, []);
    } finally {
      await page.close();
    }
  });
}

test('a browser that cannot decode video gets JPEG frames, and the stats say why', async () => {
  const cases = [
    ['', () => { VideoDecoder.isConfigSupported = async () => ({ supported: false }); },
      /video: neither H\.264 nor VP9 is supported by this browser — JPEG frames/],
    ['#codec=vp9', () => { delete window.VideoDecoder; },
      /video: VP9 is not supported by this browser \(it has no WebCodecs video decoder\) — JPEG frames/],
  ];
  for (const [hash, init, words] of cases) {
    const { page, frames } = await viewer({ hash, init });
    try {
      await page.waitForFunction(() => window.warpvis.video.note !== null, null, { timeout: 10000 });
      const at = await press(page);
      await moveBy(page, at, 4);
      await quiet(page, 'jpeg');
      const width = await page.evaluate(() => document.getElementById('view').width);
      assert.ok(frames.some((f) => f.width < width), `no reduced frame while dragging (${hash || 'auto'})`);
      assert.deepEqual([...new Set(frames.map((f) => f.encoding))], ['jpeg'], `${hash || 'auto'}: frames not JPEG`);
      assert.equal((await page.evaluate(() => window.warpvis.video)).format, null);
      await page.waitForFunction((re) => new RegExp(re).test(document.getElementById('stats').textContent), words.source, { timeout: 5000 });
      await page.mouse.up();
      assert.deepEqual(page.problems, []);
    } finally {
      await page.close();
    }
  }
});

test('a decoder that refuses its configuration gives the drag JPEG frames, and the stats say why', async (t) => {
  // isConfigSupported says yes, but configure() fails as Chromium reports an unusable decoder:
  // the error callback with NotSupportedError.
  const init = () => {
    const Real = window.VideoDecoder;
    window.VideoDecoder = class extends Real {
      constructor(callbacks) {
        super(callbacks);
        this.fail = callbacks.error;
      }
      configure(config) {
        super.configure(config);
        setTimeout(() => {
          this.close();
          this.fail(new DOMException('Unsupported configuration', 'NotSupportedError'));
        });
      }
    };
  };
  const { page, frames } = await viewer({ hash: '#codec=h264', init });
  try {
    if (!(await decodes(page, 'h264'))) return t.skip('this browser has no h264 decoder');
    await page.waitForFunction(() => window.warpvis.video.format === 'h264', null, { timeout: 10000 });
    const at = await press(page);
    await moveBy(page, at, 3);
    await page.waitForFunction(() => window.warpvis.video.format === null, null, { timeout: 10000 });
    await moveBy(page, at, 3);
    await quiet(page, 'jpeg');
    const refusedAt = frames.findIndex((f) => f.encoding === 'h264');
    assert.ok(refusedAt >= 0, 'no H.264 frame came before the decoder refused');
    const width = await page.evaluate(() => document.getElementById('view').width);
    assert.ok(frames.slice(refusedAt).some((f) => f.encoding === 'jpeg' && f.width < width), 'the drag went on without reduced JPEG frames');
    await page.waitForFunction(() => /video: H\.264 could not be decoded by this browser \(Unsupported configuration\) — JPEG frames/
      .test(document.getElementById('stats').textContent), null, { timeout: 5000 });
    await page.mouse.up();
    assert.deepEqual(page.problems, []);
  } finally {
    await page.close();
  }
});

test('a broken decoder asks for one keyframe, and the frames are decoded and drawn again', async (t) => {
  const { page, frames } = await viewer({ hash: '#codec=h264' });
  try {
    if (!(await decodes(page, 'h264'))) return t.skip('this browser has no h264 decoder');
    await page.waitForFunction(() => window.warpvis.video.format === 'h264', null, { timeout: 10000 });
    // Every request the page sends, by type.
    await page.evaluate(() => {
      const conn = window.warpvis.conn;
      const send = conn.send.bind(conn);
      window.sentTypes = [];
      conn.send = (m) => {
        window.sentTypes.push(m.type);
        return send(m);
      };
    });
    const at = await press(page);
    await moveBy(page, at, 4);
    await quiet(page, 'h264');
    const before_ = await page.evaluate(() => ({ video: window.warpvis.video, sequence: window.warpvis.lastFrame.sequence }));
    await page.evaluate(() => window.warpvis.breakVideoDecoder());
    await moveBy(page, at, 6);
    await quiet(page, 'h264', { decodedAbove: before_.video.decoded, sequenceAbove: before_.sequence });
    const after_ = await page.evaluate(() => ({ video: window.warpvis.video, sent: window.sentTypes }));
    assert.equal(after_.sent.filter((t) => t === 'keyframe').length, 1, `keyframe requests: ${JSON.stringify(after_.sent)}`);
    assert.ok(after_.video.dropped > before_.video.dropped, 'no delta was dropped after the decoder broke');
    assert.equal(after_.video.keyframes, before_.video.keyframes + 1, 'the stream went on from one new keyframe');
    const later = frames.filter((f) => f.sequence > before_.sequence && f.encoding === 'h264');
    assert.ok(later.some((f) => f.keyframe), `no keyframe arrived after the request: ${JSON.stringify(later)}`);
    const scene = await page.evaluate(() => window.warpvis.lastScene);
    const same = await canvasAgainstJpeg(page, scene);
    assert.ok(same.mae < SAME_PICTURE_MAE, `after the keyframe the canvas differs from its scene's JPEG by ${same.mae.toFixed(2)}`);
    await page.mouse.up();
    assert.deepEqual(page.problems, []);
  } finally {
    await page.close();
  }
});

test('the decoder\'s configuration comes from the keyframe: the SPS\'s codec string, VP9\'s colour space', async () => {
  const page = await openViewer(browser);
  try {
    const got = await page.evaluate(async () => {
      const { avcCodecOf, vp9ConfigOf } = await import('./video.js');
      return {
        avc: [
          avcCodecOf(Uint8Array.of(0, 0, 0, 1, 0x67, 0x64, 0x00, 0x1f, 0xac, 0, 0, 1, 0x68, 0xee)), // 4-byte start code
          avcCodecOf(Uint8Array.of(0, 0, 1, 0x09, 0xf0, 0, 0, 1, 0x27, 0x42, 0xc0, 0x1e, 0x95)),    // after an AUD, nal_ref_idc 1
          avcCodecOf(Uint8Array.of(0, 0, 0, 1, 0x65, 0x88, 0x84, 0x00, 0x33)),                        // an IDR slice alone
        ],
        // frame marker 2, profile 0, a shown keyframe, the sync code, BT.709 (2) full / limited
        // range; then an inter frame (frame_type 1).
        vp9: [
          vp9ConfigOf(Uint8Array.of(0x82, 0x49, 0x83, 0x42, 0x50, 0x0e, 0xf0)),
          vp9ConfigOf(Uint8Array.of(0x82, 0x49, 0x83, 0x42, 0x40, 0x0e, 0xf0)),
          vp9ConfigOf(Uint8Array.of(0x86, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00)),
        ],
      };
    });
    assert.deepEqual(got.avc, ['avc1.64001f', 'avc1.42c01e', null]);
    const bt709 = { primaries: 'bt709', transfer: 'bt709', matrix: 'bt709' };
    assert.deepEqual(got.vp9, [
      { codec: 'vp09.00.41.08', colorSpace: { ...bt709, fullRange: true } },
      { codec: 'vp09.00.41.08', colorSpace: { ...bt709, fullRange: false } },
      null,
    ]);
  } finally {
    await page.close();
  }
});
