// Camera math for the viewer, in the daemon's terms (ParaView names: position, focal_point,
// view_up, view_angle, projection, parallel_scale). Pure functions: each takes a camera and
// returns a new one, so the caller decides when to send it.

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const length = (a) => Math.hypot(a[0], a[1], a[2]);
const normalize = (a) => {
  const l = length(a);
  return l > 0 ? scale(a, 1 / l) : [0, 0, 0];
};
const rad = (deg) => (deg * Math.PI) / 180;

// Rotates v about the unit axis by `angle` radians (Rodrigues' formula).
function rotate(v, axis, angle) {
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const k = cross(axis, v);
  const d = dot(axis, v) * (1 - c);
  return [v[0] * c + k[0] * s + axis[0] * d, v[1] * c + k[1] * s + axis[1] * d, v[2] * c + k[2] * s + axis[2] * d];
}

export function copyCamera(c) {
  return {
    position: [...c.position],
    focal_point: [...c.focal_point],
    view_up: [...c.view_up],
    view_angle: c.view_angle ?? 30,
    projection: c.projection ?? 'perspective',
    parallel_scale: c.parallel_scale ?? 1,
  };
}

// The unit vectors of the view: forward (towards the focal point), right and up on the screen.
export function basis(c) {
  const forward = normalize(sub(c.focal_point, c.position));
  let right = normalize(cross(forward, c.view_up));
  if (length(right) === 0) right = normalize(cross(forward, Math.abs(forward[1]) < 0.9 ? [0, 1, 0] : [1, 0, 0]));
  const up = cross(right, forward);
  return { forward, right, up };
}

// The daemon's orbitDirection: +z turned about +y by the azimuth (towards +x), then tilted
// towards +y by the elevation. The camera sits at focal_point + distance · direction.
export function orbitDirection(azimuthDeg, elevationDeg) {
  const az = rad(azimuthDeg);
  const el = rad(elevationDeg);
  return [Math.cos(el) * Math.sin(az), Math.sin(el), Math.cos(el) * Math.cos(az)];
}

// Turns the camera about its focal point: `dAz` degrees about the screen's up axis, `dEl` degrees
// about its right axis (a trackball: the view up turns with the elevation, so the poles pass).
export function orbit(c, dAz, dEl) {
  const { right, up } = basis(c);
  let offset = sub(c.position, c.focal_point);
  offset = rotate(offset, up, rad(-dAz));
  let newUp = up;
  const newRight = rotate(right, up, rad(-dAz));
  offset = rotate(offset, newRight, rad(dEl));
  newUp = rotate(newUp, newRight, rad(dEl));
  return { ...copyCamera(c), position: add(c.focal_point, offset), view_up: normalize(newUp) };
}

// World units per screen pixel at the focal point, for a view `heightPx` pixels high.
export function unitsPerPixel(c, heightPx) {
  if (c.projection === 'orthographic') return (2 * c.parallel_scale) / heightPx;
  const distance = length(sub(c.focal_point, c.position));
  return (2 * distance * Math.tan(rad(c.view_angle) / 2)) / heightPx;
}

// Moves camera and focal point in the view plane so the scene follows the pointer by
// (dxPx, dyPx) screen pixels (y down, as in DOM events).
export function pan(c, dxPx, dyPx, heightPx) {
  const { right, up } = basis(c);
  const k = unitsPerPixel(c, heightPx);
  const shift = add(scale(right, -dxPx * k), scale(up, dyPx * k));
  return { ...copyCamera(c), position: add(c.position, shift), focal_point: add(c.focal_point, shift) };
}

// Zooms by `factor` (> 1: closer) by moving towards the focal point (perspective) or shrinking
// the parallel scale (orthographic). The distance never reaches 0.
export function zoom(c, factor) {
  const out = copyCamera(c);
  if (!(factor > 0)) return out;
  if (c.projection === 'orthographic') {
    out.parallel_scale = c.parallel_scale / factor;
    return out;
  }
  const offset = sub(c.position, c.focal_point);
  const distance = length(offset);
  const next = Math.max(distance / factor, 1e-6 * Math.max(1, distance));
  out.position = add(c.focal_point, scale(offset, next / distance));
  return out;
}

// How far from the focal point, along the direction to the camera, the box ends (null when the
// focal point is outside the box): a perspective camera nearer than that is inside the data.
export function nearSideDistance(c, box) {
  const d = sub(c.position, c.focal_point);
  const n = length(d);
  if (!(n > 0)) return null;
  const f = c.focal_point;
  let t = Infinity;
  for (let i = 0; i < 3; i++) {
    if (f[i] < box.lo[i] || f[i] > box.hi[i]) return null;
    const u = d[i] / n;
    if (u > 0) t = Math.min(t, (box.hi[i] - f[i]) / u);
    else if (u < 0) t = Math.min(t, (box.lo[i] - f[i]) / u);
  }
  return Number.isFinite(t) ? t : null;
}

