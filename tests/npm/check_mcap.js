// SPDX-License-Identifier: Apache-2.0
// Validates an MCAP file with the format's reference TypeScript reader
// (@mcap/core) and a JSON Schema validator (ajv):
//   node check_mcap.js FILE.mcap TRACE.log DECODE.txt
// - the summary's CRC (McapIndexedReader), every chunk's CRC (both readers),
//   the data section's CRC (Data End, recomputed over the file's bytes);
// - the summary's statistics equal what the stream holds, channel by channel;
// - /can/frames has one message per frame line of the trace, in order, with
//   the line's id and data; every message parses against its channel's schema;
// - every decoded channel equals `mrm-trace decode`'s output (DECODE.txt):
//   the same frames, in order, with the same values.
// Prints one summary line; exit 1 on the first failure.
"use strict";
const fs = require("fs");
const {McapIndexedReader, McapStreamReader} = require("@mcap/core");
const {crc32} = require("@foxglove/crc");
const Ajv = require("ajv");
const {expectedByTopic, compare} = require("./decode_text");

function fail(msg) {
  console.error(`check_mcap: ${msg}`);
  process.exit(1);
}

async function main() {
  const [file, tracePath, decodePath] = process.argv.slice(2);
  if (!decodePath) fail("usage: node check_mcap.js FILE.mcap TRACE.log DECODE.txt");
  const bytes = fs.readFileSync(file);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const indexed = await McapIndexedReader.Initialize({readable});  // checks the summary CRC
  if (indexed.chunkIndexes.length === 0) fail("no chunks");
  if (indexed.dataSectionCrc === undefined) fail("Data End carries no CRC");
  const dataCrc = crc32(bytes.subarray(0, Number(indexed.dataEndOffset)));
  if (dataCrc !== indexed.dataSectionCrc) {
    fail(`data section CRC ${dataCrc} != Data End's ${indexed.dataSectionCrc}`);
  }

  const ajv = new Ajv({strict: true, allErrors: false});
  const validators = new Map();
  for (const [id, ch] of indexed.channelsById) {
    const schema = indexed.schemasById.get(ch.schemaId);
    if (!schema || schema.encoding !== "jsonschema" || ch.messageEncoding !== "json") {
      fail(`channel ${ch.topic}: not a JSON channel with a JSON schema`);
    }
    validators.set(id, ajv.compile(JSON.parse(new TextDecoder().decode(schema.data))));
  }

  // The stream reader: every record in file order (chunk CRCs checked).
  const stream = new McapStreamReader({validateCrcs: true});
  stream.append(bytes);
  const counts = new Map();
  const byTopic = new Map();
  let total = 0;
  for (let rec; (rec = stream.nextRecord()) !== undefined;) {
    if (rec.type !== "Message") continue;
    const ch = indexed.channelsById.get(rec.channelId);
    if (!ch) fail(`message on channel ${rec.channelId}, which the summary lacks`);
    const msg = JSON.parse(new TextDecoder().decode(rec.data));
    const validate = validators.get(rec.channelId);
    if (!validate(msg)) {
      fail(`${ch.topic} message ${rec.sequence}: ${ajv.errorsText(validate.errors)}: ` +
           JSON.stringify(msg));
    }
    counts.set(rec.channelId, (counts.get(rec.channelId) ?? 0) + 1);
    if (!byTopic.has(ch.topic)) byTopic.set(ch.topic, []);
    byTopic.get(ch.topic).push({msg, logTime: rec.logTime});
    ++total;
  }
  if (!stream.done()) fail("the stream reader did not reach the footer");

  // Indexed reading gives the same count (chunk CRCs checked again).
  let indexedCount = 0;
  for await (const _ of indexed.readMessages()) ++indexedCount;
  if (indexedCount !== total) fail(`indexed reader: ${indexedCount} messages, stream ${total}`);
  const st = indexed.statistics;
  if (!st || Number(st.messageCount) !== total) fail(`statistics say ${st?.messageCount}, read ${total}`);
  for (const [id, n] of st.channelMessageCounts) {
    if (Number(n) !== (counts.get(id) ?? 0)) fail(`channel ${id}: statistics ${n}, read ${counts.get(id)}`);
  }

  // The raw channel against the trace's own lines.
  const lines = fs.readFileSync(tracePath, "utf8").split("\n");
  const frameLines = lines.map((l) => /^\s*\((\d+)\.(\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#(#?)([0-9A-Fa-f.]*|R\d?)/.exec(l))
                          .filter((m) => m);
  const raw = byTopic.get("/can/frames") ?? [];
  if (raw.length !== frameLines.length) {
    fail(`/can/frames: ${raw.length} messages, the trace has ${frameLines.length} frame lines`);
  }
  frameLines.forEach((m, i) => {
    const r = raw[i].msg;
    let data = m[6].replace(/\./g, "").toUpperCase();
    if (m[5] === "#") data = data.slice(1);  // the FD flags nibble
    if (data.startsWith("R")) data = "";
    const ns = BigInt(m[1]) * 1000000000n + BigInt(m[2].padEnd(9, "0"));
    if (r.iface !== m[3] || r.id !== parseInt(m[4], 16) || r.data !== data || raw[i].logTime !== ns) {
      fail(`/can/frames message ${i}: ${JSON.stringify(r)} at ${raw[i].logTime}, trace line: ${m[0]}`);
    }
  });

  // Every decoded channel against mrm-trace decode.
  const {byTopic: want, refused} = expectedByTopic(fs.readFileSync(decodePath, "utf8"));
  let decoded = 0;
  for (const [topic, list] of want) {
    const got = byTopic.get(topic) ?? [];
    if (got.length !== list.length) fail(`${topic}: ${got.length} messages, decode has ${list.length}`);
    list.forEach((fields, i) => {
      const d = compare(got[i].msg, fields);
      if (d) fail(`${topic} message ${i}: ${d}`);
    });
    decoded += list.length;
  }
  for (const topic of byTopic.keys()) {
    if (topic !== "/can/frames" && !want.has(topic)) fail(`${topic}: not in decode's output`);
  }
  if (total !== frameLines.length + decoded) {
    fail(`${total} messages != ${frameLines.length} frames + ${decoded} decoded`);
  }
  console.log(`check_mcap: ${file}: CRCs ok (summary, data, ${indexed.chunkIndexes.length} ` +
              `chunks); ${total} messages on ${indexed.channelsById.size} channels = ` +
              `${frameLines.length} frames + ${decoded} decoded (${refused} refused), all valid ` +
              `against their schemas and equal to mrm-trace decode`);
}

main().catch((e) => fail(e.stack || String(e)));
