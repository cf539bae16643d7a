// The WebSocket to warpvisd: request ids, answers matched to requests, frames parsed, and
// automatic reconnection with exponential back-off. Knows nothing about the view; the app
// restores the scene when it hears 'open' again.
//
// Events (EventTarget, `detail` holds the data):
//   state    {state: 'connecting'|'open'|'waiting'|'closed', attempt, retryInMs, reason}
//   open     the socket is open (first time or after a reconnect)
//   message  a JSON message (every one, answered or not)
//   frame    {header, sentAt, receivedAt}: a parsed binary frame; sentAt is when the request it
//            answers was sent (undefined when unknown), for request-to-frame latency
import { parseFrameHeader } from './protocol.js';

const BACKOFF_MS = [250, 500, 1000, 2000, 4000, 8000];

// The socket's URL: the token of the page's URL and, when given, the dataset the session opens
// (`?dataset=`: a fleet's proxy routes on it, so a dataset's sessions share one daemon).
export function socketUrl(pageLocation, dataset) {
  const url = new URL('ws', pageLocation);
  url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
  url.hash = '';
  const params = new URLSearchParams();
  const token = new URLSearchParams(pageLocation.search).get('token');
  if (token) params.set('token', token);
  if (dataset) params.set('dataset', dataset);
  const query = params.toString();
  url.search = query ? `?${query}` : '';
  return url.href;
}

export class Connection extends EventTarget {
  // `urlFor(dataset)`: the socket URL for a dataset (socketUrl bound to the page).
  constructor(urlFor) {
    super();
    this.urlFor = urlFor;
    this.dataset = null;
    this.url = urlFor(null);
    this.moving = false; // the close in progress is a move (route, reconnect notice), not a loss
    this.ws = null;
    this.nextId = 1;
    this.attempt = 0;
    this.state = 'closed';
    this.pending = new Map(); // id -> {resolve, reject, onMessage, final}
    this.sentAt = new Map(); // id -> performance.now() when sent
    this.stopped = false;
    this.timer = null;
  }

