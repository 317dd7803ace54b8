// node foxglove_stand_in.mjs PORT CHANNELS RATE BYTES
//
// A Foxglove WebSocket server from npm (@foxglove/ws-protocol's FoxgloveServer over `ws`) with no
// bolter behind it: it advertises CHANNELS channels and sends each client RATE messages a second
// of BYTES bytes each, spread over the channels it subscribes to, in a burst every 10 ms that
// leaves in one write per client (as the bridge's flush does). The bridge benchmark's control
// row (services/bridge/bench): what the clients and their traffic cost the loop's machine when
// no bridge exists. Prints "READY stand-in" once it listens on 127.0.0.1:PORT.
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: its exports through the default
import { WebSocketServer } from "ws";

const { FoxgloveServer } = wsProtocol;
const [port, channelCount, rate, bytes] = process.argv.slice(2).map(Number);
const server = new FoxgloveServer({ name: "foxglove-stand-in" });
const ids = [];
for (let i = 0; i < channelCount; ++i)
  ids.push(server.addChannel({ topic: `stand_in/${i}`, encoding: "cdr", schemaName: "Blob", schema: "" }));
const subscribed = new Set();
server.on("subscribe", (id) => subscribed.add(id));
server.on("unsubscribe", (id) => subscribed.delete(id));
const sockets = new Set();
const wss = new WebSocketServer({ host: "127.0.0.1", port, handleProtocols: (p) => p.has(FoxgloveServer.SUPPORTED_SUBPROTOCOL) && FoxgloveServer.SUPPORTED_SUBPROTOCOL });
wss.on("connection", (conn, req) => {
  sockets.add(conn);
  conn.on("close", () => sockets.delete(conn));
  server.handleConnection(conn, `${req.socket.remoteAddress}:${req.socket.remotePort}`);
});
wss.on("listening", () => console.log("READY stand-in"));

const payload = new Uint8Array(bytes);
const perBurst = rate / 100;
let due = 0, next = 0;
setInterval(() => {
  const live = ids.filter((id) => subscribed.has(id));
  if (live.length === 0) return;
  due += perBurst;
  // `ws` writes each frame to the socket as sent; corked, a burst leaves in one write.
  for (const s of sockets) s._socket.cork();
  for (; due >= 1; due -= 1) server.sendMessage(live[next++ % live.length], BigInt(Date.now()) * 1000000n, payload);
  for (const s of sockets) s._socket.uncork();
}, 10);
