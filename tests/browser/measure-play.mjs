// Measures playback in a real browser: the rate delivered at full quality against the rate at
// reduced quality (the viewer's "keep up": smaller, coarser frames when full ones cannot make
// the speed asked), per window size, with the played frames' size and render time. Prints one
// line per case and a JSON summary.
//
//   WARPVIS_URL=http://127.0.0.1:PORT/ node tests/browser/measure-play.mjs [WxH …] [--fps N]
// or, starting a daemon of its own: tests/browser/run.sh path/to/warpvisd tests/browser/measure-play.mjs
import { launch, median, openViewer, settled } from './harness.mjs';

const args = process.argv.slice(2);
const sizes = args.filter((a) => /^\d+x\d+$/.test(a));
if (!sizes.length) sizes.push('480x360', '1280x800');
const fps = Number(args[args.indexOf('--fps') + 1]) || 24;
const SETTLE_MS = 3000;   // the adaptation's first steps
const MEASURE_MS = 8000;

const browser = await launch();
const results = [];
try {
  for (const size of sizes) {
    const [width, height] = size.split('x').map(Number);
    const page = await openViewer(browser, { width, height });
    await settled(page, { timeout: 120000 });
    const frames = [];
    await page.exposeFunction('notePlayed', (f) => frames.push(f));
    await page.evaluate(() => window.warpvis.conn.addEventListener('frame', (e) => {
      const h = e.detail.header;
      if (h.playing) window.notePlayed({ at: e.detail.receivedAt, w: h.width, ms: h.render_ms + h.readback_ms + h.encode_ms });
    }));
    await page.selectOption('#speed', String(fps));
    for (const quality of ['full', 'adapt']) {
      await page.selectOption('#play-quality', quality);
      frames.length = 0;
      await page.click('#play');
      await page.waitForTimeout(SETTLE_MS + MEASURE_MS);
      await page.click('#play');
      await page.waitForFunction(() => !window.warpvis.playing, null, { timeout: 30000 });
      await settled(page, { timeout: 120000 });
      const t0 = frames.length ? frames[0].at + SETTLE_MS : 0;
      const kept = frames.filter((f) => f.at >= t0 && f.at < t0 + MEASURE_MS);
      const r = {
        size, quality, asked: fps,
        delivered: kept.length / (MEASURE_MS / 1000),
        frameWidth: median(kept.map((f) => f.w)),
        frameMs: median(kept.map((f) => f.ms)),
      };
      results.push(r);
      console.log(`${size} ${quality.padEnd(5)}: ${r.delivered.toFixed(2)} of ${fps} frames/s, frames ${r.frameWidth} px wide, ${r.frameMs.toFixed(1)} ms each (median)`);
    }
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify(results));
