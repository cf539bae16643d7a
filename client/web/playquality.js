// Playback at reduced quality. When full-quality frames cannot keep up with the rate asked, the
// played frames are made smaller (and sampled as coarsely as a drag) until they can, as dragging
// does; the app adjusts once a second from the measured cost of the played frames and returns to
// full quality on pause. A pure function, so the rule is checked without a daemon.

export const PLAY_QUALITY = {
  minScale: 0.25,   // never below a quarter of the width and height
  headroom: 0.8,    // aim at 80 % of the frame interval
  raiseRatio: 1.15, // a larger scale only when it is clearly affordable (no flicker between two)
  // Full quality samples the rays about three times as densely as reduced frames: going back to
  // it needs the reduced estimate to allow well over the whole frame.
  fullRatio: 1.5,
  keepingUp: 0.95,  // achieved / asked at or above this: the rate is met
};

// The next scale (1: full quality) from the current one, the rate asked and achieved, the played
// frames' cost per pixel (render + readback + encode, ms) and the full frame's pixel count.
export function nextPlayScale({ scale, askedFps, achievedFps, msPerPixel, pixels }) {
  const q = PLAY_QUALITY;
  if (!(msPerPixel > 0) || !(pixels > 0) || !(askedFps > 0)) return scale;
  const budgetMs = (1000 / askedFps) * q.headroom;
  const affordable = Math.sqrt(budgetMs / (msPerPixel * pixels)); // scale whose frame fits the budget
  const keepingUp = achievedFps >= q.keepingUp * askedFps;
  if (!keepingUp && affordable < scale) return Math.max(q.minScale, affordable);
  if (scale < 1 && keepingUp) {
    if (affordable >= q.fullRatio) return 1;
    if (affordable >= q.raiseRatio * scale) return Math.min(affordable, 1 / q.raiseRatio);
  }
  return scale;
}
