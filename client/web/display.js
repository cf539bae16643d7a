// The frame canvas: decodes frames (createImageBitmap, which decodes off the main thread in
// Chromium and Firefox) and draws the newest one, scaled to the canvas. A frame that finishes
// decoding after a newer one was drawn is dropped. Keeps the newest payload for "save image".
// Video frames come decoded (video.js) and are drawn the same way, by the same sequence rule, so
// a JPEG still and the stream's frames never overwrite a newer picture of the other.

// The size in device pixels a canvas covers on screen (CSS size × devicePixelRatio).
export function screenPixels(canvas) {
  const rect = canvas.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  return [Math.max(1, Math.round(rect.width * dpr)), Math.max(1, Math.round(rect.height * dpr))];
}

// An overlay canvas sized to its on-screen pixels and cleared: its 2D context and the device
// pixels per CSS pixel.
export function clearedOverlay(canvas) {
  [canvas.width, canvas.height] = screenPixels(canvas);
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  return { ctx, dpr: window.devicePixelRatio || 1 };
}

export class Display extends EventTarget {
  constructor(canvas) {
    super();
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d', { alpha: false });
    this.drawnSequence = -1;
    this.framesDrawn = 0;
    this.last = null; // {header, blob}
    this.bitmap = null;
    this.showingVideo = false; // the canvas holds a video frame (newer than `bitmap`)
  }

  // Something was drawn: a JPEG/PNG frame or a video frame.
  get hasPicture() {
    return Boolean(this.bitmap) || this.showingVideo;
  }

  // The size in device pixels the canvas covers on screen (CSS size × devicePixelRatio).
  deviceSize() {
    return screenPixels(this.canvas);
  }

  async show(header) {
    const type = header.encoding === 'png' ? 'image/png' : 'image/jpeg';
    const blob = new Blob([header.payload], { type });
    let bitmap;
    try {
      bitmap = await createImageBitmap(blob);
    } catch (err) {
      this.dispatchEvent(new CustomEvent('error', { detail: `a frame could not be decoded (${err.message})` }));
      return false;
    }
    // Sequence numbers restart with a new session: the app calls resetSequence() on reconnect.
    // The same sequence again is the daemon's answer to an unchanged scene: already on screen.
    if (header.sequence <= this.drawnSequence) {
      bitmap.close();
      if (header.sequence < this.drawnSequence) return false;
      this.framesDrawn += 1;
      this.dispatchEvent(new CustomEvent('drawn', { detail: { header } }));
      return true;
    }
    this.drawnSequence = header.sequence;
    if (this.bitmap) this.bitmap.close();
    this.bitmap = bitmap;
    this.showingVideo = false;
    this.last = { header, blob };
    this.draw();
    this.framesDrawn += 1;
    this.dispatchEvent(new CustomEvent('drawn', { detail: { header } }));
    return true;
  }

  // A decoded VideoFrame: drawn unless a newer frame is on screen, cropped to the header's size
  // (an odd-sized H.264 picture decodes a row or column wider), then closed either way: the
  // decoder's frames are few, and one held back stalls it.
  showVideoFrame(frame, header) {
    if (header.sequence <= this.drawnSequence) {
      frame.close();
      return false;
    }
    this.drawnSequence = header.sequence;
    const { ctx, canvas } = this;
    ctx.imageSmoothingEnabled = true;
    ctx.imageSmoothingQuality = 'high';
    ctx.drawImage(frame, 0, 0, header.width, header.height, 0, 0, canvas.width, canvas.height);
    frame.close();
    this.showingVideo = true;
    this.framesDrawn += 1;
    this.dispatchEvent(new CustomEvent('drawn', { detail: { header } }));
    return true;
  }

  // Resizes the backing store to the on-screen size and redraws the last frame stretched to it
  // (until the re-requested frame arrives).
  fitToScreen() {
    const [w, h] = this.deviceSize();
    if (this.canvas.width !== w || this.canvas.height !== h) {
      // A video frame is closed once drawn: the canvas itself is its only copy.
      const copy = this.showingVideo && this.canvas.width > 0 && this.canvas.height > 0 ? this.copy() : null;
      this.canvas.width = w;
      this.canvas.height = h;
      if (copy) this.ctx.drawImage(copy, 0, 0, w, h);
      else this.draw();
    }
  }

  copy() {
    const c = new OffscreenCanvas(this.canvas.width, this.canvas.height);
    c.getContext('2d').drawImage(this.canvas, 0, 0);
    return c;
  }

  draw() {
    const { ctx, canvas } = this;
    if (!this.bitmap) {
      ctx.fillStyle = getComputedStyle(canvas).getPropertyValue('--canvas-bg') || '#000';
      ctx.fillRect(0, 0, canvas.width, canvas.height);
      return;
    }
    ctx.imageSmoothingEnabled = true;
    ctx.imageSmoothingQuality = 'high';
    ctx.drawImage(this.bitmap, 0, 0, canvas.width, canvas.height);
  }

  resetSequence() {
    this.drawnSequence = -1;
  }

  // Downloads the newest frame as delivered (JPEG or PNG), named after the view.
  save(name) {
    if (!this.last) return false;
    const ext = this.last.header.encoding === 'png' ? 'png' : 'jpg';
    const url = URL.createObjectURL(this.last.blob);
    const a = document.createElement('a');
    a.href = url;
    a.download = `${name}.${ext}`;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
    return true;
  }
}
