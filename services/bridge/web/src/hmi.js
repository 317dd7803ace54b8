// bolter's web operator HMI: a Foxglove WebSocket client (npm's @foxglove/ws-protocol) of the
// bolter-bridge that served this page. Every sample is decoded with the schema the bridge
// advertises for its channel (Foxglove's OMG IDL parser and CDR reader); goals, emergency stops
// and authority requests are encoded from the same schemas. Enum and status-bit names come
// from the IDL the bridge serves (/bolter.idl), the joints' names, limits and named poses from
// its /config.json (the deployment's parameter file): nothing of the message model is written
// here a second time.
//
// URL: http://HOST:PORT/[?token=TOKEN][&station=NAME][&arm=BOOM]. The token (a bridge listening
// beyond loopback) is needed to publish; the station is this HMI's name as command authority and
// goal source (default: "hmi-" and four random letters, kept for the browser tab). On a machine
// with several booms (a bridge with --arms: config.json's arms) the page commands one of them,
// `arm` (default: the first), chosen with the boom buttons in its header: its per-arm topics
// (bolter/ARM/joint_state, .../goal, .../authority_request, ...) stand for the plain names below.
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";
import { FoxgloveClient } from "@foxglove/ws-protocol";

import { el, fmtMm, jointPanels, renderHeartbeats } from "./view.js";

const params = new URLSearchParams(location.search);
const station = params.get("station") || sessionStorage.getItem("bolter-station") ||
  `hmi-${Math.random().toString(36).slice(2, 6)}`;
sessionStorage.setItem("bolter-station", station);
const token = params.get("token");

const SUBSCRIBED = ["bolter/joint_state", "bolter/reference", "bolter/setpoint",
  "bolter/controller_status", "bolter/valve_command", "bolter/heartbeat", "bolter/goal_status",
  "bolter/authority_state", "bolter/emergency_stop", "bolter/tool_state"];
const PUBLISHED = ["bolter/goal", "bolter/emergency_stop", "bolter/authority_request"];

// What the page knows: the newest sample per topic (and joint), and this station's goals.
const state = {
  connected: false, canPublish: false, joints: new Map(), heartbeats: new Map(),
  authority: null, estop: null, tool: null, goals: new Map(), lastGoalId: null, config: null,
  names: { enums: new Map(), flags: [] },
};
const readers = new Map();  // subscription id -> {topic, reader}
const writers = new Map();  // topic -> {channel, writer}
let client = null, seq = 0n, lastTick = 0n, arm = "";
// Ids chosen by this page, increasing across reloads of the same station (the planner ignores
// an authority request id at or below the highest it took from a station).
let nextId = BigInt(Date.now()) * 1000n;

function joint(id) {
  if (!state.joints.has(id)) state.joints.set(id, {});
  return state.joints.get(id);
}

// ---------------------------------------------------------------- names from the IDL
async function loadNames() {
  const idl = await (await fetch("bolter.idl")).text();
  for (const def of parseIDL(idl)) {
    const consts = def.definitions.filter((d) => d.isConstant);
    if (def.name === "bolter::msg") {
      state.names.flags = consts.filter((c) => c.name.startsWith("JOINT_"))
        .map((c) => ({ bit: Number(c.value), name: c.name.slice(6).toLowerCase() }));
    } else if (def.aggregatedKind === "module" && consts.length) {
      state.names.enums.set(def.name.split("::").pop(),
        new Map(consts.map((c) => [Number(c.value), c.name])));
    }
  }
}
// The name of value `v` of enum `type` without its prefix ("MODE_ACTIVE" -> "active").
export function enumName(type, v) {
  const n = state.names.enums.get(type)?.get(Number(v));
  return n ? n.replace(/^[A-Z]+_/, "").toLowerCase() : String(v);
}
// The value of enum `type`'s constant `name` (its IDL name, "GOAL_TOOL_POSE"): what a message
// written here carries, from the IDL the bridge serves rather than a copy of its order.
function enumValue(type, name) {
  for (const [v, n] of state.names.enums.get(type) ?? []) if (n === name) return v;
  throw new Error(`${type} has no ${name} in the bridge's IDL`);
}
function flagNames(flags) {
  return state.names.flags.filter((f) => flags & f.bit).map((f) => f.name);
}

