// The whole view in the URL's hash, so a link reopens the same view:
//   #dataset=demo&field=density&step=3&camera=px,py,pz,fx,fy,fz,ux,uy,uz
//    &tf=viridis&range=0,1&mapping=log&opacity=0:0,0.5:0.2,1:0.8&mode=raycast&samples=500&precision=unorm8
//    &warp=2097152&method=trilinear&surfaces=k=0+boundary@1&outline=1&shading=1&bg=000000&bg2=52576e
//    &invert=1&colors=0:000080,0.5:ffffff,1:800000&cmap=Name (edited or imported stops)
//    &codec=h264 (the moving frames: auto, h264, vp9 or jpeg)
// Only what differs from the defaults needs to be there; unknown keys are ignored.
import { cameraFromText, cameraToText } from './camera.js';
import { CODEC_CHOICES } from './video.js';

export function readHash(hash = location.hash) {
  const p = new URLSearchParams(hash.replace(/^#/, ''));
  const num = (k) => (p.has(k) && p.get(k) !== '' && Number.isFinite(Number(p.get(k))) ? Number(p.get(k)) : undefined);
  const out = {};
  if (p.get('dataset')) out.dataset = p.get('dataset');
  if (p.get('field')) out.field = p.get('field');
  if (num('step') !== undefined) out.step = Math.max(0, Math.round(num('step')));
  if (p.get('camera')) out.camera = cameraFromText(p.get('camera')) ?? undefined;
  if (p.get('tf')) out.preset = p.get('tf');
  if (p.get('range')) {
    const r = p.get('range').split(',').map(Number);
    if (r.length === 2 && r.every(Number.isFinite)) out.range = r;
  }
  if (p.get('mapping')) out.mapping = p.get('mapping') === 'log' ? 'log' : 'linear';
  if (p.get('opacity')) {
    const pts = p.get('opacity').split(',').map((s) => s.split(':').map(Number));
    if (pts.length >= 2 && pts.every((q) => q.length === 2 && q.every(Number.isFinite))) out.points = pts;
  }
  if (p.get('mode')) out.mode = p.get('mode');
  if (p.get('precision')) out.scalarPrecision = p.get('precision');
  if (num('samples') !== undefined) out.samples = num('samples');
  if (num('warp') !== undefined) out.warpVoxels = num('warp');
  if (p.get('method')) out.warpMethod = p.get('method');
  if (p.get('surfaces')) out.surfaces = p.get('surfaces').split(/[\s;]+/).filter(Boolean);
  if (p.has('outline')) out.outline = p.get('outline') === '1';
  if (p.has('shading')) out.shading = p.get('shading') === '1';
  if (p.has('invert')) out.invert = p.get('invert') === '1';
  if (p.get('colors')) {
    const stops = p.get('colors').split(',').map((s) => s.split(':'))
      .filter((q) => q.length === 2 && Number.isFinite(Number(q[0])) && /^[0-9a-f]{6}$/i.test(q[1]))
      .map(([t, h]) => [Number(t), [0, 2, 4].map((i) => parseInt(h.slice(i, i + 2), 16) / 255)]);
    if (stops.length >= 2) {
      out.colors = stops;
      out.colorName = p.get('cmap') || 'custom';
    }
  }
  const hex = (k) => (/^[0-9a-f]{6}$/i.test(p.get(k) ?? '') ? `#${p.get(k).toLowerCase()}` : undefined);
  if (hex('bg')) out.background = hex('bg');
  if (p.has('bg2')) out.backgroundTop = hex('bg2') ?? null;
  if (p.get('codec')) out.codec = CODEC_CHOICES.includes(p.get('codec')) ? p.get('codec') : 'auto';
  return out;
}

export function writeHash(v) {
  const p = new URLSearchParams();
  const r = (x) => Number(Number(x).toPrecision(6));
  if (v.dataset) p.set('dataset', v.dataset);
  if (v.field) p.set('field', v.field);
  if (v.step !== undefined) p.set('step', String(v.step));
  if (v.camera) p.set('camera', cameraToText(v.camera));
  if (v.preset) p.set('tf', v.preset);
  if (v.range) p.set('range', v.range.map(r).join(','));
  if (v.mapping === 'log') p.set('mapping', 'log');
  if (v.points) p.set('opacity', v.points.map(([t, a]) => `${r(t.toFixed(4))}:${r(a.toFixed(3))}`).join(','));
  if (v.mode && v.mode !== 'raycast') p.set('mode', v.mode);
  if (v.scalarPrecision && v.scalarPrecision !== 'float32') p.set('precision', v.scalarPrecision);
  if (v.samples) p.set('samples', String(v.samples));
  if (v.warpVoxels) p.set('warp', String(v.warpVoxels));
  if (v.warpMethod && v.warpMethod !== 'trilinear') p.set('method', v.warpMethod);
  if (v.surfaces && v.surfaces.length) p.set('surfaces', v.surfaces.join(' '));
  if (v.outline) p.set('outline', '1');
  if (v.shading) p.set('shading', '1');
  if (v.invert) p.set('invert', '1');
  if (v.colors) {
    const h2 = (x) => Math.round(x * 255).toString(16).padStart(2, '0');
    p.set('colors', v.colors.map(([t, c]) => `${r(t.toFixed(4))}:${c.map(h2).join('')}`).join(','));
    if (v.colorName && v.colorName !== 'custom') p.set('cmap', v.colorName);
  }
  if (v.background && v.background !== '#000000') p.set('bg', v.background.slice(1));
  if (v.backgroundTop) p.set('bg2', v.backgroundTop.slice(1));
  if (v.codec && v.codec !== 'auto') p.set('codec', v.codec);
  // URLSearchParams escapes ',' and ':'; they are safe in a fragment and keep the link readable.
  return '#' + p.toString().replace(/%2C/g, ',').replace(/%3A/g, ':').replace(/%2F/g, '/').replace(/%40/g, '@')
    .replace(/%3D/g, '=');
}
