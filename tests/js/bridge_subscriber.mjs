// node bridge_subscriber.mjs URL SECONDS [TOPIC,...]
//
// A Foxglove WebSocket client (npm's @foxglove/ws-protocol over `ws`) that subscribes to every
// channel a bolter-bridge advertises, as a Foxglove layout showing everything would, or to the
// channels of the TOPICs given (comma-separated), and counts what it receives for SECONDS.
// Prints {messages, bytes, channels, receiving_s} (services/bridge/bench): receiving_s from the
// first message to the end.
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: its exports through the default
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [url, seconds, topics] = process.argv.slice(2);
const wanted = topics ? new Set(topics.split(",")) : null;
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
let messages = 0, bytes = 0, channels = 0, first = null;
client.on("error", (e) => { console.error(`bridge_subscriber: ${e}`); process.exit(1); });
client.on("advertise", (chs) => {
  for (const c of chs) if (!wanted || wanted.has(c.topic)) { client.subscribe(c.id); ++channels; }
});
client.on("message", ({ data }) => {
  if (first === null) first = performance.now();
  ++messages;
  bytes += data.byteLength;
});
setTimeout(() => {
  client.close();
  const receiving_s = first === null ? 0 : (performance.now() - first) / 1e3;
  process.stdout.write(JSON.stringify({ messages, bytes, channels, receiving_s }) + "\n", () => process.exit(0));
}, Number(seconds) * 1000);
