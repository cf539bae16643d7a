// The viewer: wires the connection, the canvas, the controls and the URL together and keeps the
// view the user wants (`view` + the transfer editor's state), which it sends as whole scenes and
// restores after a reconnect.
import { Connection, socketUrl } from './connection.js';
import { PROTOCOL } from './protocol.js';
import { Display } from './display.js';
import { OrientationAxes } from './orientation.js';
import { ScalarBar } from './scalarbar.js';
import { Interaction } from './interaction.js';
import { Timeline } from './timeline.js';
import { TransferEditor, formatNumber } from './transfer.js';
import { stopsOf } from './colormaps.js';
import { nextPlayScale } from './playquality.js';
import { Stats } from './stats.js';
import { CODEC_CHOICES, VideoPath, chooseCodec, isVideo } from './video.js';
import { SHORTCUTS, bindKeyboard } from './keyboard.js';
import { readHash, writeHash } from './urlstate.js';
import * as cam from './camera.js';

const $ = (id) => document.getElementById(id);

// While the hand moves: at most half the width and height, less where renders are slow (the scale
// aims at TARGET_MS per frame from the measured cost per pixel, down to MIN_SCALE).
const INTERACTIVE = { maxScale: 0.5, minScale: 0.2, targetMs: 60, jpeg: 50, samplesAlongDiagonal: 150 };
const STILL_JPEG = 85;
// Video (#codec=): the moving frames only — a drag's and played ones — are one H.264 or VP9
// stream at constant quality (crf 28: closer to the exact picture than the JPEG q50 drag frames,
// at a twentieth of their bytes on the demo: measure-video.mjs); the still after them stays this
// page's own full-quality JPEG, so the daemon sends none of its own.
const VIDEO_QUALITY = { crf: 28, still: 'none' };
const SCENE_TIMEOUT_MS = 4000;

// What the user wants to see. `camera` null: take the daemon's default on open.
const view = {
  dataset: null, field: null, step: 0, camera: null,
  mode: 'raycast', samples: 0, warpVoxels: 0, warpMethod: 'trilinear',
  scalarPrecision: 'float32', // the steps' storage on the GPU: float32, unorm16 or unorm8
  zones: null, // the visible zones (indices into opened.zones); null: all of them
  surfaces: [], // the daemon's surface texts ("k=0", "boundary@1:0.8,0.8,0.8")
  outline: false,
  shading: false, // gradient lighting (the daemon refuses it in resampled mode)
  background: '#000000', // CSS hex; with backgroundTop a vertical gradient from it (bottom) to that (top)
  backgroundTop: null,
};
let haveRange = false; // the editor's range is chosen (from the URL or the user), keep it on open
let info = null; // the `opened` message of the dataset shown
let box = null;
let limits = { max_width: 8192, max_height: 8192, max_pixels: 33554432, max_warp_voxels: 16777216 };
let playing = false;
let following = false;  // "Follow latest": the newest step of a live dataset
let interacting = false;
let opening = null; // a token while an open is under way
let inflight = null; // {id, at}: the scene request not yet answered
let dirty = false; // the view changed since the last scene was sent
let reconnects = 0;
let drainNotices = 0; // `reconnect` messages: a daemon that drained moved this page elsewhere
let routed = false; // the session ended to move to the dataset's daemon (Connection.route)
// The daemon's render + readback + encode per pixel, smoothed, of reduced (drag) frames and of
// stills (which sample the rays about 3× as densely).
const msPerPixel = { drag: 0, still: 0 };
let dragScale = INTERACTIVE.maxScale;
// Playback: the played frames' scale (1: full quality) and their smoothed cost per pixel.
let playScale = 1;
let playMsPerPixel = 0;
let playAdjustedAt = 0;
let sessions = 0;
// The moving frames' codec: the URL's choice (auto, h264, vp9, jpeg), the choice the format was
// found for, the format (null: JPEG) and its decoder.
let codecChoice = 'auto';
let codecFor = null;
let videoFormat = null;
let video = null;

const conn = new Connection((dataset) => socketUrl(location, dataset));
const display = new Display($('view'));
const scalarBar = new ScalarBar($('scalar-bar'));
const orientation = new OrientationAxes($('orientation'));
const stats = new Stats($('stats'));
const timeline = new Timeline({ slider: $('time'), play: $('play'), speed: $('speed'), prev: $('prev'), next: $('next'), label: $('time-label') });
const editor = new TransferEditor({
  preset: $('preset'), invert: $('invert'), importFile: $('cmap-import'), importNote: $('cmap-note'),
  stops: $('cmap-stops'), addStop: $('cmap-add'), lo: $('range-lo'), hi: $('range-hi'), dataRange: $('data-range'), log: $('log'),
  curve: $('curve'), colorbar: $('colorbar'), histNote: $('hist-note'),
});

// --- messages to the user -----------------------------------------------------------------

const CODE_WORDS = {
  not_found: 'Not found',
  invalid_argument: 'Not accepted',
  bad_message: 'The daemon did not understand a request',
  limit_exceeded: 'Over a limit of the daemon',
  not_open: 'No dataset is open',
  unauthorized: 'Not allowed (check the ?token= in the address)',
  version_mismatch: 'This page and the daemon speak different protocol versions',
  unavailable: 'Not available right now',
  internal: 'The daemon hit an internal error',
};

function showError(text) {
  $('error-text').textContent = text;
  $('error').hidden = false;
  window.warpvis.errors.push(text);
}

function errorText(err, what) {
  const words = CODE_WORDS[err.code];
  return `${what}: ${err.message}${words && !err.message.toLowerCase().startsWith(words.toLowerCase()) ? ` (${words.toLowerCase()})` : ''}`;
}

