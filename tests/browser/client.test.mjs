// The web client in a real browser (Debian's chromium, headless, through playwright-core),
// against the warpvisd that run.sh started with the generated demo dataset. The tests share one
// page and run in order: each starts from the view the previous one left.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import {
  daemonLog, difference, drag, drainDaemon, killDaemon, launch, openViewer, screenshot, settled, signature, startDaemon, URL_,
} from './harness.mjs';

let browser;
let page;

before(async () => {
  assert.ok(URL_, 'WARPVIS_URL is not set: run the tests through tests/browser/run.sh');
  browser = await launch();
  page = await openViewer(browser);
});

after(async () => {
  if (page) await screenshot(page, 'last').catch(() => {});
  await browser?.close();
});

test('the page loads and shows a frame', async () => {
  // The first open builds the demo's warp (a few seconds on two cores): progress shows meanwhile.
  await settled(page, { timeout: 90000 });
  await screenshot(page, '1-first-frame');
  assert.equal(await page.title(), 'warpvis');
  const s = await signature(page);
  assert.ok(s.litFraction > 0.01, `only ${(100 * s.litFraction).toFixed(2)} % of the canvas differs from the background`);
  const state = await page.evaluate(() => ({ view: window.warpvis.view, connection: window.warpvis.connection, problems: window.warpvis.errors }));
  assert.equal(state.view.dataset, 'demo');
  assert.equal(state.view.field, 'density');
  assert.equal(state.connection, 'open');
  assert.deepEqual(state.problems, []);
  assert.match(await page.locator('#connection').textContent(), /connected/);
  assert.deepEqual(page.problems, []);
});

test('a drag changes the frame, with reduced frames while dragging and a full still after', async () => {
  const before_ = await signature(page);
  const frames0 = await page.evaluate(() => window.warpvis.framesDrawn);
  const sizes = [];
  await page.exposeFunction('noteSize', (w, h) => sizes.push([w, h]));
  await page.evaluate(() => {
    window.warpvis.conn.addEventListener('frame', (e) => window.noteSize(e.detail.header.width, e.detail.header.height));
  });
  await drag(page, { dx: 140, dy: 30 });
  await settled(page, { after: frames0 });
  await screenshot(page, '2-after-drag');
  const after_ = await signature(page);
  const d = difference(before_, after_);
  assert.ok(d > 1, `the frame hardly changed (mean difference ${d.toFixed(2)})`);
  const last = await page.evaluate(() => window.warpvis.lastFrame);
  const canvas = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
  assert.deepEqual([last.width, last.height], canvas, 'the still after the drag is at full size');
  assert.ok(sizes.some(([w]) => w < canvas[0]), `no reduced frame while dragging (sizes ${JSON.stringify(sizes)})`);
});

test('a colour-map preset changes the colours', async () => {
  const before_ = await signature(page);
  const frames0 = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.selectOption('#preset', 'grey');
  await settled(page, { after: frames0 });
  await screenshot(page, '3-grey');
  const grey = await signature(page);
  assert.ok(difference(before_, grey) > 0.5, 'the frame did not change');
  assert.ok(grey.chromaLit < before_.chromaLit / 2, `grey is not greyer: chroma ${grey.chromaLit.toFixed(1)} vs viridis ${before_.chromaLit.toFixed(1)}`);
  const frames1 = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.selectOption('#preset', 'hue');
  await settled(page, { after: frames1 });
  const hue = await signature(page);
  assert.ok(hue.chromaLit > grey.chromaLit * 2, 'hue is not colourful');
  assert.equal((await page.evaluate(() => window.warpvis.transfer)).preset, 'hue');
});

