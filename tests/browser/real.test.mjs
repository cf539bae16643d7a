// The first picture of real datasets, as a new user opens them (issue 16): the LOx post's
// constant density is passed over for momentum-x, with a note, not an error; the LOx post, the
// delta wing and the Blunt Fin open to a frame with something to see (lit pixels over a
// threshold, not a flat slab: the lit pixels differ among themselves); the range note names the
// outliers the display range leaves out; the multi-element airfoil, whose boundary-layer cells
// are far finer than the warp's voxels, shows a warning on the image with that reason, and the
// Blunt Fin (error well under a cell) none. run-real.sh serves ../shared/data as the catalog.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { launch, openViewer, screenshot, settled, signature, URL_ } from './harness.mjs';

let browser;
let page;

before(async () => {
  assert.ok(URL_, 'WARPVIS_URL is not set: run the tests through tests/browser/run-real.sh');
  browser = await launch();
  page = await openViewer(browser);
  await settled(page, { timeout: 120000 });
});

after(async () => {
  if (page) await screenshot(page, 'real-last').catch(() => {});
  await browser?.close();
});

// Opens `name` from the dataset list and waits for its first frame.
async function open(name) {
  const drawn = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.selectOption('#dataset', name);
  await page.waitForFunction((n) => window.warpvis.opened === n, name, { timeout: 240000 });
  await settled(page, { after: drawn, timeout: 240000 });
  await screenshot(page, `real-${name.replace(/\//g, '-')}`);
  return page.evaluate(() => ({
    view: window.warpvis.view,
    notes: window.warpvis.notes,
    warnings: window.warpvis.warnings,
    errors: window.warpvis.errors,
    summary: window.warpvis.summary,
    transfer: window.warpvis.transfer,
    rangeNote: document.getElementById('range-note').textContent,
  }));
}

// Something to see: lit pixels cover a share of the canvas, and they are not one flat colour
// (an opaque slab or a one-colour field lights pixels too).
async function readable(name) {
  const s = await signature(page);
  assert.ok(s.litFraction > 0.015, `${name}: only ${(100 * s.litFraction).toFixed(2)} % of the canvas is lit`);
  const lit = s.cells.length / 3;
  let sum = 0, sq = 0, n = 0;
  for (let k = 0; k < lit; k++) {
    const v = s.cells[3 * k] + s.cells[3 * k + 1] + s.cells[3 * k + 2];
    if (v <= 24) continue;
    sum += v; sq += v * v; n += 1;
  }
  const sd = Math.sqrt(Math.max(sq / n - (sum / n) ** 2, 0));
  assert.ok(sd > 10, `${name}: the lit part of the frame is flat (std ${sd.toFixed(1)} of the cell sums)`);
  return s;
}

test('the dataset list says what each dataset is, shows the same data once and the 2D grid as unopenable', async () => {
  const options = await page.$$eval('#dataset option', (os) => os.map((o) => ({ value: o.value, text: o.textContent, disabled: o.disabled })));
  const by = (v) => options.find((o) => o.value === v);
  assert.match(by('blunt-fin/bluntfin')?.text ?? '', /PLOT3D · 1 zone 40×32×32 · 10 fields \(density, .*\) · 1 step/);
  // The channel in ADF and HDF5 is one entry naming the other; the delta wing's CGNS copy
  // stands under its PLOT3D entry.
  assert.match(by('constricting-channel-cgns/sqnz_s.adf')?.text ?? '', /also as constricting-channel-cgns\/sqnz_s\.hdf/);
  assert.equal(by('constricting-channel-cgns/sqnz_s.hdf'), undefined);
  assert.match(by('delta-wing/plot3d/delta')?.text ?? '', /also as delta-wing\/delta_vertex/);
  // The 2D PLOT3D grid: listed, not choosable, with the reason and no path of the server's.
  const flat = by('vtk-plot3d-format-tests/multi-bin-2D');
  assert.ok(flat?.disabled, JSON.stringify(flat));
  assert.match(flat.text, /cannot be opened: .*2D/);
  for (const o of options) assert.doesNotMatch(o.text, /(^|[\s:(])\/[a-z]/, `a server path in ${o.text}`);
  assert.deepEqual(options.filter((o) => o.disabled).map((o) => o.value), ['vtk-plot3d-format-tests/multi-bin-2D']);
});

test('the LOx post opens on a field that is not constant, saying why', async () => {
  const r = await open('lox-post/post');
  assert.equal(r.view.field, 'momentum-x');
  assert.ok(r.notes.some((n) => /'density' \(1\) is constant at step 0/.test(n)), JSON.stringify(r.notes));
  assert.deepEqual(r.errors, [], 'notes are not errors');
  assert.equal(await page.locator('#notes-section').isHidden(), false);
  assert.ok(r.summary && !r.summary.constant);
  // The display range is inside the extremes, the outliers beyond it are named.
  assert.ok(r.summary.range[0] > r.summary.min && r.summary.range[1] < r.summary.max, JSON.stringify(r.summary));
  assert.deepEqual(r.transfer.range, r.summary.range);
  assert.match(r.rangeNote, /below and \d+ above are outliers/);
  await readable('lox-post');
});

test('the delta wing and the Blunt Fin open to a picture with their free stream transparent', async () => {
  for (const name of ['delta-wing/plot3d/delta', 'blunt-fin/bluntfin']) {
    const r = await open(name);
    assert.equal(r.view.field, 'density', name);
    assert.deepEqual(r.errors, [], name);
    // The editor took the daemon's opacity: zero at the free stream's density, 1.
    const [lo, hi] = r.transfer.range;
    const t = (1 - lo) / (hi - lo);
    const pts = r.transfer.points;
    const k = pts.findIndex((p) => p[0] >= t);
    assert.ok(k > 0, `${name}: no opacity point past t = ${t}: ${JSON.stringify(pts)}`);
    const [t0, a0] = pts[k - 1], [t1, a1] = pts[k];
    const alpha = t1 > t0 ? a0 + ((t - t0) / (t1 - t0)) * (a1 - a0) : a1;
    assert.ok(alpha < 1e-3, `${name}: opacity ${alpha} at the free stream`);
    await readable(name);
  }
  assert.deepEqual(page.problems, []);
});

test('a large warp error is a warning on the image, with the reason and what to do', async () => {
  // (The Blunt Fin is open from the test before.)
  assert.deepEqual(await page.evaluate(() => window.warpvis.warnings), [], 'the Blunt Fin warp is within half a cell');
  assert.equal(await page.locator('#warning').isHidden(), true);
  // The airfoil at a 64³ budget (its warning holds at any budget the daemon allows): quick to
  // build, also under the sanitizers. The change re-opens the Blunt Fin first.
  const drawn = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.selectOption('#warp-voxels', '262144');
  await settled(page, { after: drawn, timeout: 240000 });
  const r = await open('multielement-airfoil-cgns/multi_hdf5');
  assert.ok(r.warnings.length > 0, 'no warning on the airfoil');
  assert.equal(await page.locator('#warning').isHidden(), false);
  assert.match(r.warnings[0], /misplaces samples by up to [0-9.]+ of a cell/);
  assert.match(r.warnings[0], /thinner than the warp's voxels/);
  assert.match(r.warnings[0], /raise the warp voxels/);
  assert.deepEqual(r.errors, [], 'a warning is not an error');
});