$('error-close').addEventListener('click', () => ($('error').hidden = true));

function showProgress(text, fraction) {
  $('progress').hidden = false;
  $('progress-label').textContent = text;
  const bar = $('progress-bar');
  if (fraction === undefined) bar.removeAttribute('value');
  else bar.value = fraction;
}

// --- the scene ----------------------------------------------------------------------------

function diagonal() {
  if (!box) return 1;
  return Math.hypot(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]) || 1;
}

// The frame size: the canvas in device pixels, within the daemon's limits, times `scale` (below 1
// while dragging or while playback cannot keep up at full quality).
function frameSize(scale = 1) {
  let [w, h] = display.deviceSize();
  const k = Math.min(1, limits.max_width / w, limits.max_height / h, Math.sqrt(limits.max_pixels / (w * h)));
  w *= k * scale;
  h *= k * scale;
  return [Math.max(16, Math.floor(w)), Math.max(16, Math.floor(h))];
}

function aspect() {
  const [w, h] = frameSize();
  return w / h;
}

// The scale of the frames asked for now: a drag's, playback's (1 when full quality keeps up).
function currentScale() {
  if (interacting) return dragScale;
  return playing ? playScale : 1;
}

function buildScene() {
  const scale = currentScale();
  const reduced = scale < 1;
  const scene = { type: 'scene', size: frameSize(scale), mode: view.mode, scalar_precision: view.scalarPrecision };
  if (view.field) scene.field = view.field;
  scene.zones = view.zones ?? []; // [] is every zone
  scene.surfaces = view.surfaces;
  scene.outline = view.outline;
  scene.shading = view.shading && view.mode !== 'resampled';
  const rgb = (hex) => [1, 3, 5].map((i) => Number((parseInt(hex.slice(i, i + 2), 16) / 255).toFixed(4)));
  scene.background = view.backgroundTop ? { bottom: rgb(view.background), top: rgb(view.backgroundTop) } : rgb(view.background);
  if (view.camera) scene.camera = view.camera;
  // Following a live dataset: the daemon picks the newest step and renders again when one
  // arrives; an explicit step would stop that.
  if (following) scene.follow = true;
  else if (!playing) scene.step = view.step;
  const still = view.samples > 0 ? diagonal() / view.samples : 0;
  scene.sample_distance = reduced ? Math.max(still, diagonal() / INTERACTIVE.samplesAlongDiagonal) : still;
  scene.quality = { format: 'jpeg', jpeg_quality: reduced ? INTERACTIVE.jpeg : STILL_JPEG, subsampling: '420' };
  // The size of these frames changes only with the drag's or playback's scale (a new size is a
  // keyframe), not from frame to frame.
  if (videoFormat && (interacting || playing)) scene.quality = { format: videoFormat, ...VIDEO_QUALITY };
  if (saving) {
    // The image to save: full quality (PNG, or JPEG without chroma subsampling) at its size.
    scene.size = saving.size;
    scene.sample_distance = still;
    scene.quality = saving.format === 'png' ? { format: 'png' } : { format: 'jpeg', jpeg_quality: SAVE_JPEG, subsampling: '444' };
  }
  const problem = editor.problem();
  $('hist-note').classList.toggle('bad', Boolean(problem));
  if (problem) $('hist-note').textContent = `Not sent: ${problem}.`;
  else scene.transfer = editor.toScene();
  return scene;
}

// Asks for a frame of the current view. One request is in flight at a time; changes made meanwhile
// are sent (as one) when its frame arrives, so a slow render never builds a queue.
function requestFrame() {
  dirty = true;
  updateOverlays();
  flush();
}

// The scalar bar (field, colour map, range and mapping of the editor) and the orientation axes
// (the camera) follow every change of the view at once, not the frame that answers it.
function updateOverlays() {
  const t = editor.getState();
  scalarBar.set(info && view.field && !editor.problem()
    ? { title: view.field, stops: stopsOf(t), range: [...t.range], mapping: t.mapping }
    : null);
  orientation.set(info ? view.camera : null);
}

function flush() {
  if (!dirty || opening || !info || !conn.isOpen) return;
  if (inflight && performance.now() - inflight.at < SCENE_TIMEOUT_MS) return;
  if (saving?.id) return; // the image to save comes first; the view follows it
  dirty = false;
  const scene = buildScene();
  const id = conn.send(scene);
  inflight = id === null ? null : { id, at: performance.now() };
  if (saving) saving.id = id;
  if (id !== null) {
    window.warpvis.lastSceneId = id;
    window.warpvis.lastScene = structuredClone({ ...scene, id });
  }
  saveHashSoon();
}

function answered(id) {
  if (inflight && (id === null || id >= inflight.id)) {
    inflight = null;
    flush();
  }
}

function setCamera(camera, still = true) {
  view.camera = camera;
  if (still) interacting = false;
  requestFrame();
}

function defaultCamera() {
  return cam.fit(box, cam.orbitDirection(30, 20), { ...view.camera, view_up: [0, 1, 0], view_angle: 30 }, aspect());
}

// --- opening a dataset --------------------------------------------------------------------

function firstLastValues(transfer) {
  const pts = transfer?.color ?? [];
  return pts.length ? [pts[0][0], pts[pts.length - 1][0]] : null;
}

// The editor's state for a transfer function the daemon made (`summary.transfer` of opened and
// histogram): its range, and its opacity points as [t, alpha] across that range.
function editorStateOf(transfer) {
  const r = firstLastValues(transfer);
  if (!r || !(r[0] < r[1])) return null;
  const points = (transfer.opacity ?? []).map(([v, a]) => [(v - r[0]) / (r[1] - r[0]), a]);
  return { range: r, mapping: 'linear', points };
}

