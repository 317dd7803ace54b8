// node bridge_live.mjs URL SAMPLES GOAL_ID [ARM]
//
// A Foxglove WebSocket client (npm's @foxglove/ws-protocol over `ws`) against a running
// bolter-bridge: takes the channels it advertises, subscribes to bolter/joint_state and
// bolter/goal_status, decodes SAMPLES joint states with Foxglove's OMG IDL deserializer from the
// advertised schema, then advertises bolter/goal and publishes a GOAL_NAMED_POSE "drill" with
// id GOAL_ID, encoded from the same schema, and waits for its goal status. With ARM, the boom's
// copies of those topics instead (bolter/ARM/joint_state, ...: a bridge with --arms). Prints one
// JSON object: {serverInfo, channels, jointStates, receiveNs, goalStatuses}; exits 1 on a
// timeout.
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: its exports through the default
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const [url, samplesArg, goalIdArg, arm] = process.argv.slice(2);
const topic = (name) => (arm ? `bolter/${arm}/${name}` : `bolter/${name}`);
const JOINT_STATE = topic("joint_state"), GOAL_STATUS = topic("goal_status"), GOAL = topic("goal");
const wanted = Number(samplesArg);
const goalId = BigInt(goalIdArg);
const out = { serverInfo: null, channels: [], jointStates: [], receiveNs: [], goalStatuses: [],
              statuses: [] };
// stdout is a pipe: process.exit() right after a large write would cut it short.
let done = false;
const emit = (code) => {
  if (done) return;
  done = true;
  process.stdout.write(JSON.stringify(out, (_, v) => (typeof v === "bigint" ? v.toString() : v)) + "\n",
                       () => process.exit(code));
};
const fail = (why) => {
  console.error(`bridge_live: ${why}`);
  emit(1);
};
const timer = setTimeout(() => fail("timed out"), 20000);

const client = new FoxgloveClient({
  ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
});
const readers = new Map();  // subscription id -> {topic, reader}
let goalChannel = null, goalWriter = null, goalSent = false, lastTick = 0n;

client.on("error", (e) => fail(`connection error: ${e}`));
client.on("serverInfo", (info) => { out.serverInfo = info; });
client.on("status", (s) => out.statuses.push(s));
client.on("advertise", (channels) => {
  out.channels.push(...channels.map(({ id, topic, encoding, schemaName, schemaEncoding }) =>
    ({ id, topic, encoding, schemaName, schemaEncoding })));
  for (const ch of channels) {
    if (ch.schemaEncoding !== "omgidl" || ch.encoding !== "cdr") fail(`channel ${ch.topic}: ${ch.encoding}/${ch.schemaEncoding}`);
    const defs = parseIDL(ch.schema);
    if (ch.topic === JOINT_STATE || ch.topic === GOAL_STATUS)
      readers.set(client.subscribe(ch.id), { topic: ch.topic, reader: new MessageReader(ch.schemaName, defs) });
    if (ch.topic === GOAL) goalWriter = new MessageWriter(ch.schemaName, defs);
  }
});

function publishGoal() {
  goalChannel = client.advertise({ topic: GOAL, encoding: "cdr", schemaName: "bolter::msg::OperatorGoal" });
  const goal = {
    header: { seq: 1n, stamp_ns: BigInt(Date.now()) * 1000000n, tick: lastTick },
    goal_id: goalId,
    kind: 1,  // GOAL_NAMED_POSE (second member of enum GoalKind)
    target: [0, 0, 0, 0, 0, 0],
    pose_name: "drill",
    jog_joint: 0, jog_velocity: 0, jog_duration_s: 0, duration_s: 0,
    source: "foxglove-test",
  };
  // The server has to have seen the advertisement first: frames on one connection are in order.
  client.sendMessage(goalChannel, goalWriter.writeMessage(goal));
  goalSent = true;
}

client.on("message", ({ subscriptionId, timestamp, data }) => {
  const sub = readers.get(subscriptionId);
  if (!sub) fail(`data for unknown subscription ${subscriptionId}`);
  const msg = sub.reader.readMessage(data);
  if (sub.topic === JOINT_STATE) {
    lastTick = BigInt(msg.header.tick);
    if (out.jointStates.length < wanted) {
      out.jointStates.push(msg);
      out.receiveNs.push(timestamp);
    }
    if (out.jointStates.length >= wanted && !goalSent) publishGoal();
  } else {
    out.goalStatuses.push(msg);
    if (goalSent && BigInt(msg.goal_id) === goalId) {
      clearTimeout(timer);
      client.close();
      emit(0);
    }
  }
});
