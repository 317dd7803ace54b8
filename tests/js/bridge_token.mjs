// node bridge_token.mjs URL
//
// Connects to a bolter-bridge with a raw WebSocket client (`ws`) and prints one JSON object:
// {httpStatus} when the upgrade is refused, else {capabilities, statuses} with the statuses
// that answer a client advertisement of bolter/goal (none when the client may publish).
import WebSocket from "ws";

const url = process.argv[2];
const print = (o) => process.stdout.write(JSON.stringify(o) + "\n", () => process.exit(0));
setTimeout(() => { console.error("bridge_token: timed out"); process.exit(1); }, 10000);
const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
ws.on("unexpected-response", (_, res) => print({ httpStatus: res.statusCode }));
ws.on("error", (e) => { console.error(`bridge_token: ${e.message}`); process.exit(1); });
let capabilities = null;
const statuses = [];
ws.on("message", (data, isBinary) => {
  if (isBinary) return;
  const m = JSON.parse(String(data));
  if (m.op === "serverInfo") capabilities = m.capabilities;
  if (m.op === "status") statuses.push(m);
  if (m.op === "advertise") {
    ws.send(JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: "bolter/goal", encoding: "cdr", schemaName: "bolter::msg::OperatorGoal" }] }));
    setTimeout(() => print({ capabilities, statuses }), 500);
  }
});