// What the daemon found in the field's values: the display range it chose and the outliers left
// out of it, and whether a log mapping would show the data better.
function showSummary(summary) {
  window.warpvis.summary = summary ?? null;
  if (!summary) {
    $('range-note').textContent = '';
    $('log-hint').hidden = true;
    return;
  }
  const [lo, hi] = summary.range;
  let text;
  if (summary.constant) {
    text = `The field is constant (${formatNumber(summary.min)}): one colour.`;
  } else if (summary.below + summary.above > 0) {
    text = `Range ${formatNumber(lo)} to ${formatNumber(hi)} holds 99 % of the values; ${summary.below} below and ` +
      `${summary.above} above are outliers (the data runs from ${formatNumber(summary.min)} to ${formatNumber(summary.max)}).`;
  } else {
    text = `Range ${formatNumber(lo)} to ${formatNumber(hi)}: every value.`;
  }
  if (summary.missing > 0) text += ` ${summary.missing} values are missing (NaN or infinite).`;
  $('range-note').textContent = text;
  $('log-hint').hidden = !summary.suggest_log || editor.getState().mapping === 'log';
}

// Warnings about the picture itself (a warp error over half a cell, with its reason and what to
// do): shown on the image until dismissed or another dataset opens.
function showWarnings(warnings) {
  const list = warnings ?? [];
  window.warpvis.warnings = [...list];
  $('warning').hidden = list.length === 0;
  $('warning-list').replaceChildren(...list.map((w) => {
    const li = document.createElement('li');
    li.textContent = w;
    return li;
  }));
}
$('warning-close').addEventListener('click', () => ($('warning').hidden = true));

// Notes of the open dataset (reader notes, seams split, fields passed over): notes, not errors,
// in one collapsed list that the next dataset replaces.
function showNotes(notes) {
  const list = notes ?? [];
  window.warpvis.notes = [...list];
  $('notes-section').hidden = list.length === 0;
  $('notes-h').textContent = `Notes on this dataset (${list.length})`;
  $('notes').replaceChildren(...list.map((n) => {
    const li = document.createElement('li');
    li.textContent = n;
    return li;
  }));
}

async function histogram(log) {
  const h = await conn.request({ type: 'histogram', field: view.field, step: view.step, bins: 64, log }, 'histogram');
  return h;
}

// Fetches the field's histograms: the linear one gives the data range, the log one the smallest
// positive value; the one matching the mapping is drawn.
async function refreshHistogram() {
  if (!info) return;
  try {
    const lin = await histogram(false);
    editor.setDataRange({ lo: lin.lo, hi: lin.hi });
    let shown = lin;
    if (editor.getState().mapping === 'log') {
      const lg = await histogram(true);
      editor.setDataRange({ positiveLo: lg.lo });
      shown = lg;
    }
    editor.setHistogram(shown);
  } catch (err) {
    if (err.code !== 'disconnected') showError(errorText(err, 'The histogram could not be computed'));
  }
}

// Opens `name`. restore: keep the view (a reconnect, a new warp, a link); reset: a different
// dataset, so the field, step, camera and range start afresh. A failed open keeps the old view.
async function openDataset(name, { restore = false, reset = false } = {}) {
  const previous = { ...view };
  const previousRange = haveRange;
  if (reset) {
    Object.assign(view, { field: null, step: 0, camera: null });
    haveRange = false;
  }
  const token = {};
  opening = token;
  inflight = null;
  view.dataset = name;
  $('dataset').value = name;
  // A session for another dataset moves to a socket for this one (a fleet routes on it); the new
  // session opens view.dataset, keeping the view.
  if (conn.route(name)) {
    opening = null;
    routed = true;
    return;
  }
  showProgress(`Opening ${name}…`);
  const request = { type: 'open', dataset: name };
  if (restore && view.field) request.field = view.field;
  if (view.warpVoxels > 0) request.warp_voxels = Math.min(view.warpVoxels, limits.max_warp_voxels);
  if (view.warpMethod !== 'trilinear') request.warp_method = view.warpMethod;
  let opened;
  try {
    opened = await conn.request(request, 'opened', (m) => {
      if (m.type === 'progress' && opening === token) {
        const stage = m.stage === 'warp' ? 'Building the warp' : m.stage === 'reading' ? 'Reading' : m.stage;
        showProgress(`${stage}: ${m.message} — ${Math.round(100 * m.fraction)} %`, m.fraction);
      }
    });
  } catch (err) {
    if (opening !== token) return;
    opening = null;
    $('progress').hidden = true;
    if (err.code === 'disconnected') return; // the reconnect opens it again
    if (request.field && err.code === 'not_found' && /field/.test(err.message)) {
      view.field = null; // a field of the link that this dataset lacks: open its first one
      return openDataset(name, { restore });
    }
    showError(errorText(err, `Could not open the dataset “${name}”`));
    window.warpvis.openFailed = name;
    if (info) {
      Object.assign(view, previous, { dataset: info.dataset }); // still showing the previous one
      haveRange = previousRange;
      $('dataset').value = info.dataset;
      saveHashSoon();
    } else if (window.warpvis.datasets?.length && !window.warpvis.datasets.includes(name)) {
      // Nothing is shown yet: show the first dataset rather than an empty view.
      return openDataset(window.warpvis.datasets[0], { reset: true });
    }
    return;
  }
  if (opening !== token) return;
  info = opened;
  box = cam.boxOfZones(opened.zones);
  view.zones = null;
  showZones(opened.zones);
  view.dataset = opened.dataset;
  view.field = opened.scene.field;
  $('field').replaceChildren(...opened.fields.map((f) => new Option(f, f)));
  $('field').value = view.field;
  timeline.setTimes(opened.times);
  view.step = Math.min(view.step, opened.times.length - 1);
  timeline.setStep(view.step);
  if (!view.camera) view.camera = cam.copyCamera(opened.scene.camera);
  const w = opened.warps?.[0];
  $('warp-note').textContent = w
    ? `warp ${w.resolution.join('×')} ${w.method}, ${w.cached ? 'from the cache' : `built in ${w.build_seconds.toFixed(1)} s`}` +
      (w.error_max_cells > 0 ? `, error ≤ ${formatNumber(Math.max(...opened.warps.map((x) => x.error_max_cells ?? 0)))} of a cell` : '')
    : '';
  if (!haveRange) {
    const state = editorStateOf(opened.scene.transfer);
    if (state) editor.setState(state);
    haveRange = true;
  }
  opening = null;
  $('progress').hidden = true;
  showSummary(opened.summary);
  showNotes(opened.notes);
  showWarnings(opened.warnings);
  requestFrame();
  refreshHistogram();
  if (restore && window.warpvis.wasPlaying) startPlay(timeline.fps);
  window.warpvis.opened = opened.dataset;
}

