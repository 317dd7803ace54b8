// The HMI's DOM pieces (hmi.js feeds them): joint panels, the services table, number format.
export const el = (id) => document.getElementById(id);

// Metres shown in millimetres with 0.1 mm: the resolution an operator reads off a 1.1 m stroke.
export function fmtMm(m) {
  return m === undefined || m === null ? "" : `${(m * 1000).toFixed(1)} mm`;
}

const FIELDS = [["position", "position"], ["reference", "reference"], ["setpoint", "setpoint"],
  ["error", "tracking error"], ["mode", "controller"], ["valve", "valve"]];

// Six panels, joint 1..6, named from the parameter file when the bridge has it.
export function jointPanels(root, joints) {
  for (let id = 1; id <= 6; id++) {
    const info = joints[id - 1];
    const panel = document.createElement("div");
    panel.className = "joint";
    panel.id = `j${id}`;
    const h = document.createElement("h3");
    const name = document.createElement("span");
    name.textContent = `${id} ${info ? info.name : ""}`;
    const flags = document.createElement("span");
    flags.className = "flags";
    h.append(name, flags);
    const dl = document.createElement("dl");
    for (const [field, label] of FIELDS) {
      const dt = document.createElement("dt");
      dt.textContent = label;
      const dd = document.createElement("dd");
      dd.dataset.field = field;
      dl.append(dt, dd);
    }
    panel.append(h, dl);
    root.appendChild(panel);
  }
}

// One row per service heard: health, age of its last beat, message. A service is lost after
// three of its periods without a beat (the project's rule, Heartbeat.period_s). Returns the
// faults: services lost or not healthy.
export function renderHeartbeats(table, heartbeats, enumName) {
  const now = performance.now();
  const faults = [];
  const rows = [...heartbeats.entries()].sort(([a], [b]) => a.localeCompare(b)).map(([name, { m, seen }]) => {
    const age = (now - seen) / 1000;
    const lost = age > 3 * m.period_s;
    const health = lost ? "lost" : enumName("HealthLevel", m.health);
    if (health !== "ok") faults.push(`${name}: ${health}${m.message ? ` (${m.message})` : ""}`);
    const tr = document.createElement("tr");
    tr.dataset.service = name;
    tr.className = health === "ok" ? "" : health === "warn" ? "warn" : "bad";
    for (const text of [name, health, `${age.toFixed(1)} s`]) {
      const td = document.createElement("td");
      td.textContent = text;
      tr.appendChild(td);
    }
    return tr;
  });
  table.tBodies[0].replaceChildren(...rows);
  return faults;
}
