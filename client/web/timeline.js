// Time controls: the step slider, play/pause, speed, step ±1 and the current time.
// Events: 'step' {step}, 'play' {fps}, 'pause'. Playback itself runs in the daemon.
import { formatNumber } from './transfer.js';

export class Timeline extends EventTarget {
  // els: {slider, play, speed, prev, next, label}
  constructor(els) {
    super();
    this.els = els;
    this.times = [0];
    this.step = 0;
    this.playing = false;
    els.slider.addEventListener('input', () => this.go(Number(els.slider.value)));
    els.prev.addEventListener('click', () => this.stepBy(-1));
    els.next.addEventListener('click', () => this.stepBy(1));
    els.play.addEventListener('click', () => this.toggle());
    els.speed.addEventListener('change', () => {
      if (this.playing) this.dispatchEvent(new CustomEvent('play', { detail: { fps: this.fps } }));
    });
    this.render();
  }

  get fps() {
    return Number(this.els.speed.value) || 10;
  }

  set fps(value) {
    const option = [...this.els.speed.options].find((o) => Number(o.value) === Number(value));
    if (option) this.els.speed.value = option.value;
  }

  get count() {
    return this.times.length;
  }

  setTimes(times) {
    this.times = times?.length ? times : [0];
    this.els.slider.max = String(this.count - 1);
    this.step = Math.min(this.step, this.count - 1);
    this.render();
  }

  // The step shown (from a frame or a restore); emits nothing.
  setStep(step) {
    this.step = Math.min(Math.max(0, step), this.count - 1);
    this.render();
  }

  setPlaying(playing) {
    this.playing = playing;
    this.render();
  }

  // A step the user chose: stops playback first.
  go(step) {
    step = Math.min(Math.max(0, Math.round(step)), this.count - 1);
    if (this.playing) this.dispatchEvent(new CustomEvent('pause'));
    this.step = step;
    this.render();
    this.dispatchEvent(new CustomEvent('step', { detail: { step } }));
  }

  stepBy(delta) {
    const n = this.count;
    this.go((this.step + delta + n) % n);
  }

  toggle() {
    if (this.playing) this.dispatchEvent(new CustomEvent('pause'));
    else if (this.count > 1) this.dispatchEvent(new CustomEvent('play', { detail: { fps: this.fps } }));
  }

  render() {
    const { els } = this;
    els.slider.value = String(this.step);
    els.slider.disabled = this.count < 2;
    els.play.textContent = this.playing ? 'Pause' : 'Play';
    els.play.setAttribute('aria-pressed', String(this.playing));
    els.play.disabled = this.count < 2;
    const t = this.times[this.step] ?? 0;
    els.label.textContent = `t = ${formatNumber(t)}  (step ${this.step + 1} of ${this.count})`;
  }
}
