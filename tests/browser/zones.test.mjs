// The zone list of a multi-zone dataset in a real browser: one check box per zone, a toggle is
// one scene request whose frame leaves the zone out, and showing it again gives the first frame
// back. run-zones.sh serves a 4-block shell (warpvis make-grid --blocks 2x2x1) with --dataset.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { difference, launch, openViewer, screenshot, settled, signature, URL_ } from './harness.mjs';

let browser;
let page;

before(async () => {
  assert.ok(URL_, 'WARPVIS_URL is not set: run the tests through tests/browser/run-zones.sh');
  browser = await launch();
  page = await openViewer(browser);
});

after(async () => {
  if (page) await screenshot(page, 'zones-last').catch(() => {});
  await browser?.close();
});

test('every zone is listed, visible, and drawn', async () => {
  await settled(page, { timeout: 90000 });
  await screenshot(page, 'zones-1-all');
  assert.equal(await page.locator('#zones-section').isHidden(), false);
  const boxes = page.locator('#zones input[type=checkbox]');
  assert.equal(await boxes.count(), 4);
  for (let i = 0; i < 4; i++) assert.equal(await boxes.nth(i).isChecked(), true);
  assert.match(await page.locator('#zones').textContent(), /0: shell-sector-0 \(25×21×24\)/);
  assert.deepEqual(await page.evaluate(() => window.warpvis.zones), [0, 1, 2, 3]);
  const s = await signature(page);
  assert.ok(s.litFraction > 0.01, `only ${(100 * s.litFraction).toFixed(2)} % of the canvas is lit`);
});

test('hiding a zone changes the frame and showing it again restores it', async () => {
  const before = await signature(page);
  const drawn = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#zones input[type=checkbox]').nth(0).uncheck();
  await settled(page, { after: drawn });
  await screenshot(page, 'zones-2-without-0');
  assert.deepEqual(await page.evaluate(() => window.warpvis.zones), [1, 2, 3]);
  const without = await signature(page);
  assert.ok(difference(before, without) > 2, `hiding zone 0 changed the frame by only ${difference(before, without)}`);

  const drawn2 = await page.evaluate(() => window.warpvis.framesDrawn);
  await page.locator('#zones-all').click();
  await settled(page, { after: drawn2 });
  const back = await signature(page);
  assert.ok(difference(before, back) < 0.5, `showing every zone again differs by ${difference(before, back)}`);
  assert.deepEqual(page.problems, []);
});

test('the last visible zone cannot be hidden', async () => {
  await page.locator('#zones-none').click();
  await settled(page);
  assert.deepEqual(await page.evaluate(() => window.warpvis.zones), [0]);
  await page.locator('#zones input[type=checkbox]').nth(0).click();  // the page ticks it again
  assert.equal(await page.locator('#zones input[type=checkbox]').nth(0).isChecked(), true);
  assert.deepEqual(await page.evaluate(() => window.warpvis.zones), [0]);
  assert.deepEqual(await page.evaluate(() => window.warpvis.errors), []);
});