// --- zones ------------------------------------------------------------------------------

// One check box per zone of a multi-zone dataset; every zone is drawn in one pass, so a toggle
// is one scene request.
function showZones(zones) {
  const list = zones ?? [];
  $('zones-section').hidden = list.length < 2;
  $('zones').replaceChildren(...list.map((z, i) => {
    const label = document.createElement('label');
    label.className = 'check';
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.dataset.zone = String(i);
    box.addEventListener('change', zonesChanged);
    label.append(box, ` ${i}: ${z.name} (${z.dims.join('×')})`);
    return label;
  }));
  window.warpvis.zones = list.map((_, i) => i);
}

function zonesChanged() {
  const boxes = [...$('zones').querySelectorAll('input[type=checkbox]')];
  let visible = boxes.filter((b) => b.checked).map((b) => Number(b.dataset.zone));
  if (visible.length === 0) {
    // Nothing to draw is never what is meant: keep the zone just unticked.
    this.checked = true;
    visible = [Number(this.dataset.zone)];
  }
  view.zones = visible.length === boxes.length ? null : visible;
  window.warpvis.zones = visible;
  requestFrame();
}

function setAllZones(first) {
  const boxes = [...$('zones').querySelectorAll('input[type=checkbox]')];
  boxes.forEach((b, i) => (b.checked = !first || i === 0));
  view.zones = first && boxes.length > 1 ? [0] : null;
  window.warpvis.zones = boxes.filter((b) => b.checked).map((b) => Number(b.dataset.zone));
  requestFrame();
}

$('zones-all').addEventListener('click', () => setAllZones(false));
$('zones-none').addEventListener('click', () => setAllZones(true));

// --- the session --------------------------------------------------------------------------

async function startSession() {
  sessions += 1;
  if (sessions > 1 && !routed) reconnects += 1; // a move to the dataset's daemon is not a reconnect
  routed = false;
  display.resetSequence();
  video?.reset();
  inflight = null;
  try {
    const hello = await conn.request({ type: 'hello', version: PROTOCOL.version, client: 'warpvis-web 0.1' }, 'hello');
    limits = { ...limits, ...hello.limits };
    $('connection').textContent = `connected · ${hello.server}`;
    $('connection').title = `renderer: ${hello.renderer}`;
    const list = await conn.request({ type: 'list_datasets' }, 'datasets');
    // What each dataset is; the same data under other names (which open too) in its line; files
    // that can never open listed, greyed, with the reason.
    const openable = list.datasets.filter((d) => d.openable !== false);
    const names = openable.flatMap((d) => [d.name, ...(d.also ?? [])]);
    window.warpvis.datasets = names;
    window.warpvis.listing = list.datasets;
    $('dataset').replaceChildren(...list.datasets.map((d) => {
      const also = d.also?.length ? ` (also as ${d.also.join(', ')})` : '';
      const text = d.openable === false ? `${d.name} — cannot be opened: ${d.reason}`
        : `${d.name}${d.description ? ` — ${d.description}` : ''}${also}`;
      const o = new Option(text, d.name);
      o.title = text;
      o.disabled = d.openable === false;
      return o;
    }));
    let name = view.dataset ?? openable[0]?.name;
    if (!name) {
      showError('The daemon serves no datasets (start it with --demo, --dataset or --data-root).');
      return;
    }
    const sameAs = openable.find((d) => d.also?.includes(name));
    if (sameAs) {
      // A link to the same data under its other name: that name, opened as asked.
      $('dataset').append(new Option(`${name} — the same data as ${sameAs.name}`, name));
    } else if (!names.includes(name)) {
      // Keep an unknown name selectable so the error below says which one it was.
      $('dataset').append(new Option(`${name} (unknown)`, name));
    }
    await openDataset(name, { restore: true });
  } catch (err) {
    if (err.code !== 'disconnected') showError(errorText(err, 'The daemon refused the session'));
  }
}

conn.addEventListener('open', () => startSession());
conn.addEventListener('state', (e) => {
  const { state, retryInMs, reason, attempt } = e.detail;
  const el = $('connection');
  el.className = `state ${state}`;
  $('retry').hidden = state !== 'waiting';
  window.warpvis.connection = state;
  if (saving && (state === 'waiting' || state === 'closed')) {
    // An image being saved is lost with the connection: say so, and let the view's frames flow.
    saving = null;
    showError('The image was not saved: the connection to the daemon was lost.');
  }
  if (state === 'connecting') el.textContent = attempt ? `reconnecting (attempt ${attempt})…` : 'connecting…';
  else if (state === 'waiting') {
    window.warpvis.wasPlaying = playing || window.warpvis.wasPlaying;
    playing = false;
    timeline.setPlaying(false);
    el.textContent = `connection lost: ${reason}; retrying in ${(retryInMs / 1000).toFixed(1)} s`;
  } else if (state === 'closed') el.textContent = 'disconnected';
});
$('retry').addEventListener('click', () => conn.retryNow());

