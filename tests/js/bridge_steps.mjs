// node bridge_steps.mjs URL
//
// A Foxglove WebSocket client (npm's @foxglove/ws-protocol over `ws`) driven line by line from
// stdin, for tests/bridge/bridge_readers_test.py: "subscribe TOPIC", "unsubscribe TOPIC",
// "close" (disconnects and exits). It prints one line per event: "advertised N" once the
// bridge's channels are known, "done COMMAND" after each command, and "message TOPIC" for the
// first sample received after each subscribe.
import readline from "node:readline";
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: its exports through the default
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const client = new FoxgloveClient({ ws: new WebSocket(process.argv[2], [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const say = (line) => process.stdout.write(line + "\n");
const channels = new Map();  // topic -> channel id
const subscriptions = new Map();  // topic -> { id, heard }
client.on("error", (e) => { console.error(`bridge_steps: ${e}`); process.exit(1); });
client.on("advertise", (chs) => {
  for (const c of chs) channels.set(c.topic, c.id);
  say(`advertised ${channels.size}`);
  readline.createInterface({ input: process.stdin }).on("line", (line) => {
    const [command, topic] = line.trim().split(/\s+/);
    if (command === "close") {
      client.close();
      say("done close");
      setTimeout(() => process.exit(0), 100);
      return;
    }
    if (!channels.has(topic)) { console.error(`bridge_steps: no channel ${topic}`); process.exit(1); }
    if (command === "subscribe") subscriptions.set(topic, { id: client.subscribe(channels.get(topic)), heard: false });
    else if (command === "unsubscribe") { client.unsubscribe(subscriptions.get(topic).id); subscriptions.delete(topic); }
    say(`done ${command} ${topic}`);
  });
});
client.on("message", ({ subscriptionId }) => {
  for (const [topic, s] of subscriptions)
    if (s.id === subscriptionId && !s.heard) { s.heard = true; say(`message ${topic}`); }
});
