// The daemon's colour-map presets, as a few stops each, for drawing swatches and the editor's
// colour bar. The daemon renders with its own full tables; these only have to look alike.

const hex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);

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

export const COLORMAPS = {
  viridis: ['#440154', '#482878', '#3e4989', '#31688e', '#26828e', '#1f9e89', '#35b779', '#6ece58', '#b5de2b', '#fde725'].map(hex),
  'cool-warm': ['#3b4cc0', '#6788ee', '#9abbff', '#c9d7f0', '#edd1c2', '#f7a889', '#e26952', '#b40426'].map(hex),
  grey: [[0, 0, 0], [1, 1, 1]],
  hue: hueStops(),
};

export const PRESET_NAMES = Object.keys(COLORMAPS);

// The colour at u in [0, 1], linearly between the stops.
export function colorAt(name, u) {
  const stops = COLORMAPS[name] ?? COLORMAPS.viridis;
  const x = Math.min(Math.max(u, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2);
  const t = x - i;
  return stops[i].map((a, k) => a + t * (stops[i + 1][k] - a));
}

export function cssColor(rgb, alpha = 1) {
  const [r, g, b] = rgb.map((v) => Math.round(v * 255));
  return alpha === 1 ? `rgb(${r} ${g} ${b})` : `rgb(${r} ${g} ${b} / ${alpha})`;
}

// A CSS linear-gradient of the map, for swatches.
export function cssGradient(name) {
  const stops = COLORMAPS[name] ?? COLORMAPS.viridis;
  return `linear-gradient(to right, ${stops.map((s, i) => `${cssColor(s)} ${((100 * i) / (stops.length - 1)).toFixed(1)}%`).join(', ')})`;
}