conn.addEventListener('frame', async (e) => {
  const { header } = e.detail;
  stats.record(e.detail);
  const cost = header.render_ms + header.readback_ms + header.encode_ms;
  if (header.playing && header.render_ms > 0) {
    const perPixel = cost / (header.width * header.height);
    playMsPerPixel = playMsPerPixel > 0 ? 0.7 * playMsPerPixel + 0.3 * perPixel : perPixel;
  }
  if (!header.playing && header.render_ms > 0) {
    const perPixel = cost / (header.width * header.height);
    const kind = header.width < 0.75 * display.canvas.width ? 'drag' : 'still';
    msPerPixel[kind] = msPerPixel[kind] > 0 ? 0.7 * msPerPixel[kind] + 0.3 * perPixel : perPixel;
  }
  if (header.playing || following) {
    if (header.step >= timeline.count) {
      // A live dataset has grown: extend the time axis up to this step.
      const times = [...timeline.times];
      while (times.length <= header.step) times.push(header.time);
      timeline.setTimes(times);
    }
    view.step = header.step;
    timeline.setStep(header.step);
    saveHashSoon();
  }
  if (saving?.id !== null && saving?.id !== undefined && !header.playing && header.request_id === saving.id) {
    inflight = null;
    savedFrameArrived(header);
    return;
  }
  answered(header.playing ? null : header.request_id);
  if (isVideo(header.encoding)) {
    // Fed now, in arrival order (nothing awaited before this in the handler); drawn by
    // drawVideoFrame when decoded. A frame of a codec given up meanwhile is dropped.
    video?.decode(header, e.detail);
    return;
  }
  const drawn = await display.show(header);
  if (drawn) frameDrawn(header, e.detail);
});

function frameDrawn(header, { sentAt, receivedAt }) {
  window.warpvis.lastDrawnAt = performance.now();
  window.warpvis.lastFrame = { ...header, payload: undefined, latency: sentAt === undefined ? undefined : receivedAt - sentAt };
}

function drawVideoFrame(frame, header, detail, ms) {
  stats.recordDecode(ms, video?.codec);
  if (display.showVideoFrame(frame, header)) frameDrawn(header, detail);
}

// The format of the moving frames for the URL's choice (WebCodecs is asked, which takes a moment;
// JPEG meanwhile). A refused codec is given up for JPEG, and the stats say so.
async function chooseVideo() {
  if (codecFor === codecChoice) return;
  const choice = (codecFor = codecChoice);
  const { format, note } = await chooseCodec(choice);
  if (codecFor === choice) useVideo(format, note);
}

function useVideo(format, note) {
  video?.close();
  videoFormat = format;
  video = format ? new VideoPath(format, {
    draw: drawVideoFrame,
    keyframe: () => conn.send({ type: 'keyframe' }),
    refused: (why) => useVideo(null, why),
  }) : null;
  stats.setVideo({ format, note });
  window.warpvis.videoNote = note;
  if (interacting || playing) requestFrame(); // the frames in motion change format now
}

conn.addEventListener('message', (e) => {
  const m = e.detail;
  if (m.type === 'error') {
    if (inflight && m.id === inflight.id) {
      showError(errorText(m, saving?.id === m.id ? 'The image could not be saved' : 'The daemon refused the view'));
      inflight = null;
      if (saving?.id === m.id) savedFrameArrived(null);
      else flush();
    } else if (m.id === null) showError(errorText(m, 'The daemon reported a problem'));
  } else if (m.type === 'reconnect') {
    drainNotices += 1; // the connection already moves (Connection.moveNow); the view follows
  } else if (m.type === 'play_state') {
    playing = m.playing;
    timeline.setPlaying(m.playing);
    if (!m.playing && (playScale < 1 || videoFormat)) {
      playScale = 1; // the still after playback: full quality (a JPEG after video frames)
      requestFrame();
    }
    if (!m.playing) {
      view.step = m.step;
      timeline.setStep(m.step);
      window.warpvis.wasPlaying = false;
      saveHashSoon();
    }
  }
});

display.addEventListener('error', (e) => showError(e.detail));

// --- controls -----------------------------------------------------------------------------

// Feedback while waiting and playing, twice a second: a request that has waited over 400 ms
// says a frame is coming and what the last one took; playback says the rate it achieves
// against the rate asked (the render speed caps it) and the render time per frame.
const PENDING_AFTER_MS = 400;
let askedFps = 0;
setInterval(() => {
  const now = performance.now();
  const last = stats.last;
  const lastSeconds = last ? (last.render_ms + last.readback_ms + last.encode_ms) / 1000 : undefined;
  const waiting = inflight && !playing && now - inflight.at > PENDING_AFTER_MS;
  $('pending').hidden = !waiting;
  if (waiting) {
    $('pending').textContent = `Rendering… ${((now - inflight.at) / 1000).toFixed(1)} s` +
      (lastSeconds !== undefined ? ` (the last frame took ${lastSeconds.toFixed(1)} s)` : '');
  }
  if (playing) {
    const achieved = stats.fps(now);
    // Once a second: the played frames' size for the rate asked (playquality.js).
    if ($('play-quality').value === 'adapt' && now - playAdjustedAt > 1000 && stats.last?.playing) {
      playAdjustedAt = now;
      const [w, h] = frameSize();
      const next = nextPlayScale({ scale: playScale, askedFps, achievedFps: achieved, msPerPixel: playMsPerPixel, pixels: w * h });
      if (Math.abs(next - playScale) > 1e-3) {
        playScale = next;
        playMsPerPixel = 0; // measured again at the new size
        requestFrame();
      }
    }
    window.warpvis.playRate = { asked: askedFps, achieved, scale: playScale };
    $('play-rate').textContent = `Playing ${achieved.toFixed(1)} of ${askedFps} frames/s asked` +
      (playScale < 1 ? ` at reduced quality (${Math.round(100 * playScale)} % size)` : '') +
      (lastSeconds !== undefined && achieved < 0.9 * askedFps ? `: each frame takes ${(1000 * lastSeconds).toFixed(0)} ms to render` : '');
  } else {
    $('play-rate').textContent = '';
  }
}, 250);

