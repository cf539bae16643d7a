// Shared by the browser tests and measure.mjs: the browser, the page's state, pixel signatures
// of the view canvas and control of the daemon run.sh started.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const URL_ = process.env.WARPVIS_URL;
export const ARTIFACTS = process.env.WARPVIS_ARTIFACTS ?? path.resolve('browser-artifacts');

export async function launch() {
  const args = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking'];
  // A page whose document the test serves (WARPVIS_WEB_DIR) has no address to Chromium, which then
  // blocks its socket to 127.0.0.1 as a public page's reach into the local network.
  if (process.env.WARPVIS_WEB_DIR) args.push('--disable-features=LocalNetworkAccessChecks');
  return chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args });
}

// WARPVIS_WEB_DIR (e.g. client/web; relative to the repository's root): the page's files come
// from that folder instead of those embedded in warpvisd, to try client changes against a daemon
// built before them.
const ROOT = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
export const WEB_DIR = process.env.WARPVIS_WEB_DIR ? path.resolve(ROOT, process.env.WARPVIS_WEB_DIR) : null;
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css' };

async function serveWebDir(page) {
  const origin = new URL(URL_).origin;
  await page.route((url) => url.origin === origin && url.pathname !== '/ws', async (route) => {
    const name = new URL(route.request().url()).pathname.replace(/^\/$/, '/index.html');
    const file = path.join(WEB_DIR, path.normalize(name));
    if (!file.startsWith(WEB_DIR + path.sep) || !fs.existsSync(file)) return route.continue();
    return route.fulfill({ body: fs.readFileSync(file), contentType: TYPES[path.extname(file)] ?? 'application/octet-stream' });
  });
}

// A page of the viewer, with console errors and page errors collected in `page.problems`.
// `init`: a function run in the page before its own scripts (page.addInitScript).
export async function openViewer(browser, { width = 480, height = 360, hash = '', init } = {}) {
  const page = await browser.newPage({ viewport: { width, height } });
  if (WEB_DIR) await serveWebDir(page);
  if (init) await page.addInitScript(init);
  page.problems = [];
  page.on('pageerror', (e) => page.problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') page.problems.push(`console: ${m.text()}`);
  });
  await page.goto(URL_ + hash);
  return page;
}

// Waits until the newest scene the page sent has its frame drawn and nothing is pending.
export async function settled(page, { after = 0, timeout = 60000 } = {}) {
  await page.waitForFunction(
    (n) => {
      const w = window.warpvis;
      return w && w.framesDrawn > n && !w.busy && w.lastFrame && w.lastFrame.request_id >= w.lastSceneId;
    },
    after,
    { timeout, polling: 50 },
  );
  // A decode may still be running for a frame that arrived just now.
  await page.waitForTimeout(50);
  return page.evaluate(() => window.warpvis.framesDrawn);
}

// A small signature of the view canvas: 48×36 RGB cells, the mean colour and the share of pixels
// that differ from the background (black).
export function signature(page) {
  return page.evaluate(() => {
    const c = document.getElementById('view');
    const ctx = c.getContext('2d');
    const { data, width, height } = ctx.getImageData(0, 0, c.width, c.height);
    const gw = 48, gh = 36;
    const cells = new Float64Array(gw * gh * 3);
    const counts = new Float64Array(gw * gh);
    let lit = 0;
    const mean = [0, 0, 0];
    let chroma = 0;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const i = 4 * (y * width + x);
        const r = data[i], g = data[i + 1], b = data[i + 2];
        const cell = Math.floor((y * gh) / height) * gw + Math.floor((x * gw) / width);
        cells[3 * cell] += r; cells[3 * cell + 1] += g; cells[3 * cell + 2] += b;
        counts[cell] += 1;
        if (r + g + b > 24) {
          lit += 1;
          mean[0] += r; mean[1] += g; mean[2] += b;
          chroma += Math.max(r, g, b) - Math.min(r, g, b);
        }
      }
    }
    for (let k = 0; k < gw * gh; k++) for (let j = 0; j < 3; j++) cells[3 * k + j] /= counts[k] || 1;
    return {
      cells: Array.from(cells),
      litFraction: lit / (width * height),
      meanLit: mean.map((v) => v / (lit || 1)),
      chromaLit: chroma / (lit || 1),
      size: [width, height],
    };
  });
}

