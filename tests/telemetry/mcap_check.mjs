// An independent reader of capstep's MCAP logs: @mcap/core (the format's reference TypeScript
// library) and fzstd read run.mcap, and what they find must equal what `capstep log summary
// --json` says was written. Usage: node mcap_check.mjs FILE.mcap SUMMARY.json
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { decompress } from "fzstd";
import { readFileSync } from "node:fs";

const [file, summaryFile] = process.argv.slice(2);
const bytes = new Uint8Array(readFileSync(file));
const claimed = JSON.parse(readFileSync(summaryFile, "utf8"));
const decompressHandlers = {
  zstd: (data, size) => decompress(data, new Uint8Array(Number(size))),
};
const failures = [];
const expect = (ok, what) => {
  if (!ok) failures.push(what);
};
const text = new TextDecoder("utf-8", { fatal: true });

// 1. Every record in file order, chunks decompressed and their CRCs checked by the stream reader.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
stream.append(bytes);
const recordTypes = {};
const streamCounts = new Map();
const schemas = new Map();
const channels = new Map();
let dataEnd;
for (let r; (r = stream.nextRecord()); ) {
  recordTypes[r.type] = (recordTypes[r.type] ?? 0) + 1;
  if (r.type === "Schema") {
    schemas.set(r.id, r);
    JSON.parse(text.decode(r.data));  // a JSON schema must be JSON
  } else if (r.type === "Channel") {
    channels.set(r.id, r);
  } else if (r.type === "Message") {
    streamCounts.set(r.channelId, (streamCounts.get(r.channelId) ?? 0) + 1);
    JSON.parse(text.decode(r.data));  // every message is JSON
  } else if (r.type === "DataEnd") {
    dataEnd = r;
  }
}
expect(stream.done(), "the stream reader did not reach the footer's magic");

// 2. The data section's CRC (the stream reader does not check it): bytes 0 .. the data-end record.
const indexed = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  },
  decompressHandlers,
});
const dataEndAt = Number(indexed.footer.summaryStart) - 13;
expect(bytes[dataEndAt] === 0x0f, "no data-end record right before the summary");
expect(dataEnd && dataEnd.dataSectionCrc === crc32(bytes.subarray(0, dataEndAt)),
       "the data section CRC does not match");

// 3. The indexed reader (summary, chunk indexes, message indexes) finds the same messages.
const indexedCounts = new Map();
for await (const m of indexed.readMessages()) {
  indexedCounts.set(m.channelId, (indexedCounts.get(m.channelId) ?? 0) + 1);
}
const stats = indexed.statistics;
expect(stats !== undefined, "no statistics record");

// 4. All of it equals capstep's own summary.
const total = [...streamCounts.values()].reduce((a, b) => a + b, 0);
expect(BigInt(total) === stats.messageCount, `statistics say ${stats.messageCount} messages, ` +
       `the stream holds ${total}`);
expect(total === claimed.message_count, `capstep says ${claimed.message_count} messages, ` +
       `the stream holds ${total}`);
expect(indexed.chunkIndexes.length === claimed.chunk_count &&
       recordTypes.Chunk === claimed.chunk_count, "chunk counts differ");
expect(schemas.size === claimed.schemas.length, "schema counts differ");
for (const s of claimed.schemas) {
  const r = schemas.get(s.id);
  expect(r && r.name === s.name && r.encoding === s.encoding, `schema ${s.id} ${s.name} differs`);
}
expect(channels.size === claimed.channels.length, "channel counts differ");
for (const c of claimed.channels) {
  const r = channels.get(c.id);
  const schema = r && schemas.get(r.schemaId);
  expect(r && r.topic === c.topic && r.messageEncoding === c.message_encoding &&
         schema && schema.name === c.schema, `channel ${c.id} ${c.topic} differs`);
  const n = streamCounts.get(c.id) ?? 0;
  expect(n === c.message_count, `${c.topic}: capstep says ${c.message_count}, the stream holds ${n}`);
  expect((indexedCounts.get(c.id) ?? 0) === n, `${c.topic}: the indexed reader finds ` +
         `${indexedCounts.get(c.id) ?? 0}, the stream ${n}`);
  expect(stats.channelMessageCounts.get(c.id) === BigInt(n), `${c.topic}: statistics differ`);
}

const records = Object.values(recordTypes).reduce((a, b) => a + b, 0);
if (failures.length > 0) {
  for (const f of failures) console.error(`mcap-check: ${f}`);
  process.exit(1);
}
console.log(`mcap-check: ${records} records (${JSON.stringify(recordTypes)}), ${total} messages ` +
            `on ${channels.size} channels read by @mcap/core; CRCs of ${recordTypes.Chunk} chunks, ` +
            `the data section and the summary match; counts equal capstep's summary`);