// `next` (a camera change from `prev`), kept from moving a perspective camera in past the near
// side of the data's box (2 % of its diagonal short of it): the wheel stops there instead of
// flying into the volume. Moves outward, orbits and pans are untouched.
export function keepOutside(next, prev, box) {
  if (!box || next.projection === 'orthographic') return next;
  const limit = nearSideDistance(next, box);
  if (limit === null) return next;
  const diagonal = length(sub(box.hi, box.lo));
  const least = limit + 0.02 * diagonal;
  const dNext = length(sub(next.position, next.focal_point));
  const dPrev = length(sub(prev.position, prev.focal_point));
  if (dNext >= least || dNext >= dPrev) return next;
  const keep = Math.min(least, dPrev);  // already inside (a link, a pan): no further in
  const out = copyCamera(next);
  out.position = add(next.focal_point, scale(sub(next.position, next.focal_point), keep / dNext));
  return out;
}

// The bounding box of all zones (from `opened.zones`), as {lo, hi}.
export function boxOfZones(zones) {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const z of zones ?? []) {
    for (let i = 0; i < 3; i++) {
      lo[i] = Math.min(lo[i], z.lo[i]);
      hi[i] = Math.max(hi[i], z.hi[i]);
    }
  }
  if (!Number.isFinite(lo[0])) return { lo: [-1, -1, -1], hi: [1, 1, 1] };
  return { lo, hi };
}

// A view up that is usable with the view direction: `viewUp` unless (nearly) parallel to it,
// else the coordinate axis least aligned with the direction.
function usableUp(forward, viewUp) {
  if (length(cross(forward, normalize(viewUp))) >= 1e-3) return viewUp;
  const a = forward.map(Math.abs);
  let axis = [1, 0, 0];
  if (a[1] <= a[0] && a[1] <= a[2]) axis = [0, 1, 0];
  else if (a[2] <= a[0] && a[2] <= a[1]) axis = [0, 0, 1];
  return normalize(sub(axis, scale(forward, dot(axis, forward))));
}

// Fits the box's bounding sphere into the view (filling `fill` of it), looking along -direction:
// the same rule as the daemon's fitCamera, so a client-side fit matches the daemon's `fit`.
export function fit(box, direction, like, aspect, fill = 0.95) {
  const angle = like.view_angle ?? 30;
  const center = scale(add(box.lo, box.hi), 0.5);
  let radius = 0.5 * length(sub(box.hi, box.lo));
  if (!(radius > 0)) radius = 1;
  const dir = length(direction) > 0 ? normalize(direction) : [0, 0, 1];
  const halfY = rad(angle) / 2;
  const halfX = Math.atan(Math.tan(halfY) * (aspect > 0 ? aspect : 1));
  const distance = radius / Math.sin(Math.min(halfY, halfX)) / fill;
  return {
    ...copyCamera(like),
    focal_point: center,
    position: add(center, scale(dir, distance)),
    view_up: usableUp(scale(dir, -1), like.view_up ?? [0, 1, 0]),
    parallel_scale: radius / fill / Math.min(1, aspect > 0 ? aspect : 1),
  };
}

// Refits from the camera's current direction.
export function refit(c, box, aspect) {
  return fit(box, sub(c.position, c.focal_point), c, aspect);
}

// Axis-aligned views: the camera looks along -dir (so "+x" shows the scene seen from +x).
export const AXIS_VIEWS = {
  '+x': { dir: [1, 0, 0], up: [0, 1, 0] },
  '-x': { dir: [-1, 0, 0], up: [0, 1, 0] },
  '+y': { dir: [0, 1, 0], up: [0, 0, -1] },
  '-y': { dir: [0, -1, 0], up: [0, 0, 1] },
  '+z': { dir: [0, 0, 1], up: [0, 1, 0] },
  '-z': { dir: [0, 0, -1], up: [0, 1, 0] },
};

export function axisView(name, box, like, aspect) {
  const v = AXIS_VIEWS[name];
  return fit(box, v.dir, { ...copyCamera(like), view_up: v.up }, aspect);
}

// Compact text forms for the URL: nine numbers, rounded to keep the link short.
export function cameraToText(c) {
  const r = (x) => Number(x.toPrecision(6));
  const nums = [...c.position, ...c.focal_point, ...c.view_up].map(r);
  let text = nums.join(',');
  if (c.projection === 'orthographic') text += `,o${r(c.parallel_scale)}`;
  return text;
}

export function cameraFromText(text, like) {
  const parts = String(text).split(',');
  const nums = parts.slice(0, 9).map(Number);
  if (nums.length !== 9 || nums.some((x) => !Number.isFinite(x))) return null;
  const c = {
    ...copyCamera(like ?? { position: [0, 0, 1], focal_point: [0, 0, 0], view_up: [0, 1, 0] }),
    position: nums.slice(0, 3),
    focal_point: nums.slice(3, 6),
    view_up: nums.slice(6, 9),
  };
  if (parts[9]?.startsWith('o')) {
    const s = Number(parts[9].slice(1));
    if (s > 0) {
      c.projection = 'orthographic';
      c.parallel_scale = s;
    }
  }
  if (length(sub(c.position, c.focal_point)) === 0 || length(cross(basis(c).forward, c.view_up)) < 1e-6) return null;
  return c;
}