function startPlay(fps) {
  if (!info) return;
  if (following) {
    following = false;
    $('follow').checked = false;
  }
  playing = true;
  askedFps = fps;
  playScale = 1; // each playback starts at full quality and adapts after a second
  playMsPerPixel = 0;
  playAdjustedAt = performance.now();
  timeline.setPlaying(true);
  if (videoFormat) requestFrame(); // the view as video, for the played frames that follow it
  conn.request({ type: 'play', fps, loop: true }, 'play_state').catch((err) => {
    if (err.code !== 'disconnected') showError(errorText(err, 'Playback could not start'));
    playing = false;
    timeline.setPlaying(false);
  });
}

function pause() {
  window.warpvis.wasPlaying = false;
  conn.send({ type: 'pause' });
}

timeline.addEventListener('play', (e) => startPlay(e.detail.fps));
timeline.addEventListener('pause', () => {
  playing = false;
  pause();
});
$('play-quality').addEventListener('change', () => {
  if ($('play-quality').value === 'full' && playScale < 1) {
    playScale = 1;
    requestFrame();
  }
});
$('follow').addEventListener('change', () => {
  following = $('follow').checked;
  if (following && playing) {
    playing = false;
    timeline.setPlaying(false);
    pause();
  }
  requestFrame();
});
timeline.addEventListener('step', (e) => {
  if (following) {
    following = false;  // choosing a step by hand stops following
    $('follow').checked = false;
  }
  view.step = e.detail.step;
  requestFrame();
  clearTimeout(timeline.histTimer);
  timeline.histTimer = setTimeout(refreshHistogram, 400);
});

editor.addEventListener('change', (e) => {
  haveRange = true;
  if (e.detail.interactive && !interacting) chooseDragScale();
  interacting = e.detail.interactive;
  requestFrame();
});
editor.addEventListener('mapping', (e) => {
  $('log-hint').hidden = !window.warpvis.summary?.suggest_log || e.detail.mapping === 'log';
  refreshHistogram();
});

function chooseDragScale() {
  const [w, h] = frameSize();
  const { maxScale, minScale, targetMs } = INTERACTIVE;
  const perPixel = msPerPixel.drag || msPerPixel.still / 3;
  dragScale = perPixel > 0 ? Math.min(maxScale, Math.max(minScale, Math.sqrt(targetMs / (perPixel * w * h)))) : maxScale;
}

new Interaction($('view'), {
  start: () => {
    chooseDragScale();
    interacting = true;
  },
  change: (transform) => {
    if (!view.camera) return;
    view.camera = cam.keepOutside(transform(view.camera), view.camera, box);
    requestFrame();
  },
  end: () => {
    interacting = false;
    requestFrame(); // the full-quality still
  },
});

$('reset').addEventListener('click', () => box && setCamera(defaultCamera()));
$('fit').addEventListener('click', () => box && view.camera && setCamera(cam.refit(view.camera, box, aspect())));
for (const b of document.querySelectorAll('[data-axis]')) {
  b.addEventListener('click', () => box && view.camera && setCamera(cam.axisView(b.dataset.axis, box, view.camera, aspect())));
}

// Save image: the view at the chosen size (the view's shape, so the same framing: the camera's
// angle is vertical) as PNG or JPEG, with the scalar bar and the axes drawn into it where they are
// on screen (scaled to the image). The frame on screen is saved as it is when it already has that
// size and the format is PNG; otherwise the daemon renders the view once more at that size (its
// limits cap it, and the note says so) and the next frame returns to the view's size.
let saving = null; // {name, format, size, id}: an image the daemon is rendering to be saved
const SAVE_JPEG = 95;

function saveSize() {
  const [w, h] = frameSize();
  const choice = $('save-size').value;
  const wanted = choice.startsWith('w') ? Number(choice.slice(1)) / w : Number(choice);
  const cap = Math.min(limits.max_width / w, limits.max_height / h, Math.sqrt(limits.max_pixels / (w * h)));
  const k = Math.min(wanted, cap);
  return { size: [Math.max(16, Math.round(w * k)), Math.max(16, Math.round(h * k))], capped: wanted > cap * (1 + 1e-9) };
}

function saveImage() {
  const name = `warpvis-${(view.dataset ?? 'view').replace(/[^\w.-]+/g, '-')}-${view.field ?? ''}-step${view.step}`;
  if (!display.hasPicture || !info) {
    showError('There is no image to save yet.');
    return;
  }
  if (saving) return; // one at a time
  const format = $('save-format').value === 'jpeg' ? 'jpeg' : 'png';
  const { size, capped } = saveSize();
  window.warpvis.saveNote = capped ? `The image is ${size[0]}×${size[1]}: the daemon renders at most that at this shape.` : '';
  if (capped) showError(window.warpvis.saveNote);
  // A video frame on screen is not kept (and is not the full-quality picture): rendered again.
  const frame = display.bitmap;
  if (format === 'png' && !display.showingVideo && frame.width === size[0] && frame.height === size[1] && !interacting) {
    writeImage(frame, name, format);
    return;
  }
  saving = { name, format, size, id: null };
  dirty = true;
  flush();
}

