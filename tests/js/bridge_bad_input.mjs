// node bridge_bad_input.mjs URL
//
// Bad input against a running bolter-bridge, with a raw WebSocket client (`ws`) so that any
// frame can be sent. A second client (npm's @foxglove/ws-protocol FoxgloveClient) subscribes to
// bolter/joint_state first and counts the samples it receives while the first one misbehaves.
// For each case the first client sends its frame and waits for the answer: one error Status
// (level 2) whose message is printed, with the connection still open. Prints one JSON object:
// {cases: [{name, statuses, open}], afterwards: {open, subscribeOk}, watcher: {before, during,
// after, closed}}.
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: its exports through the default
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const url = process.argv[2];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const die = (why) => { console.error(`bridge_bad_input: ${why}`); process.exit(1); };
setTimeout(() => die("timed out"), 60000);

// ---- the watcher: a well-behaved client receiving joint states all along
const watcher = { count: 0, closed: false };
const fox = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
fox.on("advertise", (chs) => {
  for (const c of chs) if (c.topic === "bolter/joint_state") fox.subscribe(c.id);
});
fox.on("message", () => { watcher.count += 1; });
fox.on("close", () => { watcher.closed = true; });

// ---- the misbehaving client
const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
const inbox = [];  // parsed text frames
let channels = [];
ws.on("message", (data, isBinary) => {
  if (isBinary) return;
  const m = JSON.parse(String(data));
  if (m.op === "advertise") channels = m.channels;
  inbox.push(m);
});
await new Promise((resolve, reject) => { ws.on("open", resolve); ws.on("error", reject); });
while (channels.length === 0) await sleep(20);
const channel = (topic) => channels.find((c) => c.topic === topic).id;
const unknownChannel = Math.max(...channels.map((c) => c.id)) + 1000;

// Sends `frames`, waits until `expect` statuses came (or 2 s), returns them.
async function probe(frames, expect = 1) {
  inbox.length = 0;
  for (const [data, binary] of frames) ws.send(data, { binary });
  for (let t = 0; t < 100 && inbox.filter((m) => m.op === "status").length < expect; ++t)
    await sleep(20);
  await sleep(100);  // anything more than expected would arrive by now
  return inbox.filter((m) => m.op === "status").map(({ level, message }) => ({ level, message }));
}
const text = (o) => [typeof o === "string" ? o : JSON.stringify(o), false];

while (watcher.count === 0) await sleep(20);
await sleep(500);
const before = watcher.count;
const cases = [];
const run = async (name, frames, expect = 1) => {
  const statuses = await probe(frames, expect);
  cases.push({ name, statuses, open: ws.readyState === WebSocket.OPEN });
};
await run("malformed JSON", [text('{"op": "subscribe", "subscriptions": [')]);
await run("oversized text frame", [text(JSON.stringify({ op: "subscribe", pad: "x".repeat(100000), subscriptions: [] }))]);
await run("binary frame where text is expected", [[Buffer.from([0x07, 1, 2, 3]), true]]);
await run("unknown channel id in subscribe", [text({ op: "subscribe", subscriptions: [{ id: 1, channelId: unknownChannel }] })]);
await run("unsubscribe of an unknown subscription", [text({ op: "unsubscribe", subscriptionIds: [4242] })]);
await run("publish on a topic that is not writable", [text({ op: "advertise", channels: [{ id: 5, topic: "bolter/valve_command", encoding: "cdr", schemaName: "bolter::msg::ValveCommand" }] })]);
await run("data on a channel never advertised", [[Buffer.from([0x01, 9, 0, 0, 0, 0, 1, 0, 0]), true]]);
// A goal channel advertised, then bytes that are no OperatorGoal.
await run("a goal that is not CDR", [text({ op: "advertise", channels: [{ id: 6, topic: "bolter/goal", encoding: "cdr", schemaName: "bolter::msg::OperatorGoal" }] }), [Buffer.from([0x01, 6, 0, 0, 0, 0xde, 0xad]), true]]);
// 300 subscribes of distinct ids on one channel: the first one is accepted, every later one
// refused (the channel is subscribed already); then beyond the session's limit.
const flood = [];
for (let i = 0; i < 300; ++i)
  flood.push(text({ op: "subscribe", subscriptions: [{ id: 1000 + i, channelId: channel("bolter/heartbeat") }] }));
await run("a flood of subscribes", flood, 299);
const during = watcher.count;
await sleep(1000);
const after = watcher.count;
// The misbehaving client itself still works: a good subscribe is accepted (no status) and
// brings data.
let binaries = 0;
ws.on("message", (d, isBinary) => { if (isBinary) binaries += 1; });
const ok = await probe([text({ op: "subscribe", subscriptions: [{ id: 1, channelId: channel("bolter/joint_state") }] })], 1);
await sleep(500);
const result = { cases, afterwards: { open: ws.readyState === WebSocket.OPEN, statuses: ok, binaries },
                 watcher: { before, during, after, closed: watcher.closed } };
ws.close();
fox.close();
// stdout is a pipe: exit only once the write is done.
process.stdout.write(JSON.stringify(result) + "\n", () => process.exit(0));