// ---------------------------------------------------------------- connection
function connect() {
  const ws = new URL(location.href);
  ws.protocol = location.protocol === "https:" ? "wss:" : "ws:";
  ws.pathname = "/";
  // Ten samples a second per joint and topic: what the panels show (render() runs at 10 Hz);
  // more would only cost a panel PC's CPU. Events (goal status, authority, e-stop) are never
  // limited by the bridge.
  // The token as given: the bridge compares it undecoded (it has no '&', '#' or space).
  ws.search = `?rate_hz=10${token ? `&token=${token}` : ""}`;
  ws.hash = "";
  client = new FoxgloveClient({
    ws: new WebSocket(ws.toString(), [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  client.on("open", () => { state.connected = true; });
  client.on("close", () => {
    state.connected = false;
    readers.clear();
    writers.clear();
    setTimeout(connect, 1000);
  });
  client.on("error", (e) => console.warn("bridge:", e));
  client.on("serverInfo", (info) => {
    state.canPublish = (info.capabilities || []).includes("clientPublish");
  });
  client.on("status", (s) => console.warn(`bridge status ${s.level}: ${s.message}`));
  client.on("advertise", onAdvertise);
  client.on("message", onMessage);
}

// The plain name a channel stands for on this page: a machine topic's own, this page's boom's
// copy of a per-arm topic its plain name ("bolter/left/goal" -> "bolter/goal"), and null for
// another boom's copy.
function plainTopic(topic) {
  const m = /^bolter\/([a-z][a-z0-9_]{0,15})\/(.+)$/.exec(topic);
  if (!m || !state.config.arms.includes(m[1])) return topic;
  return m[1] === arm ? `bolter/${m[2]}` : null;
}

function onAdvertise(channels) {
  for (const ch of channels) {
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl") continue;
    const topic = plainTopic(ch.topic);
    if (topic === null) continue;
    const defs = parseIDL(ch.schema);
    if (SUBSCRIBED.includes(topic))
      readers.set(client.subscribe(ch.id), { topic, reader: new MessageReader(ch.schemaName, defs) });
    if (PUBLISHED.includes(topic) && state.canPublish) {
      const channel = client.advertise({ topic: ch.topic, encoding: "cdr", schemaName: ch.schemaName });
      writers.set(topic, { channel, writer: new MessageWriter(ch.schemaName, defs) });
    }
  }
}

// The boom buttons: another boom is another page (this URL with its arm), whose subscriptions,
// goals and authority are that boom's.
function buildBooms(arms) {
  const box = el("booms");
  box.hidden = arms.length === 0;
  for (const a of arms) {
    const b = document.createElement("button");
    b.className = `small${a === arm ? " active" : ""}`;
    b.dataset.arm = a;
    b.textContent = `${a} boom`;
    b.onclick = () => {
      if (a === arm) return;
      const url = new URL(location.href);
      url.searchParams.set("arm", a);
      location.assign(url.toString());
    };
    box.appendChild(b);
  }
}

function onMessage({ subscriptionId, data }) {
  const sub = readers.get(subscriptionId);
  if (!sub) return;
  const m = sub.reader.readMessage(data);
  switch (sub.topic) {
    case "bolter/joint_state": joint(m.joint).state = m; lastTick = BigInt(m.header.tick); break;
    case "bolter/reference": joint(m.joint).reference = m; break;
    case "bolter/setpoint": joint(m.joint).setpoint = m; break;
    case "bolter/controller_status": joint(m.joint).status = m; break;
    case "bolter/valve_command": joint(m.joint).valve = m; break;
    case "bolter/heartbeat": state.heartbeats.set(m.service, { m, seen: performance.now() }); break;
    case "bolter/authority_state": onAuthority(m); break;
    case "bolter/emergency_stop": state.estop = m; break;
    case "bolter/tool_state": state.tool = m; break;
    case "bolter/goal_status":
      if (state.goals.has(String(m.goal_id))) state.goals.get(String(m.goal_id)).status = m;
      onPlanStatus(String(m.goal_id), m);
      break;
  }
}

// ---------------------------------------------------------------- publishing
function header() {
  return { seq: ++seq, stamp_ns: BigInt(Date.now()) * 1000000n, tick: lastTick };
}
function publish(topic, msg) {
  const w = writers.get(topic);
  if (!w) {
    showGoal(null, !state.connected ? "not connected to the bridge"
      : "this HMI is read-only: the bridge asks for a token (open it with ?token=TOKEN)");
    return false;
  }
  client.sendMessage(w.channel, w.writer.writeMessage(msg));
  return true;
}

// The goal kinds this page sends, by their GoalKind constants.
const KIND = { move: "GOAL_MOVE_JOINTS", pose: "GOAL_NAMED_POSE", jog: "GOAL_JOG",
  stop: "GOAL_STOP", tool_pose: "GOAL_TOOL_POSE" };
function sendGoal(kind, fields, label) {
  return sendGoalKind(enumValue("GoalKind", KIND[kind]), fields, label);
}
// A goal of GoalKind value `kind`; its id, or null when it could not be sent.
function sendGoalKind(kind, fields, label) {
  const goalId = ++nextId;
  const goal = {
    header: header(), goal_id: goalId, kind,
    target: [0, 0, 0, 0, 0, 0],
    pose_name: "", jog_joint: 0, jog_velocity: 0, jog_duration_s: 0, duration_s: 0,
    source: station, ...fields,
  };
  state.goals.set(String(goalId), { label, status: null });
  // Only the newest goal's status is shown: older ones go (a held jog sends five a second).
  while (state.goals.size > 64) state.goals.delete(state.goals.keys().next().value);
  state.lastGoalId = String(goalId);
  if (!publish("bolter/goal", goal)) {
    state.lastGoalId = null;
    return null;
  }
  return String(goalId);
}

// ---------------------------------------------------------------- bolting plans
// The plans the bridge offers this page's boom (config.json's plans: read and checked through
// the boom's inverse kinematics by the bridge, each hole with the goals the plan runner sends
// for it). The operator picks a hole and positions the bit at its standoff (the runner's
// drill-at); the planner's completed status gives the bit's positioning error, and Drill is
// the confirmation: the runner's approach, then its retract once the approach completed. A
// goal that is rejected or stopped (by another goal, a stop) ends the hole's run.
const plan = { list: [], current: null, hole: null, phase: "idle", step: null, ids: {},
  done: new Set(), message: "" };
function buildPlans(plans) {
  plan.list = plans.filter((p) => !p.error && p.arm === arm);
  el("plan-row").hidden = plan.list.length === 0;
  const select = el("plan-select");
  plan.list.forEach((p, i) => {
    const o = document.createElement("option");
    o.value = String(i);
    o.textContent = `${p.file} (${p.holes.length} holes)`;
    select.appendChild(o);
  });
  select.onchange = () => selectPlan(Number(select.value));
  el("plan-position").onclick = () => planSend("position");
  el("plan-drill").onclick = () => planSend("approach");
  if (plan.list.length) selectPlan(0);
}
function selectPlan(i) {
  plan.current = plan.list[i];
  plan.done.clear();
  const holes = el("holes");
  holes.replaceChildren(...plan.current.holes.map((h) => {
    const b = document.createElement("button");
    b.className = "small";
    b.dataset.hole = String(h.number);
    b.textContent = String(h.number);
    b.title = h.label;
    b.onclick = () => selectHole(h.number);
    return b;
  }));
  selectHole(plan.current.holes[0].number);
}
function selectHole(n) {
  plan.hole = plan.current.holes.find((h) => h.number === n);
  plan.phase = "idle";
  plan.message = "";
}
function planSend(what) {
  const h = plan.hole;
  if (!h) return;
  const goal = what === "position" ? h.position : what === "approach" ? h.drill[0] : h.drill[1];
  const id = sendGoalKind(goal.kind, { target: goal.target },
    `hole ${h.number} (${h.label}): ${goal.text}`);
  if (id === null) return;
  plan.ids[what] = id;
  plan.step = { what, id };
  plan.phase = what === "position" ? "positioning" : what === "approach" ? "approaching" : "retracting";
}
// A goal status of this page's: the plan's next step when it is its current goal's end.
function onPlanStatus(id, m) {
  if (!plan.step || plan.step.id !== id) return;
  const s = enumName("GoalState", m.state);
  if (s === "rejected" || s === "stopped") {
    plan.message = `${plan.step.what} ${s}: ${m.reason}`;
    plan.phase = "idle";
    plan.step = null;
    return;
  }
  if (s !== "completed") return;
  const what = plan.step.what;
  plan.step = null;
  if (what === "position") {
    plan.phase = "positioned";  // the confirmation point
    plan.message = m.reason;
  } else if (what === "approach") {
    planSend("retract");
  } else {
    plan.done.add(plan.hole.number);
    const next = plan.current.holes.find((h) => !plan.done.has(h.number));
    const drilled = plan.hole.number;
    if (next) selectHole(next.number);
    else plan.phase = "idle";
    plan.message = `hole ${drilled} drilled`;
  }
}
function renderPlan() {
  if (!plan.hole) return;
  for (const b of el("holes").children) {
    const n = Number(b.dataset.hole);
    b.classList.toggle("selected", n === plan.hole.number);
    b.classList.toggle("done", plan.done.has(n));
  }
  el("plan-drill").disabled = plan.phase !== "positioned";
  el("plan-position").disabled = plan.phase === "positioning" || plan.phase === "approaching" ||
    plan.phase === "retracting";
  const box = el("plan-status");
  box.dataset.hole = String(plan.hole.number);
  box.dataset.phase = plan.phase;
  box.dataset.done = [...plan.done].join(",");
  box.dataset.message = plan.message;
  let text = `hole ${plan.hole.number} (${plan.hole.label}) ${plan.phase}`;
  if (state.tool) {  // how far the bit is from the hole's standoff point, live
    const d = Math.hypot(...plan.hole.standoff_m.map((v, i) => v - state.tool.position[i]));
    text += `, bit ${(d * 1000).toFixed(1)} mm from its standoff`;
  }
  box.textContent = plan.message ? `${text}: ${plan.message}` : text;
}

// Authority: the request is re-sent with the same id until the planner answers (the topic is
// volatile: a request before the planner matched is lost), as the console does.
let pendingAuthority = null;
function sendAuthority(action) {
  const ids = { request: "AUTHORITY_REQUEST", release: "AUTHORITY_RELEASE",
    keepalive: "AUTHORITY_KEEPALIVE" };  // AuthorityAction constants
  const id = action === "keepalive" ? ++nextId : pendingAuthority?.action === action
    ? pendingAuthority.id : ++nextId;
  if (action !== "keepalive") pendingAuthority = { action, id, until: performance.now() + 5000 };
  publish("bolter/authority_request",
    { header: header(), station, action: enumValue("AuthorityAction", ids[action]),
      request_id: id });
}
function onAuthority(m) {
  state.authority = m;
  if (pendingAuthority && m.decision_station === station &&
      BigInt(m.decision_request_id) === pendingAuthority.id) pendingAuthority = null;
}
let nextKeepAlive = 0;
setInterval(() => {
  const now = performance.now();
  if (pendingAuthority) {
    if (now > pendingAuthority.until) pendingAuthority = null;
    else sendAuthority(pendingAuthority.action);
  }
  // The holder's keep-alive, a fifth of the timeout: four may be lost before the hold lapses.
  const a = state.authority;
  if (a && a.holder === station && now >= nextKeepAlive) {
    sendAuthority("keepalive");
    nextKeepAlive = now + Math.max(50, (a.timeout_s * 1000) / 5);
  }
}, 500);

function estop(engaged) {
  publish("bolter/emergency_stop", { header: header(), engaged, source: station });
}

// ---------------------------------------------------------------- controls
function showGoal(id, text) {
  const box = el("goal-status");
  box.dataset.goalId = id ?? "";
  box.dataset.state = id ? box.dataset.state : "error";
  box.className = id ? box.className : "rejected";
  box.textContent = text;
}

function buildControls(config) {
  el("station").textContent = station;
  jointPanels(el("joints"), config.joints);
  const poses = el("poses");
  for (const p of config.poses) {
    const b = document.createElement("button");
    b.textContent = p.name;
    b.dataset.pose = p.name;
    b.onclick = () => sendGoal("pose", { pose_name: p.name }, `pose ${p.name}`);
    poses.appendChild(b);
  }
  if (!config.poses.length) poses.append("the bridge was given no parameter file: no named poses");
  const targets = el("targets");
  for (let j = 1; j <= 6; j++) {
    const input = document.createElement("input");
    input.id = `target-${j}`;
    input.type = "number";
    input.step = "0.001";
    const lim = config.joints[j - 1];
    if (lim) { input.min = lim.position_min_m; input.max = lim.position_max_m; }
    targets.insertBefore(input, el("targets-copy"));
  }
  el("targets-copy").onclick = () => {
    for (let j = 1; j <= 6; j++) {
      const s = state.joints.get(j)?.state;
      if (s) el(`target-${j}`).value = s.position.toFixed(3);
    }
  };
  el("targets-move").onclick = () => {
    const target = [];
    for (let j = 1; j <= 6; j++) {
      const v = el(`target-${j}`).value.trim();
      const x = Number(v);
      if (v === "" || !Number.isFinite(x)) return showGoal(null, `joint ${j}: '${v}' is not a number`);
      target.push(x);
    }
    sendGoal("move", { target }, `move ${target.join(" ")}`);
  };
  // The bit to a point with the feed along a direction (machine frame, m; the planner's
  // drill-at: a straight line where it can, the feed retracted), from typed numbers.
  const DRILL = ["x", "y", "z", "dx", "dy", "dz"];
  const drill = el("drill");
  DRILL.forEach((name, i) => {
    const input = document.createElement("input");
    input.id = `drill-${name}`;
    input.type = "number";
    input.step = "0.001";
    input.title = name;
    input.placeholder = name;
    if (i === 5) input.value = "1";  // up: a roof hole
    else if (i > 2) input.value = "0";
    drill.insertBefore(input, el("drill-copy"));
  });
  el("drill-copy").onclick = () => {
    if (!state.tool) return;
    DRILL.forEach((name, i) => {
      const v = i < 3 ? state.tool.position[i] : state.tool.direction[i - 3];
      el(`drill-${name}`).value = v.toFixed(3);
    });
  };
  el("drill-at").onclick = () => {
    const target = [];
    for (const name of DRILL) {
      const v = el(`drill-${name}`).value.trim();
      const x = Number(v);
      if (v === "" || !Number.isFinite(x)) return showGoal(null, `${name}: '${v}' is not a number`);
      target.push(x);
    }
    sendGoal("tool_pose", { target }, `drill-at ${target.join(" ")}`);
  };
  // Jog while held, with a deadman: on press a jog of JOG_RENEW_S, renewed every JOG_RENEW_MS
  // while the button is held (the planner continues the same jog without a stop), and a stop
  // on release (or when the pointer leaves or is cancelled). A page that goes silent (closed,
  // its network gone) sends no renewal, and its joint is at rest JOG_RENEW_S plus the ramps
  // after the last one.
  const JOG_RENEW_S = 0.5, JOG_RENEW_MS = 200;
  const jog = el("jog");
  for (let j = 1; j <= 6; j++) {
    for (const sign of [-1, 1]) {
      const b = document.createElement("button");
      b.id = `jog-${j}-${sign > 0 ? "plus" : "minus"}`;
      b.textContent = `${j} ${sign > 0 ? "+" : "−"}`;
      let held = false, renewal = null;
      const release = () => {
        if (!held) return;
        held = false;
        clearInterval(renewal);
        sendGoal("stop", {}, "stop (jog released)");
      };
      b.addEventListener("pointerdown", (e) => {
        b.setPointerCapture?.(e.pointerId);
        held = true;
        // The velocity of the press, for every renewal: the same jog continues, another stops.
        const v = sign * Math.abs(Number(el("jog-speed").value) || 0.05);
        const send = () => sendGoal("jog", { jog_joint: j, jog_velocity: v, jog_duration_s: JOG_RENEW_S },
          `jog ${j} ${v} m/s (held)`);
        send();
        renewal = setInterval(send, JOG_RENEW_MS);
      });
      for (const ev of ["pointerup", "pointercancel", "lostpointercapture"]) b.addEventListener(ev, release);
      b.addEventListener("contextmenu", (e) => e.preventDefault());
      jog.insertBefore(b, jog.querySelector(".speed"));
    }
  }
  el("stop").onclick = () => sendGoal("stop", {}, "stop");
  el("estop").onclick = () => estop(true);
  el("estop-release").onclick = () => estop(false);
  el("authority-request").onclick = () => sendAuthority("request");
  el("authority-release").onclick = () => sendAuthority("release");
}

// ---------------------------------------------------------------- rendering, 10 times a second
function render() {
  const conn = el("conn");
  conn.textContent = state.connected ? (state.canPublish ? "connected" : "connected, read-only") : "disconnected";
  conn.className = `badge ${state.connected ? (state.canPublish ? "ok" : "warn") : "bad"}`;
  const faults = [];
  for (const [id, j] of state.joints) {
    const panel = document.getElementById(`j${id}`);
    if (!panel) continue;
    const set = (field, msg, value, text, cls = "") => {
      const d = panel.querySelector(`[data-field=${field}]`);
      if (!msg) return;
      d.textContent = text;
      d.dataset.tick = String(msg.header.tick);
      d.dataset.value = String(value);
      d.className = cls;
    };
    set("position", j.state, j.state?.position, fmtMm(j.state?.position));
    set("reference", j.reference, j.reference?.position, fmtMm(j.reference?.position));
    set("setpoint", j.setpoint, j.setpoint?.position, fmtMm(j.setpoint?.position));
    set("error", j.status, j.status?.tracking_error, fmtMm(j.status?.tracking_error));
    set("mode", j.status, j.status?.mode, enumName("ControllerMode", j.status?.mode));
    const sat = Boolean(j.status?.saturated);
    set("valve", j.valve, j.valve?.spool_command,
      j.valve ? `${j.valve.hold ? "hold " : ""}${(j.valve.spool_command * 100).toFixed(1)} %${sat ? " SAT" : ""}` : "",
      sat ? "sat" : "");
    const flags = j.state ? flagNames(j.state.status_flags) : [];
    panel.querySelector(".flags").textContent = flags.join(" ");
    // Facts of a healthy arm (an end stop, a centred or saturated valve) are shown, not faults.
    const facts = ["valve_held", "at_lower_stop", "at_upper_stop", "spool_saturated"];
    for (const f of flags) if (!facts.includes(f)) faults.push(`joint ${id}: ${f}`);
    if (j.status && enumName("ControllerMode", j.status.mode) === "fault")
      faults.push(`joint ${id} controller: ${j.status.message}`);
  }
  faults.push(...renderHeartbeats(el("services"), state.heartbeats, enumName));
  const list = el("faults");
  list.replaceChildren(...(faults.length ? faults : ["none"]).map((f) => {
    const li = document.createElement("li");
    li.textContent = f;
    if (!faults.length) li.className = "none";
    return li;
  }));
  const t = state.tool;
  if (t) {
    const tool = el("tool");
    const [x, y, z] = t.position, [dx, dy, dz] = t.direction;
    tool.textContent = `x ${x.toFixed(3)}  y ${y.toFixed(3)}  z ${z.toFixed(3)} m   feed ` +
      `${dx.toFixed(3)} ${dy.toFixed(3)} ${dz.toFixed(3)}`;
    tool.dataset.tick = String(t.header.tick);
    tool.dataset.value = JSON.stringify([...t.position, ...t.direction]);
  }
  renderAuthority();
  renderPlan();
  const e = state.estop;
  const es = el("estop-state");
  es.textContent = e ? (e.engaged ? `E-STOP ENGAGED (${e.source})` : "e-stop released") : "e-stop: not heard";
  es.className = `badge ${e?.engaged ? "bad" : e ? "ok" : ""}`;
  es.dataset.engaged = e ? String(e.engaged) : "";
  renderGoal();
}

function renderAuthority() {
  const a = state.authority;
  const box = el("authority");
  if (!a) return;
  const mine = a.holder === station;
  box.textContent = a.holder ? `in command: ${a.holder}${mine ? " (this HMI)" : ""}` : "nobody in command";
  box.className = `badge ${mine ? "ok" : a.holder ? "warn" : ""}`;
  box.dataset.holder = a.holder;
  const decision = enumName("AuthorityDecision", a.decision);
  if (a.decision_station === station && a.reason) box.title = `${decision}: ${a.reason}`;
  box.dataset.decision = a.decision_station === station ? decision : "";
  box.dataset.reason = a.decision_station === station ? a.reason : "";
  el("authority-request").disabled = mine;
  el("authority-release").disabled = !mine;
}

function renderGoal() {
  const id = state.lastGoalId;
  if (!id) return;
  const g = state.goals.get(id);
  const box = el("goal-status");
  box.dataset.goalId = id;
  if (!g.status) {
    box.textContent = `${g.label}: sent (goal ${id})`;
    box.dataset.state = "sent";
    box.className = "";
    return;
  }
  const s = enumName("GoalState", g.status.state);
  box.dataset.state = s;
  box.dataset.tick = String(g.status.header.tick);
  box.dataset.reason = g.status.reason;
  box.className = s === "rejected" ? "rejected" : "accepted";
  box.textContent = `${g.label}: ${s.toUpperCase()}${g.status.reason ? ` — ${g.status.reason}` : ""}` +
    (s === "accepted" ? ` (${g.status.planned_duration_s.toFixed(1)} s)` : "");
}

async function main() {
  const [config] = await Promise.all([(await fetch("config.json")).json(), loadNames()]);
  state.config = config;
  config.arms ??= [];
  const asked = params.get("arm");
  if (asked && !config.arms.includes(asked))
    throw new Error(`?arm=${asked}: this bridge serves the booms ${config.arms.join(", ") || "(one, unnamed)"}`);
  arm = asked || (config.arms[0] ?? "");
  if (arm) document.title = `bolter HMI: ${arm} boom`;
  buildBooms(config.arms);
  buildControls(config);
  buildPlans(config.plans ?? []);
  connect();
  setInterval(render, 100);
}
main().catch((e) => { document.body.textContent = `bolter HMI failed to start: ${e}`; });

// For tests and the browser console: what the page knows.
window.bolterHmi = { state, station, arm: () => arm, plan };
