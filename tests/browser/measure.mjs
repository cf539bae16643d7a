// Measures the viewer in a real browser: frames per second delivered while dragging (reduced
// frames), and the still after release (time from pointer-up to the full-size frame on screen,
// and the daemon's render time for it). Prints one line per window size and a JSON summary.
//
//   WARPVIS_URL=http://127.0.0.1:PORT/ node tests/browser/measure.mjs [WxH …]
// or, starting a daemon of its own: tests/browser/run.sh path/to/warpvisd tests/browser/measure.mjs
import { drag, launch, median, openViewer, settled } from './harness.mjs';

const sizes = process.argv.slice(2).filter((a) => /^\d+x\d+$/.test(a));
if (!sizes.length) sizes.push('480x360', '1280x800');
const DRAG_MS = 6000;
const STILLS = 5;

const browser = await launch();
const results = [];
try {
  for (const size of sizes) {
    const [width, height] = size.split('x').map(Number);
    const page = await openViewer(browser, { width, height });
    await settled(page, { timeout: 120000 });
    // Warm up: one drag and still, so shaders and caches are ready.
    let n = await page.evaluate(() => window.warpvis.framesDrawn);
    await drag(page, { dx: 60, dy: 10, steps: 6, pauseMs: 30 });
    await settled(page, { after: n });

    // Continuous drag: a pointer move every 16 ms (a 60 Hz hand) for DRAG_MS.
    const frames = [];
    await page.exposeFunction('noteFrame', (f) => frames.push(f));
    await page.evaluate(() => {
      window.warpvis.conn.addEventListener('frame', (e) => {
        const { header, sentAt, receivedAt } = e.detail;
        window.noteFrame({ at: receivedAt, w: header.width, h: header.height, render: header.render_ms, latency: sentAt === undefined ? null : receivedAt - sentAt, bytes: header.payload_bytes });
      });
    });
    const box = await page.locator('#view').boundingBox();
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    const t0 = Date.now();
    let i = 0;
    while (Date.now() - t0 < DRAG_MS) {
      i += 1;
      await page.mouse.move(cx + 80 * Math.sin(i / 20), cy + 30 * Math.cos(i / 27));
      await page.waitForTimeout(16);
    }
    const canvas = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
    const during = frames.filter((f) => f.w < canvas[0]);
    const span = during.length > 1 ? during[during.length - 1].at - during[0].at : NaN;
    const dragFps = ((during.length - 1) * 1000) / span;
    await page.mouse.up();
    n = await page.evaluate(() => window.warpvis.framesDrawn);
    await settled(page, { after: n - 1 });

    // Stills: a short drag, then the time from release to the full-size frame drawn.
    const stills = [];
    const stillRender = [];
    for (let k = 0; k < STILLS; k++) {
      n = await page.evaluate(() => window.warpvis.framesDrawn);
      await drag(page, { dx: 40, dy: 0, steps: 3, pauseMs: 20 });
      const released = await page.evaluate(() => performance.now());
      await settled(page, { after: n });
      const last = await page.evaluate(() => window.warpvis.lastFrame);
      const drawnAt = await page.evaluate(() => window.warpvis.lastDrawnAt);
      stills.push(drawnAt - released);
      stillRender.push(last.render_ms + last.readback_ms + last.encode_ms);
    }
    const r = {
      window: size,
      frame: canvas,
      dragFrame: during.length ? [during[0].w, during[0].h] : null,
      dragFps: Number(dragFps.toFixed(1)),
      dragLatencyMs: Number(median(during.map((f) => f.latency).filter((v) => v !== null)).toFixed(0)),
      dragRenderMs: Number(median(during.map((f) => f.render)).toFixed(0)),
      dragKiB: Number((median(during.map((f) => f.bytes)) / 1024).toFixed(1)),
      stillMs: Number(median(stills).toFixed(0)),
      stillDaemonMs: Number(median(stillRender).toFixed(0)),
    };
    results.push(r);
    console.log(`${size}: drag ${r.dragFps} fps at ${r.dragFrame?.join('×')} (latency ${r.dragLatencyMs} ms, render ${r.dragRenderMs} ms, ${r.dragKiB} KiB); still ${r.frame.join('×')} on screen ${r.stillMs} ms after release (daemon ${r.stillDaemonMs} ms)`);
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify(results));