  connect() {
    this.stopped = false;
    clearTimeout(this.timer);
    this.setState('connecting');
    let ws;
    try {
      ws = new WebSocket(this.url);
    } catch (err) {
      this.scheduleReconnect(err.message);
      return;
    }
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      this.attempt = 0;
      this.setState('open');
      this.dispatchEvent(new CustomEvent('open'));
    };
    ws.onmessage = (event) => this.receive(event.data);
    ws.onclose = (event) => {
      if (this.ws !== ws) return;
      this.ws = null;
      this.failPending(new Error('the connection to the daemon closed'));
      const reason = closeReason(event);
      if (this.stopped) this.setState('closed', { reason });
      else if (this.moving) {
        this.moving = false;
        this.attempt = 0;
        this.timer = setTimeout(() => this.connect(), this.moveAfterMs ?? 0);
      } else this.scheduleReconnect(reason);
    };
    ws.onerror = () => {}; // onclose follows with the details a browser gives
  }

  close() {
    this.stopped = true;
    clearTimeout(this.timer);
    if (this.ws) this.ws.close(1000, 'bye');
  }

  // Closes the socket as if the network dropped it; a reconnect follows (for tests and the UI).
  drop() {
    if (this.ws) this.ws.close(4000, 'dropped by the client');
  }

  // Reconnects at once (the user asked), skipping the rest of a back-off wait.
  retryNow() {
    if (this.state === 'waiting' || this.state === 'closed') {
      this.attempt = 0;
      this.connect();
    }
  }

  // The session is for `dataset` from now on: when the socket was for another one, it moves to a
  // socket for this one (routed by the proxy) and 'open' follows there; returns true then.
  route(dataset) {
    if (dataset === this.dataset) return false;
    this.dataset = dataset;
    this.url = this.urlFor(dataset);
    if (!this.ws) return false; // the next connect uses the new URL
    this.moveNow(0, 'moving to the daemon of the dataset');
    return true;
  }

  // Closes the socket and connects again after `afterMs` (no back-off): a route, or the daemon's
  // `reconnect` (it drains: through the proxy, another daemon takes the session).
  moveNow(afterMs, reason) {
    this.moving = true;
    this.moveAfterMs = afterMs;
    this.ws.close(4001, reason);
  }

  get isOpen() {
    return this.ws !== null && this.ws.readyState === WebSocket.OPEN;
  }

  scheduleReconnect(reason) {
    const base = BACKOFF_MS[Math.min(this.attempt, BACKOFF_MS.length - 1)];
    const delay = Math.round(base * (0.8 + 0.4 * Math.random()));
    this.attempt += 1;
    this.setState('waiting', { retryInMs: delay, reason });
    this.timer = setTimeout(() => this.connect(), delay);
  }

  setState(state, extra = {}) {
    this.state = state;
    this.dispatchEvent(new CustomEvent('state', { detail: { state, attempt: this.attempt, ...extra } }));
  }

  // Sends a request and returns its id; `message.id` is filled in when absent.
  send(message) {
    if (!this.isOpen) return null;
    const id = message.id ?? this.nextId++;
    const text = JSON.stringify({ ...message, id });
    this.sentAt.set(id, performance.now());
    if (this.sentAt.size > 256) this.sentAt.delete(this.sentAt.keys().next().value);
    this.ws.send(text);
    return id;
  }

  // Sends a request and resolves with the first answer whose type is in `finalTypes`, or rejects
  // with the daemon's error (err.code, err.message). `onMessage` sees every other answer with the
  // id (e.g. `progress` before `opened`).
  request(message, finalTypes, onMessage) {
    return new Promise((resolve, reject) => {
      const id = this.send(message);
      if (id === null) {
        reject(Object.assign(new Error('not connected to the daemon'), { code: 'disconnected' }));
        return;
      }
      this.pending.set(id, { resolve, reject, onMessage, finalTypes: [].concat(finalTypes) });
    });
  }

  failPending(error) {
    for (const p of this.pending.values()) p.reject(Object.assign(error, { code: 'disconnected' }));
    this.pending.clear();
    this.sentAt.clear();
  }

  receive(data) {
    if (data instanceof ArrayBuffer) {
      const receivedAt = performance.now();
      let header;
      try {
        header = parseFrameHeader(data);
      } catch (err) {
        this.dispatchEvent(new CustomEvent('message', { detail: { type: 'error', id: null, code: 'internal', message: err.message } }));
        return;
      }
      const sentAt = this.sentAt.get(header.request_id);
      // Coalesced requests never get a frame: forget every id up to this one (but keep a `play`
      // id, whose frames keep coming).
      if (!header.playing) for (const id of this.sentAt.keys()) if (id <= header.request_id) this.sentAt.delete(id);
      this.dispatchEvent(new CustomEvent('frame', { detail: { header, sentAt, receivedAt } }));
      return;
    }
    let message;
    try {
      message = JSON.parse(data);
    } catch {
      return;
    }
    if (message.type === 'reconnect' && this.ws) {
      this.moveNow(message.after_ms ?? 0, 'the daemon is draining');
      this.dispatchEvent(new CustomEvent('message', { detail: message }));
      return;
    }
    const p = message.id !== null && message.id !== undefined ? this.pending.get(message.id) : undefined;
    if (p) {
      if (message.type === 'error') {
        this.pending.delete(message.id);
        p.reject(Object.assign(new Error(message.message), { code: message.code }));
      } else if (p.finalTypes.includes(message.type)) {
        this.pending.delete(message.id);
        p.resolve(message);
      } else if (p.onMessage) {
        p.onMessage(message);
      }
    }
    this.dispatchEvent(new CustomEvent('message', { detail: message }));
  }
}

function closeReason(event) {
  switch (event.code) {
    case 1000: return 'closed';
    case 1006: return 'the daemon cannot be reached';
    case 1008: return 'refused by the daemon (policy)';
    case 1009: return 'a message was too large';
    case 1011: return 'the daemon hit an internal error';
    case 1013: return 'the daemon has too many sessions; trying again later';
    case 4000: return 'dropped';
    case 4001: return event.reason || 'moved';
    default: return event.reason || `closed (code ${event.code})`;
  }
}