// The frame the daemon rendered for `saving` has arrived (or failed: header null).
async function savedFrameArrived(header) {
  const s = saving;
  saving = null;
  if (header) {
    try {
      const bitmap = await createImageBitmap(new Blob([header.payload], { type: header.encoding === 'png' ? 'image/png' : 'image/jpeg' }));
      writeImage(bitmap, s.name, s.format);
      bitmap.close();
    } catch (err) {
      showError(`The image could not be decoded (${err.message}).`);
    }
  }
  requestFrame(); // back to the view's size
}

function writeImage(frame, name, format) {
  const out = document.createElement('canvas');
  out.width = frame.width;
  out.height = frame.height;
  const ctx = out.getContext('2d');
  ctx.drawImage(frame, 0, 0);
  const viewRect = $('view').getBoundingClientRect();
  const k = frame.width / Math.max(viewRect.width, 1);  // image pixels per CSS pixel
  const place = (el) => {
    const r = el.getBoundingClientRect();
    return [(r.left - viewRect.left) * k, (r.top - viewRect.top) * k, r.width * k, r.height * k];
  };
  const bar = scalarBar.state ? scalarBar.paint(ctx, ...place($('scalar-bar')), k) : null;
  if (orientation.axes) orientation.paint(ctx, ...place($('orientation')), k);
  const type = format === 'jpeg' ? 'image/jpeg' : 'image/png';
  out.toBlob((blob) => {
    if (!blob) return showError('The image could not be encoded.');
    window.warpvis.saved = { width: out.width, height: out.height, bytes: blob.size, type, scalarBar: bar };
    const url = URL.createObjectURL(blob);
    const a = document.createElement('a');
    a.href = url;
    a.download = `${name}.${format === 'jpeg' ? 'jpg' : 'png'}`;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  }, type, format === 'jpeg' ? SAVE_JPEG / 100 : undefined);
}
$('save').addEventListener('click', saveImage);

function toggleStats() {
  stats.toggle();
  $('stats-toggle').setAttribute('aria-pressed', String(stats.visible));
}
$('stats-toggle').addEventListener('click', toggleStats);

$('dataset').addEventListener('change', () => {
  const name = $('dataset').value;
  if (name === view.dataset && info?.dataset === name) return;
  playing = false;
  timeline.setPlaying(false);
  openDataset(name, { reset: true });
});

$('field').addEventListener('change', async () => {
  view.field = $('field').value;
  // A new field has its own range: take it from its histogram before the frame is asked for.
  try {
    const h = await histogram(false);
    let mapping = editor.getState().mapping;
    if (mapping === 'log' && !(h.hi > 0)) mapping = 'linear';
    // The daemon's default function for this field (its robust range and opacity), as on open.
    const state = editorStateOf(h.summary?.transfer);
    if (state) editor.setState(state);
    else editor.setState({ range: h.lo < h.hi ? [h.lo, h.hi] : [h.lo, h.lo + 1] });
    if (mapping === 'log') editor.setMapping('log');
    showSummary(h.summary);
  } catch (err) {
    if (err.code !== 'disconnected') showError(errorText(err, `The range of “${view.field}” is unknown`));
  }
  requestFrame();
  refreshHistogram();
});

$('mode').addEventListener('change', () => {
  view.mode = $('mode').value;
  requestFrame();
});
$('scalar-precision').addEventListener('change', () => {
  view.scalarPrecision = $('scalar-precision').value;
  requestFrame();
});
// Surfaces are typed as the daemon reads them, separated by spaces (a colour's commas stay).
$('surfaces').addEventListener('change', () => {
  view.surfaces = $('surfaces').value.split(/[\s;]+/).filter(Boolean);
  requestFrame();
});
$('outline').addEventListener('change', () => {
  view.outline = $('outline').checked;
  requestFrame();
});
$('shading').addEventListener('change', () => {
  view.shading = $('shading').checked;
  requestFrame();
});
function backgroundChanged() {
  view.background = $('background').value;
  view.backgroundTop = $('gradient').checked ? $('background-top').value : null;
  $('background-top').disabled = !$('gradient').checked;
  requestFrame();
}
for (const id of ['background', 'gradient', 'background-top']) $(id).addEventListener('input', backgroundChanged);
$('codec').addEventListener('change', () => {
  codecChoice = CODEC_CHOICES.includes($('codec').value) ? $('codec').value : 'auto';
  chooseVideo();
  saveHashSoon();
});
$('samples').addEventListener('change', () => {
  view.samples = Number($('samples').value);
  requestFrame();
});
// A new warp is a new `open` of the same dataset, keeping the view.
for (const id of ['warp-voxels', 'warp-method']) {
  $(id).addEventListener('change', () => {
    view.warpVoxels = Number($('warp-voxels').value);
    view.warpMethod = $('warp-method').value;
    if (view.dataset) openDataset(view.dataset, { restore: true });
  });
}

// Re-requests the frame at the new size once the canvas stops changing.
let resizeTimer = null;
new ResizeObserver(() => {
  display.fitToScreen();
  clearTimeout(resizeTimer);
  resizeTimer = setTimeout(requestFrame, 120);
}).observe($('view'));

