// Measures a drag's frames as JPEG, H.264 and VP9 side by side in a real browser: the time from a
// scene request to its frame drawn on the canvas (decoded: createImageBitmap for JPEG, WebCodecs
// for video), the payload bytes per second the drag costs, the frames per second, and the
// daemon's encode and the browser's decode time per frame. One page per codec (#codec=), the same
// window and the same hand (a pointer move every 16 ms for DRAG_MS). Prints one line per codec
// and a JSON summary.
//
//   WARPVIS_URL=http://127.0.0.1:PORT/ node tests/browser/measure-video.mjs [WxH] [codec …]
// or, starting a daemon of its own: tests/browser/run.sh path/to/warpvisd tests/browser/measure-video.mjs
import { drag, launch, median, openViewer, settled } from './harness.mjs';

const args = process.argv.slice(2);
const [width, height] = (args.find((a) => /^\d+x\d+$/.test(a)) ?? '1280x720').split('x').map(Number);
const codecs = args.filter((a) => ['jpeg', 'h264', 'vp9'].includes(a));
if (!codecs.length) codecs.push('jpeg', 'h264', 'vp9');
const DRAG_MS = 6000;

const browser = await launch();
const results = [];
try {
  for (const codec of codecs) {
    const page = await openViewer(browser, { width, height, hash: `#codec=${codec}` });
    await settled(page, { timeout: 120000 });
    await page.waitForFunction((c) => (window.warpvis.video.format ?? 'jpeg') === c, codec, { timeout: 10000 });
    // Warm up: one drag and still, so shaders, caches and the decoder are ready.
    let n = await page.evaluate(() => window.warpvis.framesDrawn);
    await drag(page, { dx: 60, dy: 10, steps: 6, pauseMs: 30 });
    await settled(page, { after: n });

    // Every frame as it arrives, and when its picture reaches the canvas (by sequence number).
    await page.evaluate(() => {
      const w = window.warpvis;
      w.measured = { arrived: [], drawn: new Map() };
      w.conn.addEventListener('frame', (e) => {
        const { header: h, sentAt, receivedAt } = e.detail;
        w.measured.arrived.push({ seq: h.sequence, sentAt, at: receivedAt, w: h.width, h: h.height, enc: h.encoding, bytes: h.payload_bytes, encodeMs: h.encode_ms, key: h.keyframe });
      });
      w.display.addEventListener('drawn', (e) => w.measured.drawn.set(e.detail.header.sequence, performance.now()));
    });
    const box = await page.locator('#view').boundingBox();
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    const t0 = Date.now();
    for (let i = 1; Date.now() - t0 < DRAG_MS; i++) {
      await page.mouse.move(cx + 80 * Math.sin(i / 20), cy + 30 * Math.cos(i / 27));
      await page.waitForTimeout(16);
    }
    const m = await page.evaluate(() => {
      const { arrived, drawn } = window.warpvis.measured;
      return {
        frames: arrived.map((f) => ({ ...f, drawnAt: drawn.get(f.seq) })),
        canvas: [document.getElementById('view').width, document.getElementById('view').height],
        decodeMs: window.warpvis.stats.video?.decodeMedianMs,
      };
    });
    await page.mouse.up();
    n = await page.evaluate(() => window.warpvis.framesDrawn);
    await settled(page, { after: n - 1 });

    const during = m.frames.filter((f) => f.w < m.canvas[0]);
    const span = (during[during.length - 1]?.at - during[0]?.at) / 1000;
    const bytes = during.slice(1).reduce((s, f) => s + f.bytes, 0); // the first one's arrival starts the span
    const r = {
      codec,
      window: `${width}x${height}`,
      canvas: m.canvas,
      frame: during.length ? [during[0].w, during[0].h] : null,
      frames: during.length,
      fps: Number(((during.length - 1) / span).toFixed(1)),
      requestToCanvasMs: Number(median(during.filter((f) => f.sentAt !== undefined && f.drawnAt !== undefined).map((f) => f.drawnAt - f.sentAt)).toFixed(1)),
      requestToArrivalMs: Number(median(during.filter((f) => f.sentAt !== undefined).map((f) => f.at - f.sentAt)).toFixed(1)),
      notDrawn: during.filter((f) => f.drawnAt === undefined).length,
      kBytesPerSecond: Number((bytes / span / 1000).toFixed(1)),
      bytesPerFrame: Math.round(median(during.map((f) => f.bytes))),
      keyframes: during.filter((f) => f.key).length,
      encodeMs: Number(median(during.map((f) => f.encodeMs)).toFixed(2)),
      decodeMs: m.decodeMs === undefined ? null : Number(m.decodeMs.toFixed(2)),
    };
    results.push(r);
    console.log(`${codec.padEnd(4)} ${r.window}: ${r.frames} frames of ${r.frame?.join('×')} at ${r.fps} fps; request → on canvas ${r.requestToCanvasMs} ms ` +
      `(→ arrival ${r.requestToArrivalMs} ms, ${r.notDrawn} not drawn); ${r.kBytesPerSecond} kB/s (${r.bytesPerFrame} B a frame, ${r.keyframes} keyframes); ` +
      `encode ${r.encodeMs} ms, decode ${r.decodeMs ?? '–'} ms`);
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify(results));