// Mean absolute difference (0..255) of two signatures' cells, over the cells where either shows
// something: the demo's features cover a small part of a small window, and the black around them
// would water any change down.
export function difference(a, b) {
  let s = 0;
  let n = 0;
  for (let k = 0; k < a.cells.length; k += 3) {
    const lit = (c) => c[k] + c[k + 1] + c[k + 2] > 12;
    if (!lit(a.cells) && !lit(b.cells)) continue;
    for (let j = 0; j < 3; j++) s += Math.abs(a.cells[k + j] - b.cells[k + j]);
    n += 3;
  }
  return n ? s / n : 0;
}

export async function screenshot(page, name) {
  fs.mkdirSync(ARTIFACTS, { recursive: true });
  await page.screenshot({ path: path.join(ARTIFACTS, `${name}.png`) });
}

// Drags across the view in `steps` moves, `pauseMs` apart.
export async function drag(page, { dx = 120, dy = 40, steps = 12, pauseMs = 40 } = {}) {
  const box = await page.locator('#view').boundingBox();
  const x0 = box.x + box.width / 2 - dx / 2;
  const y0 = box.y + box.height / 2 - dy / 2;
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  for (let i = 1; i <= steps; i++) {
    await page.mouse.move(x0 + (dx * i) / steps, y0 + (dy * i) / steps);
    await page.waitForTimeout(pauseMs);
  }
  await page.mouse.up();
}

// --- the daemon (run.sh started it; its pid is in WARPVISD_PIDFILE) ---------------------------

function daemonPid() {
  return Number(fs.readFileSync(process.env.WARPVISD_PIDFILE, 'utf8').trim());
}

function alive(pid) {
  try {
    process.kill(pid, 0);
    return true;
  } catch {
    return false;
  }
}

export async function killDaemon() {
  const pid = daemonPid();
  process.kill(pid, 'SIGKILL');
  for (let i = 0; i < 100 && alive(pid); i++) await new Promise((r) => setTimeout(r, 50));
}

// SIGTERM: the daemon drains (tells its sessions to reconnect) and exits; resolves once it has.
export async function drainDaemon() {
  const pid = daemonPid();
  process.kill(pid, 'SIGTERM');
  for (let i = 0; i < 600 && alive(pid); i++) await new Promise((r) => setTimeout(r, 50));
  if (alive(pid)) throw new Error('warpvisd did not exit after SIGTERM');
}

// The log of the daemon started as `index` (1: run.sh's own).
export function daemonLog(index) {
  const name = index === 1 ? 'warpvisd.log' : `warpvisd-${index}.log`;
  return fs.readFileSync(path.join(process.env.WARPVISD_LOG_DIR, name), 'utf8');
}

// Starts the daemon again with run.sh's arguments on `port`; resolves once it prints its address.
export async function startDaemon(port, index = 2) {
  const args = [...JSON.parse(process.env.WARPVISD_ARGS_JSON), '--port', String(port)];
  const logPath = path.join(process.env.WARPVISD_LOG_DIR, `warpvisd-${index}.log`);
  const out = fs.openSync(logPath, 'w');
  const child = spawn(process.env.WARPVISD, args, { stdio: ['ignore', out, out], detached: true });
  child.unref();
  fs.writeFileSync(process.env.WARPVISD_PIDFILE, `${child.pid}\n`);
  for (let i = 0; i < 300; i++) {
    const text = fs.readFileSync(logPath, 'utf8');
    if (text.includes(`127.0.0.1:${port}/`)) return child.pid;
    if (child.exitCode !== null) throw new Error(`warpvisd exited: ${text}`);
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error('warpvisd printed no address after the restart');
}

// The median of a list of numbers (NaN when empty): the measure scripts' statistic.
export function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.floor(s.length / 2)] : NaN;
}
