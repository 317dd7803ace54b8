// Reads an MCAP file with the MCAP project's own TypeScript reader (@mcap/core), twice: as a
// stream (every record in file order, chunk CRCs validated) and through the summary section's
// indexes (what Foxglove does to seek), and decodes every message with Foxglove's OMG IDL/CDR
// deserializer from the file's own schema. Prints one JSON document for the test that compares
// it with the recording it came from. Exits non-zero on any reader error.
//
//   node mcap_dump.mjs FILE.mcap
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress } from "fzstd";

const file = process.argv[2];
if (!file) {
  console.error("usage: node mcap_dump.mjs FILE.mcap");
  process.exit(2);
}
const bytes = new Uint8Array(await readFile(file));
const decompressHandlers = { zstd: (buf) => decompress(buf) };

// Plain JSON of decoded values: bigints and typed arrays become numbers, strings and arrays.
function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  }
  return v;
}

// 1. Stream reading: records in file order.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const recordCounts = {};
const channels = new Map();
const schemas = new Map();
const streamMessages = [];
const metadata = {};
for (let r; (r = stream.nextRecord()); ) {
  recordCounts[r.type] = (recordCounts[r.type] ?? 0) + 1;
  if (r.type === "Schema") schemas.set(r.id, r);
  if (r.type === "Channel") channels.set(r.id, r);
  if (r.type === "Metadata") metadata[r.name] = Object.fromEntries(r.metadata);
  if (r.type === "Message") streamMessages.push(r);
}
if (!stream.done()) throw new Error(`${file}: the stream reader did not reach the end magic`);

// 2. Indexed reading: summary, chunk indexes, message indexes.
const indexed = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  },
  decompressHandlers,
});
const indexedCounts = {};
let indexedTotal = 0;
for await (const m of indexed.readMessages({ validateCrcs: true })) {
  const topic = indexed.channelsById.get(m.channelId).topic;
  indexedCounts[topic] = (indexedCounts[topic] ?? 0) + 1;
  ++indexedTotal;
}

// 3. Decoding every message with its channel's schema.
const readers = new Map();
function readerFor(channel) {
  if (!readers.has(channel.id)) {
    const schema = schemas.get(channel.schemaId);
    if (schema.encoding !== "omgidl") throw new Error(`schema ${schema.name}: ${schema.encoding}`);
    const text = new TextDecoder().decode(schema.data);
    readers.set(channel.id, new MessageReader(schema.name, parseIDL(text)));
  }
  return readers.get(channel.id);
}
const messages = streamMessages.map((m) => {
  const channel = channels.get(m.channelId);
  return {
    topic: channel.topic,
    writer_guid: channel.metadata.get("writer_guid"),
    log_time: m.logTime.toString(),
    publish_time: m.publishTime.toString(),
    sequence: m.sequence,
    data_hex: Buffer.from(m.data).toString("hex"),
    decoded: plain(readerFor(channel).readMessage(m.data)),
  };
});

const stats = indexed.statistics;
console.log(
  JSON.stringify({
    header: { profile: indexed.header.profile, library: indexed.header.library },
    record_counts: recordCounts,
    channels: [...indexed.channelsById.values()].map((c) => ({
      id: c.id,
      topic: c.topic,
      message_encoding: c.messageEncoding,
      schema_name: indexed.schemasById.get(c.schemaId)?.name,
      schema_encoding: indexed.schemasById.get(c.schemaId)?.encoding,
      metadata: Object.fromEntries(c.metadata),
    })),
    statistics: {
      message_count: stats.messageCount.toString(),
      chunk_count: stats.chunkCount,
      metadata_count: stats.metadataCount,
      // Per topic: a topic has one channel per writer.
      channel_message_counts: [...stats.channelMessageCounts].reduce((acc, [id, n]) => {
        const topic = indexed.channelsById.get(id).topic;
        acc[topic] = (acc[topic] ?? 0) + Number(n);
        return acc;
      }, {}),
    },
    chunk_indexes: indexed.chunkIndexes.length,
    metadata_indexes: indexed.metadataIndexes.map((m) => m.name),
    indexed_counts: indexedCounts,
    indexed_total: indexedTotal,
    metadata,
    messages,
  }),
);
