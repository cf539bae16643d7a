// Fills the status page from /api/status; shows the daemon's state in plain words.
"use strict";

function fill(list, entries) {
  list.replaceChildren();
  for (const [key, value] of entries) {
    const dt = document.createElement("dt");
    dt.textContent = key;
    const dd = document.createElement("dd");
    dd.textContent = value;
    list.append(dt, dd);
  }
}

async function refresh() {
  const state = document.getElementById("connection");
  try {
    const response = await fetch("api/status", { cache: "no-store" });
    if (!response.ok) throw new Error(`status ${response.status}`);
    const s = await response.json();
    state.textContent = `connected · warpvisd ${s.version}`;
    state.className = "state ok";
    fill(document.getElementById("renderer"), [
      ["GL renderer", s.renderer.glRenderer],
      ["GL version", s.renderer.glVersion],
      ["EGL device", `#${s.renderer.deviceIndex} ${s.renderer.deviceName} (${s.renderer.software ? "software" : "hardware"})`],
      ["Self-test", s.renderer.selfTest],
    ]);
    const d = s.dataset;
    fill(document.getElementById("dataset"), [
      ["Name", d.name],
      ["Zones", d.zones.map((z) => `${z.name} ${z.dims.join("×")}`).join(", ")],
      ["Bounding box", d.zones.map((z) => `[${z.lo.map((v) => v.toFixed(3)).join(", ")}] – [${z.hi.map((v) => v.toFixed(3)).join(", ")}]`).join("; ")],
      ["Fields", d.fields.map((f) => `${f.name} (${f.steps} steps, t = ${f.firstTime}…${f.lastTime})`).join(", ")],
    ]);
  } catch (err) {
    state.textContent = `cannot reach the daemon (${err.message}); retrying`;
    state.className = "state bad";
  }
}

refresh();
setInterval(refresh, 5000);
