// Colour maps as stops [t, [r, g, b]] with t in [0, 1] across the range (in mapping space) and
// colours in 0..1, linear in RGB between stops: the daemon's presets (a few stops each for
// swatches and the editor, except where the preset is piecewise linear and these are exact),
// maps the user edits, and ParaView's JSON colour maps imported.

const hex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);
const even = (colors) => colors.map((c, i) => [i / (colors.length - 1), c]);

function hueStops() {
  // The daemon's "hue": full-saturation hues from 240° (blue) down to 0° (red).
  const stops = [];
  for (let i = 0; i <= 12; i++) {
    const h = (240 - 20 * i) / 60;
    const channel = (n) => {
      const k = (n + h) % 6;
      return 1 - Math.min(Math.max(Math.min(k, 4 - k), 0), 1);
    };
    stops.push([channel(5), channel(3), channel(1)]);
  }
  return stops;
}

const third = 1 / 3;
const PRESETS = {
  viridis: ['#440154', '#482878', '#3e4989', '#31688e', '#26828e', '#1f9e89', '#35b779', '#6ece58', '#b5de2b', '#fde725'].map(hex),
  'cool-warm': ['#3b4cc0', '#6788ee', '#9abbff', '#c9d7f0', '#edd1c2', '#f7a889', '#e26952', '#b40426'].map(hex),
  grey: [[0, 0, 0], [1, 1, 1]],
  hue: hueStops(),
  // As the daemon's tables (TransferFunction.cpp): exact, these maps are piecewise linear.
  jet: [[0, 0, 0.5], [0, 0, 1], [0, 0.5, 1], [0, 1, 1], [0.5, 1, 0.5], [1, 1, 0], [1, 0.5, 0], [1, 0, 0], [0.5, 0, 0]],
  hot: [[0, 0, 0], [third, 0, 0], [2 * third, 0, 0], [1, 0, 0], [1, third, 0], [1, 2 * third, 0], [1, 1, 0], [1, 1, 0.5], [1, 1, 1]],
  'blue-white-red': [[0, 0, 1], [1, 1, 1], [1, 0, 0]],
};

export const PRESET_NAMES = Object.keys(PRESETS);

export function presetStops(name) {
  return even(PRESETS[name] ?? PRESETS.viridis);
}

// The stops a colour-map state shows: {preset, invert, colors} (colors: custom stops or null).
export function stopsOf({ preset, invert, colors }) {
  const stops = colors ?? presetStops(preset);
  return invert ? stops.map(([t, c]) => [1 - t, c]).reverse() : stops;
}

// The colour at u in [0, 1], linearly between the stops.
export function colorAt(stops, u) {
  const x = Math.min(Math.max(u, 0), 1);
  let i = 0;
  while (i < stops.length - 2 && stops[i + 1][0] < x) i++;
  const [t0, c0] = stops[i];
  const [t1, c1] = stops[Math.min(i + 1, stops.length - 1)];
  const t = t1 > t0 ? Math.min(Math.max((x - t0) / (t1 - t0), 0), 1) : 0;
  return c0.map((a, k) => a + t * (c1[k] - a));
}

export function cssColor(rgb, alpha = 1) {
  const [r, g, b] = rgb.map((v) => Math.round(v * 255));
  return alpha === 1 ? `rgb(${r} ${g} ${b})` : `rgb(${r} ${g} ${b} / ${alpha})`;
}

export const toHex = (rgb) => `#${rgb.map((v) => Math.round(v * 255).toString(16).padStart(2, '0')).join('')}`;
export const fromHex = hex;

// A CSS linear-gradient of the stops, for swatches.
export function cssGradient(stops) {
  return `linear-gradient(to right, ${stops.map(([t, c]) => `${cssColor(c)} ${(100 * t).toFixed(1)}%`).join(', ')})`;
}

// ParaView's colour-map JSON (File ▸ Export of the colour map editor, or its presets file): an
// array of maps (or one map), each {"Name", "RGBPoints": [x, r, g, b, …], "ColorSpace", …}.
// Returns {maps: [{name, stops}], notes: [text]}; maps that cannot be used are left out with a
// note naming them and why. Positions are rescaled to [0, 1] (ParaView rescales a preset to the
// data range the same way). Throws an Error with a plain message when nothing can be imported.
export const MAX_IMPORTED_STOPS = 1024;
export function parseParaViewColorMaps(text) {
  let data;
  try {
    data = JSON.parse(text);
  } catch (err) {
    throw new Error(`not JSON (${err.message})`);
  }
  const list = Array.isArray(data) ? data : [data];
  const maps = [];
  const notes = [];
  list.forEach((m, n) => {
    const name = typeof m?.Name === 'string' && m.Name.trim() ? m.Name.trim().slice(0, 80) : `map ${n + 1}`;
    const p = m?.RGBPoints;
    if (!Array.isArray(p)) {
      notes.push(m?.IndexedColors ? `${name}: a categorical map (IndexedColors) — not imported` : `${name}: no RGBPoints — not imported`);
      return;
    }
    if (p.length < 8 || p.length % 4 !== 0) {
      notes.push(`${name}: RGBPoints must hold x, r, g, b for at least two points — not imported`);
      return;
    }
    if (p.length / 4 > MAX_IMPORTED_STOPS) {
      notes.push(`${name}: ${p.length / 4} points, more than ${MAX_IMPORTED_STOPS} — not imported`);
      return;
    }
    const points = [];
    for (let i = 0; i < p.length; i += 4) {
      const q = p.slice(i, i + 4);
      if (!q.every((v) => typeof v === 'number' && Number.isFinite(v))) {
        notes.push(`${name}: point ${i / 4 + 1} is not four numbers — not imported`);
        return;
      }
      if (q.slice(1).some((v) => v < 0 || v > 1)) {
        notes.push(`${name}: point ${i / 4 + 1} has a colour outside 0..1 — not imported`);
        return;
      }
      if (points.length && q[0] < points[points.length - 1][0]) {
        notes.push(`${name}: point ${i / 4 + 1} comes before the one above it — not imported`);
        return;
      }
      points.push(q);
    }
    const x0 = points[0][0];
    const x1 = points[points.length - 1][0];
    if (!(x1 > x0)) {
      notes.push(`${name}: all points at one position — not imported`);
      return;
    }
    maps.push({ name, stops: points.map(([x, r, g, b]) => [(x - x0) / (x1 - x0), [r, g, b]]) });
    const space = typeof m.ColorSpace === 'string' ? m.ColorSpace : 'RGB';
    if (space !== 'RGB' && points.length < 16) {
      notes.push(`${name}: ParaView blends its ${points.length} points in ${space} space; here they blend in RGB, so colours between them differ`);
    }
  });
  if (!maps.length) throw new Error(notes.join('; ') || 'no colour maps in the file');
  return { maps, notes };
}