bindKeyboard({
  orbit: (dAz, dEl) => view.camera && setCamera(cam.orbit(view.camera, dAz, dEl)),
  pan: (dx, dy) => view.camera && setCamera(cam.pan(view.camera, dx, dy, $('view').getBoundingClientRect().height)),
  zoom: (f) => view.camera && setCamera(cam.keepOutside(cam.zoom(view.camera, f), view.camera, box)),
  reset: () => $('reset').click(),
  fit: () => $('fit').click(),
  axis: (name) => document.querySelector(`[data-axis="${name}"]`).click(),
  play: () => timeline.toggle(),
  step: (d) => timeline.stepBy(d),
  save: saveImage,
  stats: toggleStats,
  help: () => {
    // Opened where it can be read: the panel scrolls it into view (it sits at the panel's end).
    $('help').open = !$('help').open;
    if ($('help').open) $('help').scrollIntoView({ block: 'nearest' });
  },
});
$('keys').replaceChildren(
  ...SHORTCUTS.flatMap(([keys, what]) => {
    const dt = document.createElement('dt');
    dt.textContent = keys;
    const dd = document.createElement('dd');
    dd.textContent = what;
    return [dt, dd];
  }),
);

// --- the view in the URL --------------------------------------------------------------------

let hashTimer = null;
let lastHash = '';
function saveHashSoon() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(() => {
    if (!view.dataset) return;
    const tf = editor.getState();
    lastHash = writeHash({
      ...view, preset: tf.preset, range: haveRange ? tf.range : undefined, mapping: tf.mapping, points: tf.points,
      invert: tf.invert, colors: tf.colors, colorName: tf.colorName, codec: codecChoice,
    });
    if (lastHash !== location.hash) history.replaceState(null, '', lastHash);
  }, 250);
}

function applyHash(h) {
  if (h.mode) view.mode = ['raycast', 'slice', 'resampled'].includes(h.mode) ? h.mode : 'raycast';
  if (h.samples !== undefined) view.samples = h.samples;
  if (h.scalarPrecision) view.scalarPrecision = ['float32', 'unorm16', 'unorm8'].includes(h.scalarPrecision) ? h.scalarPrecision : 'float32';
  if (h.surfaces) view.surfaces = h.surfaces;
  if (h.outline !== undefined) view.outline = h.outline;
  if (h.shading !== undefined) view.shading = h.shading;
  if (h.background) view.background = h.background;
  if (h.backgroundTop !== undefined) view.backgroundTop = h.backgroundTop;
  if (h.warpVoxels !== undefined) view.warpVoxels = h.warpVoxels;
  if (h.warpMethod) view.warpMethod = h.warpMethod === 'tetra' ? 'tetra' : 'trilinear';
  if (h.field) view.field = h.field;
  if (h.step !== undefined) view.step = h.step;
  if (h.camera) view.camera = h.camera;
  const tf = {};
  for (const k of ['preset', 'range', 'mapping', 'points', 'invert', 'colors', 'colorName']) if (h[k] !== undefined) tf[k] = h[k];
  editor.setState(tf);
  if (h.range) haveRange = true;
  $('mode').value = view.mode;
  $('scalar-precision').value = view.scalarPrecision;
  $('samples').value = String(view.samples);
  $('surfaces').value = view.surfaces.join(' ');
  $('outline').checked = view.outline;
  $('shading').checked = view.shading;
  $('background').value = view.background;
  $('gradient').checked = Boolean(view.backgroundTop);
  if (view.backgroundTop) $('background-top').value = view.backgroundTop;
  $('background-top').disabled = !view.backgroundTop;
  $('warp-voxels').value = String(view.warpVoxels);
  $('warp-method').value = view.warpMethod;
  if (h.codec) codecChoice = h.codec;
  $('codec').value = codecChoice;
  chooseVideo();
}

window.addEventListener('hashchange', () => {
  if (location.hash === lastHash) return;
  const h = readHash();
  const other = h.dataset && h.dataset !== view.dataset;
  if (other) {
    // A link to another dataset: its view only (applyHash below), not this one's.
    openDataset(h.dataset, { reset: true });
    applyHash(h);
    return;
  }
  applyHash(h);
  if (!info) openDataset(h.dataset ?? view.dataset, { restore: true });
  else {
    timeline.setStep(view.step);
    requestFrame();
  }
});

// --- start ----------------------------------------------------------------------------------

// For tests and the console: the viewer's state, read-only by convention.
$('log-hint').addEventListener('click', () => {
  editor.setMapping('log');
  $('log-hint').hidden = true;
});

window.warpvis = {
  errors: [],
  notes: [],
  warnings: [],
  summary: null,
  lastSceneId: 0,
  videoNote: null,
  connection: 'connecting',
  get framesDrawn() { return display.framesDrawn; },
  // The moving frames' codec: the choice, the format in use (null: JPEG) and the decoder's counts.
  get video() {
    return { choice: codecChoice, format: videoFormat, codec: video?.codec ?? null, note: window.warpvis.videoNote ?? null, ...video?.counts };
  },
  breakVideoDecoder() { video?.breakDecoder(); }, // for tests: the decoder fails as a lost GPU process leaves it
  get reconnects() { return reconnects; },
  get drainNotices() { return drainNotices; },
  get view() { return JSON.parse(JSON.stringify(view)); },
  get transfer() { return editor.getState(); },
  get box() { return box; },
  get scalarBar() { return scalarBar.layout; },
  get axes() { return orientation.axes; },
  get stats() { return stats.summary(); },
  get playing() { return playing; },
  get busy() { return Boolean(opening || inflight || dirty); },
  conn,
  display,
};

const initial = readHash();
if (initial.dataset) view.dataset = initial.dataset;
applyHash(initial);
display.fitToScreen();
stats.toggle(true);
conn.connect();
