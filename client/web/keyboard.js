// Keyboard shortcuts for the main controls. Keys typed into a text field, a select or a slider
// stay with that control; everywhere else on the page they drive the viewer.

export const SHORTCUTS = [
  ['← → ↑ ↓', 'orbit (with Shift: pan)', 'orbit'],
  ['+ / −', 'zoom in / out', 'zoom'],
  ['R', 'reset the camera', 'reset'],
  ['F', 'fit the data into the view', 'fit'],
  ['1 … 6', 'look from +x, −x, +y, −y, +z, −z', 'axis'],
  ['Space', 'play / pause', 'play'],
  [', / .', 'previous / next time step', 'step'],
  ['S', 'save the current image', 'save'],
  ['I', 'show / hide the stats', 'stats'],
  ['?', 'show / hide this list', 'help'],
];

const AXES = ['+x', '-x', '+y', '-y', '+z', '-z'];

function ownsKeys(target) {
  if (!(target instanceof HTMLElement)) return false;
  if (target.isContentEditable) return true;
  const tag = target.tagName;
  if (tag === 'TEXTAREA' || tag === 'SELECT') return true;
  if (tag === 'INPUT') return target.type !== 'checkbox' && target.type !== 'button';
  return target.dataset.ownKeys !== undefined; // e.g. the opacity curve
}

// actions: {orbit(dAz, dEl), pan(dx, dy), zoom(factor), reset(), fit(), axis(name), play(),
//           step(delta), save(), stats(), help()}
export function bindKeyboard(actions, target = document) {
  target.addEventListener('keydown', (e) => {
    if (e.defaultPrevented || e.altKey || e.ctrlKey || e.metaKey || ownsKeys(e.target)) return;
    const k = e.key;
    let done = true;
    if (k.startsWith('Arrow')) {
      const dir = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] }[k];
      if (e.shiftKey) actions.pan(dir[0] * 20, dir[1] * 20);
      else actions.orbit(dir[0] * 10, -dir[1] * 10);
    } else if (k === '+' || k === '=') actions.zoom(1.25);
    else if (k === '-' || k === '_') actions.zoom(0.8);
    else if (k === 'r' || k === 'R') actions.reset();
    else if (k === 'f' || k === 'F') actions.fit();
    else if (k >= '1' && k <= '6') actions.axis(AXES[Number(k) - 1]);
    else if (k === ' ' && !(e.target instanceof HTMLButtonElement)) actions.play();
    else if (k === ',' || k === '[') actions.step(-1);
    else if (k === '.' || k === ']') actions.step(1);
    else if (k === 's' || k === 'S') actions.save();
    else if (k === 'i' || k === 'I') actions.stats();
    else if (k === '?') actions.help();
    else done = false;
    if (done) e.preventDefault();
  });
}