test('the colour map inverts, imports ParaView JSON and edits its stops', async () => {
  const frameAfter = async (action) => {
    const frames = await page.evaluate(() => window.warpvis.framesDrawn);
    await action();
    await settled(page, { after: frames });
    return signature(page);
  };
  const hue = await signature(page);
  // Invert: the bar runs red to blue, the daemon renders it so, the URL keeps it.
  const inverted = await frameAfter(() => page.check('#invert'));
  let bar = await page.evaluate(() => window.warpvis.scalarBar);
  assert.deepEqual([bar.stops[0][1], bar.stops[bar.stops.length - 1][1]], [[1, 0, 0], [0, 0, 1]]);
  assert.ok(difference(hue, inverted) > 0.5, 'inverting did not change the frame');
  await page.waitForFunction(() => /invert=1/.test(location.hash), null, { timeout: 10000 });
  assert.ok(difference(hue, await frameAfter(() => page.uncheck('#invert'))) < 0.5, 'upright again');

  // A ParaView file with a usable map, a categorical one and a broken one: the first is shown
  // (the daemon renders its colour points: magenta has no green), the others are named.
  await page.click('#cmap-edit summary');
  const file = JSON.stringify([
    { Name: 'Solid Magenta', ColorSpace: 'RGB', RGBPoints: [-1, 1, 0, 1, 1, 1, 0, 1] },
    { Name: 'Categories', IndexedColors: [1, 0, 0, 0, 1, 0] },
    { Name: 'Broken', RGBPoints: [0, 0, 0, 2, 1, 1, 1, 1] },
  ]);
  const magenta = await frameAfter(() => page.setInputFiles('#cmap-import', { name: 'maps.json', mimeType: 'application/json', buffer: Buffer.from(file) }));
  const note = await page.textContent('#cmap-note');
  assert.match(note, /maps\.json: 1 map imported/);
  assert.match(note, /Categories: a categorical map/);
  assert.match(note, /Broken: point 1 has a colour outside 0\.\.1/);
  assert.equal(await page.inputValue('#preset'), 'imported:Solid Magenta');
  const [r, g, b] = magenta.meanLit;
  assert.ok(g < 0.2 * r && Math.abs(r - b) < 0.2 * r, `the frame is not magenta: mean ${magenta.meanLit}`);
  // Editing a stop makes the map custom: the first stop turned green shows green.
  const green = await frameAfter(async () => {
    await page.locator('#cmap-stops input[type="color"]').first().fill('#00ff00');
    await page.locator('#cmap-stops input[type="color"]').last().fill('#00ff00');
  });
  assert.equal(await page.inputValue('#preset'), 'custom');
  assert.ok(green.meanLit[1] > 2 * green.meanLit[0], `the frame is not green: mean ${green.meanLit}`);
  bar = await page.evaluate(() => window.warpvis.scalarBar);
  assert.deepEqual(bar.stops[0][1], [0, 1, 0]);
  await page.waitForFunction(() => /colors=0:00ff00,1:00ff00/.test(location.hash), null, { timeout: 10000 });
  // A stop added in the middle, then removed again.
  await page.click('#cmap-add');
  assert.equal(await page.locator('#cmap-stops .stop').count(), 3);
  await page.locator('#cmap-stops button').nth(1).click();
  assert.equal(await page.locator('#cmap-stops .stop').count(), 2);
  // Not JSON: said, and the map stays.
  // The file is read asynchronously and draws no frame: wait for the note it leaves.
  await page.setInputFiles('#cmap-import', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{nope') });
  await page.waitForFunction(() => /bad\.json/.test(document.getElementById('cmap-note').textContent), null, { timeout: 10000 });
  assert.match(await page.textContent('#cmap-note'), /bad\.json: not JSON/);
  assert.equal(await page.inputValue('#preset'), 'custom');
  // Back to the preset the later tests expect.
  const back = await frameAfter(() => page.selectOption('#preset', 'hue'));
  assert.ok(difference(hue, back) < 0.5, 'the preset again');
  await page.click('#cmap-edit summary');
  assert.deepEqual(page.problems, []);
});

// The share of the view's pixels that are a pure, lit red (the test surface's colour).
function redFraction(page) {
  return page.evaluate(() => {
    const c = document.getElementById('view');
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let red = 0;
    for (let i = 0; i < data.length; i += 4) red += data[i] > 60 && data[i + 1] < data[i] / 4 && data[i + 2] < data[i] / 4;
    return red / (data.length / 4);
  });
}

test('an opaque surface hides the volume behind it, the outline draws the zone\'s edges, shading lights it', async () => {
  const before_ = await signature(page);
  const red0 = await redFraction(page);
  let frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.fill('#surfaces', 'boundary:1,0,0');
  await page.dispatchEvent('#surfaces', 'change');
  await settled(page, { after: frames });
  await screenshot(page, '3b-boundary');
  const red = await redFraction(page);
  // The whole shell turns to its red boundary: the volume inside it cannot show through.
  assert.ok(red > before_.litFraction * 0.8, `red covers ${(100 * red).toFixed(1)} % of the view, the volume ${(100 * before_.litFraction).toFixed(1)} %`);
  assert.ok(red0 < red / 10, 'the volume alone should hold little pure red');
  assert.deepEqual((await page.evaluate(() => window.warpvis.view)).surfaces, ['boundary:1,0,0']);
  // The URL is written a moment after a change.
  await page.waitForFunction(() => /surfaces=boundary:1,0,0/.test(location.hash), null, { timeout: 10000 });
  // A plane instead: the volume shows again, around it.
  frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.fill('#surfaces', '');
  await page.dispatchEvent('#surfaces', 'change');
  await page.check('#outline');
  await settled(page, { after: frames });
  await screenshot(page, '3c-outline');
  const outlined = await signature(page);
  assert.ok(await redFraction(page) < red / 10, 'the surface is gone');
  assert.ok(difference(before_, outlined) > 0.2, 'the outline should add lines');
  frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.uncheck('#outline');
  await settled(page, { after: frames });
  assert.ok(difference(before_, await signature(page)) < 0.5, 'without surfaces and outline the view is as before');
  // Shading lights the volume: the frame changes, and turning it off gives the frame back.
  frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.check('#shading');
  await settled(page, { after: frames });
  await screenshot(page, '3d-shading');
  assert.ok(difference(before_, await signature(page)) > 0.5, 'shading should change the frame');
  await page.waitForFunction(() => /shading=1/.test(location.hash), null, { timeout: 10000 });
  frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.uncheck('#shading');
  await settled(page, { after: frames });
  assert.ok(difference(before_, await signature(page)) < 0.5, 'unshaded again');
  assert.deepEqual(page.problems, []);
});

test('16- and 8-bit scalars change the frame little, and the stats give their error bound', async () => {
  const exact = await signature(page);
  assert.equal((await page.evaluate(() => window.warpvis.stats)).scalarError, 0, 'float32 steps are exact');
  const r = await page.evaluate(() => window.warpvis.summary);
  const tf = await page.evaluate(() => window.warpvis.transfer);
  const choose = async (precision) => {
    const frames = await page.evaluate(() => window.warpvis.framesDrawn);
    await page.selectOption('#scalar-precision', precision);
    await settled(page, { after: frames });
  };
  try {
    // Codes are 1/65535 or 1/255 of the step's range (the summary's min and max), here
    // (range / colour map range) of the colour map each: 16 bits change no pixel visibly, 8 bits a
    // few levels of 255 (JPEG's noise is in both frames).
    const spread = (r.max - r.min) / (tf.range[1] - tf.range[0]);
    for (const [precision, levels, most] of [['unorm16', 65535, 0.5], ['unorm8', 255, 3 * spread]]) {
      await choose(precision);
      const s = await page.evaluate(() => window.warpvis.stats);
      const bound = (r.max - r.min) / (2 * levels);
      assert.ok(Math.abs(s.scalarError - bound) <= 1e-6 * bound, `${precision}: scalar error ${s.scalarError}, expected ${bound}`);
      const d = difference(exact, await signature(page));
      assert.ok(d < most, `${precision}: mean difference ${d.toFixed(2)} of 255, at most ${most.toFixed(2)}`);
    }
    // The overlay redraws on its own timer: wait for it to show the bound.
    await page.waitForFunction(() => /scalar error\s*± /.test(document.getElementById('stats').textContent), null, { timeout: 10000 });
    await page.waitForFunction(() => /precision=unorm8/.test(location.hash), null, { timeout: 10000 });
  } finally {
    await choose('float32');
  }
  assert.equal((await page.evaluate(() => window.warpvis.stats)).scalarError, 0);
  assert.ok(difference(exact, await signature(page)) < 0.5, 'float32 again: the exact frame');
  assert.deepEqual(page.problems, []);
});

test('the background takes a colour and a vertical gradient', async () => {
  const corner = (y) => page.evaluate((fy) => {
    const c = document.getElementById('view');
    return [...c.getContext('2d').getImageData(3, Math.round(fy * (c.height - 1)), 1, 1).data.slice(0, 3)];
  }, y);
  const near = (got, want, what) => {
    for (let i = 0; i < 3; i++) assert.ok(Math.abs(got[i] - want[i]) <= 14, `${what}: ${got} against ${want}`);
  };
  let frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#background').fill('#204060');
  await page.check('#gradient');
  await page.locator('#background-top').fill('#e0c080');
  await settled(page, { after: frames });
  await screenshot(page, '3e-gradient');
  // The canvas's first and last rows: the top colour and the bottom colour (JPEG's rounding).
  near(await corner(0), [0xe0, 0xc0, 0x80], 'top row');
  near(await corner(1), [0x20, 0x40, 0x60], 'bottom row');
  near(await corner(0.5), [0x80, 0x80, 0x70], 'middle row');
  // The URL keeps it (written a moment after the change).
  await page.waitForFunction(() => /bg=204060&bg2=e0c080/.test(location.hash), null, { timeout: 10000 });
  frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.uncheck('#gradient');
  await settled(page, { after: frames });
  near(await corner(0), [0x20, 0x40, 0x60], 'one colour, top row');
  frames = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#background').fill('#000000');
  await settled(page, { after: frames });
  near(await corner(0), [0, 0, 0], 'black again');
  assert.deepEqual(page.problems, []);
});

test('the scalar bar labels the transfer function\'s range with round ticks', async () => {
  const read = () => page.evaluate(() => ({ bar: window.warpvis.scalarBar, tf: window.warpvis.transfer, view: window.warpvis.view }));
  let { bar, tf, view } = await read();
  assert.ok(bar, 'no scalar bar');
  assert.equal(bar.title, view.field);
  assert.equal(tf.preset, 'hue');
  assert.deepEqual([bar.stops[0][1], bar.stops[bar.stops.length - 1][1]], [[0, 0, 1], [1, 0, 0]]);
  assert.deepEqual(bar.range, tf.range);
  const check = (b) => {
    const values = b.ticks.map((t) => t.value);
    assert.equal(values[0], b.range[0]);
    assert.equal(values[values.length - 1], b.range[1]);
    for (const t of b.ticks) assert.ok(Math.abs(Number(t.label) - t.value) <= 1e-4 * Math.max(1, Math.abs(t.value)), JSON.stringify(t));
    // Higher values sit higher on the bar (smaller y).
    for (let k = 1; k < b.ticks.length; k++) assert.ok(b.ticks[k].y < b.ticks[k - 1].y, JSON.stringify(b.ticks));
    return values.slice(1, -1);
  };
  check(bar);
  const previous = tf.range;
  await page.locator('#range-lo').fill('0.1');
  await page.locator('#range-lo').dispatchEvent('change');
  await page.locator('#range-hi').fill('0.9');
  await page.locator('#range-hi').dispatchEvent('change');
  ({ bar } = await read());
  assert.deepEqual(bar.range, [0.1, 0.9]);
  // Round ticks of 0.1 .. 0.9 are multiples of 0.2 (those too close to an end for their labels
  // to be read are left out at small sizes).
  const inner = check(bar);
  assert.ok(inner.length > 0, JSON.stringify(bar.ticks));
  for (const v of inner) assert.ok([0.2, 0.4, 0.6, 0.8].includes(v), `tick ${v} is not round`);
  await page.locator('#range-lo').fill(String(previous[0]));
  await page.locator('#range-lo').dispatchEvent('change');
  await page.locator('#range-hi').fill(String(previous[1]));
  await page.locator('#range-hi').dispatchEvent('change');
  await settled(page);
});

test('the orientation axes turn with the camera', async () => {
  // The axes from the camera's own vectors, computed here independently.
  const expected = (c) => {
    const sub = (a, b) => a.map((x, i) => x - b[i]);
    const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    const unit = (a) => a.map((x) => x / Math.hypot(...a));
    const f = unit(sub(c.focal_point, c.position));
    const r = unit(cross(f, c.view_up));
    const u = cross(r, f);
    return [[1, 0, 0], [0, 1, 0], [0, 0, 1]].map((e) => [r[0] * e[0] + r[1] * e[1] + r[2] * e[2], -(u[0] * e[0] + u[1] * e[1] + u[2] * e[2])]);
  };
  const read = () => page.evaluate(() => ({ axes: window.warpvis.axes, camera: window.warpvis.view.camera }));
  const a = await read();
  const close = (got, want) => got.every((g, k) => Math.abs(g.dx - want[k][0]) < 1e-9 && Math.abs(g.dy - want[k][1]) < 1e-9);
  assert.ok(close(a.axes, expected(a.camera)), JSON.stringify(a));
  const frames0 = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#view').scrollIntoViewIfNeeded();  // the range inputs scrolled the panel up
  await drag(page, { dx: -160, dy: 0 });
  await settled(page, { after: frames0 });
  const b = await read();
  assert.ok(close(b.axes, expected(b.camera)), JSON.stringify(b));
  const moved = Math.max(...b.axes.map((ax, k) => Math.hypot(ax.dx - a.axes[k].dx, ax.dy - a.axes[k].dy)));
  assert.ok(moved > 0.2, `the axes hardly moved on screen (at most ${moved}) after an orbit`);
});

test('the wheel stops at the near side of the data, and ? opens the help in view', async () => {
  await page.locator('#view').scrollIntoViewIfNeeded();
  const box = await page.locator('#view').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  for (let i = 0; i < 40; i++) await page.mouse.wheel(0, -400);  // far more than it takes to reach the data
  await settled(page);
  const r = await page.evaluate(() => ({ c: window.warpvis.view.camera, box: window.warpvis.box }));
  // The camera is still in front of the box's near side along the view axis from the focal point.
  const d = r.c.position.map((p, i) => p - r.c.focal_point[i]);
  const dist = Math.hypot(...d);
  let t = Infinity;
  for (let i = 0; i < 3; i++) {
    const u = d[i] / dist;
    if (u > 0) t = Math.min(t, (r.box.hi[i] - r.c.focal_point[i]) / u);
    if (u < 0) t = Math.min(t, (r.box.lo[i] - r.c.focal_point[i]) / u);
  }
  assert.ok(dist > t, `the camera went into the data: ${dist} from the focal point, the near side at ${t}`);
  await page.click('#reset');
  await settled(page);
  await page.locator('#view').focus();
  await page.keyboard.press('?');
  assert.equal(await page.locator('#help').getAttribute('open'), '');
  assert.ok(await page.locator('#keys').isVisible());
  const inView = await page.locator('#help').evaluate((el) => {
    const r = el.getBoundingClientRect();
    return r.top < window.innerHeight && r.bottom > 0;
  });
  assert.ok(inView, 'the help opened out of view');
  await page.keyboard.press('?');
});

test('Save image writes a PNG of the frame\'s size', async () => {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
  const file = await download.path();
  const { readFileSync } = await import('node:fs');
  const png = readFileSync(file);
  assert.equal(png.subarray(1, 4).toString('latin1'), 'PNG');
  assert.equal(png.subarray(12, 16).toString('latin1'), 'IHDR');
  const last = await page.evaluate(() => window.warpvis.lastFrame);
  assert.deepEqual([png.readUInt32BE(16), png.readUInt32BE(20)], [last.width, last.height]);
  assert.match(download.suggestedFilename(), /^warpvis-demo-density-step\d+\.png$/);
});

// The size of a JPEG from its first start-of-frame marker (SOF0..SOF2).
function jpegSize(jpg) {
  assert.equal(jpg.readUInt16BE(0), 0xffd8, 'not a JPEG');
  for (let at = 2; at + 9 < jpg.length;) {
    const marker = jpg.readUInt16BE(at);
    if (marker >= 0xffc0 && marker <= 0xffc2) return [jpg.readUInt16BE(at + 7), jpg.readUInt16BE(at + 5)];
    at += 2 + jpg.readUInt16BE(at + 2);
  }
  assert.fail('a JPEG without a frame header');
}

test('Save image renders the view again at a chosen size, as PNG or JPEG, with the scalar bar', async () => {
  const { readFileSync } = await import('node:fs');
  const last = await page.evaluate(() => window.warpvis.lastFrame);
  await page.selectOption('#save-size', '2');
  let [download] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
  const png = readFileSync(await download.path());
  assert.equal(png.subarray(1, 4).toString('latin1'), 'PNG');
  assert.deepEqual([png.readUInt32BE(16), png.readUInt32BE(20)], [2 * last.width, 2 * last.height]);
  const saved = await page.evaluate(() => window.warpvis.saved);
  assert.deepEqual([saved.width, saved.height, saved.type], [2 * last.width, 2 * last.height, 'image/png']);
  // The scalar bar is drawn into the image (the daemon's frame has none): the middle of its colour
  // ramp in the saved PNG has the colour map's colour half way up the range.
  const b = saved.scalarBar.bar;
  const [got, want] = await page.evaluate(async ({ data, x, y, stops }) => {
    const bytes = Uint8Array.from(atob(data), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const c = new OffscreenCanvas(bitmap.width, bitmap.height).getContext('2d');
    c.drawImage(bitmap, 0, 0);
    const { colorAt } = await import('./colormaps.js');
    return [[...c.getImageData(x, y, 1, 1).data.slice(0, 3)], colorAt(stops, 0.5).map((v) => Math.round(255 * v))];
  }, { data: png.toString('base64'), x: Math.round(b.x + b.width / 2), y: Math.round(b.y + b.height / 2), stops: saved.scalarBar.stops });
  for (let i = 0; i < 3; i++) assert.ok(Math.abs(got[i] - want[i]) <= 8, `bar colour ${got} against ${want}`);
  await page.selectOption('#save-format', 'jpeg');
  await page.selectOption('#save-size', '1');
  [download] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
  assert.match(download.suggestedFilename(), /\.jpg$/);
  assert.deepEqual(jpegSize(readFileSync(await download.path())), [last.width, last.height]);
  // The view goes back to its own size after the saved frame.
  await settled(page);
  const after = await page.evaluate(() => window.warpvis.lastFrame);
  assert.deepEqual([after.width, after.height], [last.width, last.height]);
  await page.selectOption('#save-format', 'png');
});

test('playback says the rate it achieves against the rate asked', async () => {
  await page.locator('#play').scrollIntoViewIfNeeded();
  await page.selectOption('#speed', '60');
  await page.click('#play');
  // Two seconds of frames, then the rate line and the stats agree.
  await page.waitForFunction(() => window.warpvis.playing && window.warpvis.playRate?.achieved > 0, null, { timeout: 30000 });
  await page.waitForTimeout(2500);
  // Read at a moment frames are arriving (a loaded machine can pause delivery for a second).
  const r = await (await page.waitForFunction(() => {
    const rate = window.warpvis.playRate;
    const text = document.getElementById('play-rate').textContent;
    return rate?.achieved > 0 && text.startsWith('Playing') ? { rate, text } : null;
  }, null, { timeout: 30000, polling: 100 })).jsonValue();
  assert.equal(r.rate.asked, 60);
  assert.ok(r.rate.achieved > 0 && r.rate.achieved < 60, JSON.stringify(r));
  assert.match(r.text, /^Playing [0-9.]+ of 60 frames\/s asked/);
  await page.click('#play');  // pause
  await page.waitForFunction(() => !window.warpvis.playing, null, { timeout: 10000 });
  await settled(page);
  // The line goes with playback (it is refreshed four times a second).
  await page.waitForFunction(() => document.getElementById('play-rate').textContent === '', null, { timeout: 5000 });
  await page.selectOption('#speed', '10');
});

test('playback that cannot keep up plays smaller frames; a pause, or asking for full quality, gives full frames', async () => {
  // The rule, on exact inputs (budget = 80 % of the frame interval).
  const rule = await page.evaluate(async () => {
    const { nextPlayScale } = await import('./playquality.js');
    return [
      nextPlayScale({ scale: 1, askedFps: 10, achievedFps: 3, msPerPixel: 1e-3, pixels: 1e5 }),    // sqrt(80 / 100)
      nextPlayScale({ scale: 1, askedFps: 10, achievedFps: 1, msPerPixel: 1e-1, pixels: 1e5 }),    // floor 0.25
      nextPlayScale({ scale: 0.5, askedFps: 10, achievedFps: 10, msPerPixel: 1e-4, pixels: 1e5 }), // sqrt(8): full
      nextPlayScale({ scale: 0.5, askedFps: 10, achievedFps: 10, msPerPixel: 2e-3, pixels: 1e5 }), // sqrt(0.4) = 0.632
      nextPlayScale({ scale: 0.6, askedFps: 10, achievedFps: 10, msPerPixel: 2e-3, pixels: 1e5 }), // 0.632 < 1.15 × 0.6: stays
      nextPlayScale({ scale: 1, askedFps: 10, achievedFps: 10, msPerPixel: 1, pixels: 1e5 }),      // keeping up: stays
    ];
  });
  const want = [Math.sqrt(0.8), 0.25, 1, Math.sqrt(0.4), 0.6, 1];
  rule.forEach((v, i) => assert.ok(Math.abs(v - want[i]) < 1e-12, `case ${i}: ${v} against ${want[i]}`));

  // The app: frames that cost far more than 1/240 s (fine sampling, shading) at 240 frames/s.
  const full = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
  await page.selectOption('#samples', '2000');
  await page.check('#shading');
  await settled(page);
  // Played frames as [play request id, width]: a frame of an earlier playback still in the
  // encoder when it was paused must not count for the next one.
  const played = [];
  await page.exposeFunction('notePlayed', (id, w) => played.push([id, w]));
  await page.evaluate(() => window.warpvis.conn.addEventListener('frame', (e) => {
    if (e.detail.header.playing) window.notePlayed(e.detail.header.request_id, e.detail.header.width);
  }));
  const widthsOfLatestPlay = () => {
    const id = Math.max(...played.map(([i]) => i));
    return played.filter(([i]) => i === id).map(([, w]) => w);
  };
  await page.selectOption('#speed', '240');
  await page.click('#play');
  await page.waitForFunction(() => window.warpvis.playRate?.scale < 1, null, { timeout: 60000, polling: 100 });
  await page.waitForFunction((n) => window.warpvis.lastFrame?.playing && window.warpvis.lastFrame.width < n, full[0], { timeout: 60000, polling: 100 });
  assert.match(await page.textContent('#play-rate'), /at reduced quality \(\d+ % size\)/);
  await page.click('#play');  // pause: the still is full size
  await page.waitForFunction(() => !window.warpvis.playing, null, { timeout: 10000 });
  await settled(page);
  assert.deepEqual(await page.evaluate(() => [window.warpvis.lastFrame.width, window.warpvis.lastFrame.height]), full);

  // "full": every played frame at the view's size, however slow.
  await page.selectOption('#play-quality', 'full');
  const before = played.length ? Math.max(...played.map(([i]) => i)) : -1;
  await page.click('#play');
  await page.waitForFunction(() => window.warpvis.playing, null, { timeout: 10000 });
  const until = Date.now() + 60000;
  const fresh = () => (played.some(([i]) => i > before) ? widthsOfLatestPlay() : []);
  while (fresh().length < 3 && Date.now() < until) await page.waitForTimeout(100);
  const widths = fresh();
  assert.ok(widths.length >= 3, `only ${widths.length} played frames: ${JSON.stringify(played)}`);
  assert.ok(widths.every((w) => w === full[0]), JSON.stringify(widths));
  assert.equal(await page.evaluate(() => window.warpvis.playRate.scale), 1);
  await page.click('#play');
  await page.waitForFunction(() => !window.warpvis.playing, null, { timeout: 10000 });
  await page.selectOption('#play-quality', 'adapt');
  await page.selectOption('#speed', '10');
  await page.uncheck('#shading');
  await page.selectOption('#samples', '0');
  await settled(page);
  assert.deepEqual(page.problems, []);
});

test('the time slider changes the frame', async () => {
  // Start from step 0: the playback test before this one pauses on whatever step it reached,
  // which is step 12 one time in 24.
  if ((await page.evaluate(() => window.warpvis.lastFrame.step)) !== 0) {
    const framesPaused = await page.evaluate(() => window.warpvis.framesDrawn);
    await page.locator('#time').fill('0');
    await settled(page, { after: framesPaused });
  }
  assert.equal(await page.evaluate(() => window.warpvis.lastFrame.step), 0);
  const before_ = await signature(page);
  const frames0 = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#time').fill('12');
  await settled(page, { after: frames0 });
  await screenshot(page, '4-step-12');
  const last = await page.evaluate(() => window.warpvis.lastFrame);
  assert.equal(last.step, 12);
  assert.match(await page.locator('#time-label').textContent(), /step 13 of 24/);
  const d = difference(before_, await signature(page));
  assert.ok(d > 0.5, `step 12 looks like step 0 (mean difference ${d.toFixed(2)})`);
  // The URL holds the view.
  await page.waitForFunction(() => location.hash.includes('step=12') && location.hash.includes('tf=hue'));
});

test('follow latest shows the newest step, and choosing a step by hand stops following', async () => {
  let frames0 = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#follow').check();
  await settled(page, { after: frames0 });
  let last = await page.evaluate(() => window.warpvis.lastFrame);
  assert.equal(last.step, 23, 'following shows the dataset\'s newest step');
  assert.match(await page.locator('#time-label').textContent(), /step 24 of 24/);
  frames0 = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#time').fill('12');
  await settled(page, { after: frames0 });
  last = await page.evaluate(() => window.warpvis.lastFrame);
  assert.equal(last.step, 12);
  assert.equal(await page.locator('#follow').isChecked(), false);
});

test('killing and restarting the daemon reconnects and restores the view', async () => {
  const before_ = await signature(page);
  const view = await page.evaluate(() => window.warpvis.view);
  const port = new URL(URL_).port;
  await killDaemon();
  await page.waitForFunction(() => window.warpvis.connection === 'waiting', null, { timeout: 10000 });
  assert.match(await page.locator('#connection').textContent(), /connection lost/);
  await screenshot(page, '5-disconnected');
  await startDaemon(port);
  await page.waitForFunction(() => window.warpvis.reconnects >= 1 && window.warpvis.connection === 'open', null, { timeout: 30000 });
  await settled(page, { timeout: 60000 });
  await page.waitForFunction(() => window.warpvis.lastFrame.sequence >= 0 && !window.warpvis.busy);
  await screenshot(page, '5-reconnected');
  const restored = await page.evaluate(() => window.warpvis.view);
  assert.deepEqual(restored, view);
  assert.equal((await page.evaluate(() => window.warpvis.transfer)).preset, 'hue');
  assert.equal((await page.evaluate(() => window.warpvis.lastFrame)).step, 12);
  const d = difference(before_, await signature(page));
  assert.ok(d < 3, `the restored frame differs from the one before (mean difference ${d.toFixed(2)})`);
});

// Issue 19: a daemon that drains (SIGTERM; a fleet's rolling restart) says `reconnect`; the page
// leaves at once by itself — the daemon does not have to close it at the end of its drain — and
// restores its view on the daemon it reaches next (here the same port, started again).
test('a draining daemon moves the page, which restores its view on the next daemon', async () => {
  const before_ = await signature(page);
  const view = await page.evaluate(() => window.warpvis.view);
  const reconnects = await page.evaluate(() => window.warpvis.reconnects);
  const port = new URL(URL_).port;
  await drainDaemon();
  assert.equal(await page.evaluate(() => window.warpvis.drainNotices), 1);
  // A session that stays until the drain's end is closed then, with a warning in the log.
  assert.doesNotMatch(daemonLog(2), /sessions still open are closed now/, 'the page did not leave the draining daemon by itself');
  await startDaemon(port, 3);
  await page.waitForFunction((n) => window.warpvis.reconnects > n && window.warpvis.connection === 'open', reconnects, { timeout: 30000 });
  await settled(page, { timeout: 60000 });
  await page.waitForFunction(() => window.warpvis.lastFrame.sequence >= 0 && !window.warpvis.busy);
  assert.deepEqual(await page.evaluate(() => window.warpvis.view), view);
  const d = difference(before_, await signature(page));
  assert.ok(d < 3, `the restored frame differs from the one before (mean difference ${d.toFixed(2)})`);
});

test('opening an unknown dataset shows an error in plain words', async () => {
  await page.evaluate(() => {
    location.hash = '#dataset=no-such-dataset';
  });
  await page.waitForSelector('#error:not([hidden])', { timeout: 10000 });
  const text = await page.locator('#error-text').textContent();
  await screenshot(page, '6-unknown-dataset');
  assert.match(text, /no-such-dataset/);
  assert.match(text, /Could not open/);
  // The previous dataset stays open and selected.
  assert.equal(await page.locator('#dataset').inputValue(), 'demo');
  // A fresh page opened on such a link says so too.
  const other = await openViewer(browser, { hash: '#dataset=missing/one' });
  await other.waitForSelector('#error:not([hidden])', { timeout: 30000 });
  assert.match(await other.locator('#error-text').textContent(), /missing\/one/);
  await other.close();
});
