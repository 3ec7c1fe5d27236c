// SPDX-License-Identifier: Apache-2.0
// Validates an MCAP file with the format's reference TypeScript reader
// (@mcap/core) and a JSON Schema validator (ajv):
//   node check_mcap.js FILE.mcap TRACE.log DECODE.txt [--shadow-in-step]
//                      [--time-tolerance-ns N]
// - the summary's CRC (McapIndexedReader), every chunk's CRC (both readers),
//   the data section's CRC (Data End, recomputed over the file's bytes);
// - the summary's statistics equal what the stream holds, channel by channel;
// - /can/frames has one message per frame line of the trace, in order, with
//   the line's id and data; every message parses against its channel's schema;
// - every decoded channel equals `mrm-trace decode`'s output (DECODE.txt):
//   the same frames, in order, with the same values;
// - /joint<N>/shadow (export --situation): one message per COMMAND of the
//   joint, and with --shadow-in-step every one in step with the joint;
// - /bridge/status (a file the live bridge recorded) is only schema-checked.
// A file of the export has the trace's own times; one the bridge recorded has
// its socket's receive times, which differ from candump's by up to
// --time-tolerance-ns (default 0).
// Prints one summary line; exit 1 on the first failure.
"use strict";
const fs = require("fs");
const {McapIndexedReader, McapStreamReader} = require("@mcap/core");
const {crc32} = require("@foxglove/crc");
const Ajv = require("ajv");
const {checkTopics, candumpFrames} = require("./decode_text");

function fail(msg) {
  console.error(`check_mcap: ${msg}`);
  process.exit(1);
}

async function main() {
  const [file, tracePath, decodePath, ...flags] = process.argv.slice(2);
  if (!decodePath) fail("usage: node check_mcap.js FILE.mcap TRACE.log DECODE.txt [flags]");
  const wantInStep = flags.includes("--shadow-in-step");
  const tolAt = flags.indexOf("--time-tolerance-ns");
  const tolerance = BigInt(tolAt >= 0 ? flags[tolAt + 1] : 0);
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
  const frameLines = candumpFrames(fs.readFileSync(tracePath, "utf8"));
  const raw = byTopic.get("/can/frames") ?? [];
  if (raw.length !== frameLines.length) {
    fail(`/can/frames: ${raw.length} messages, the trace has ${frameLines.length} frame lines`);
  }
  frameLines.forEach((f, i) => {
    const r = raw[i].msg;
    const dt = raw[i].logTime > f.ns ? raw[i].logTime - f.ns : f.ns - raw[i].logTime;
    if (r.iface !== f.iface || r.id !== f.id || r.data !== f.data || dt > tolerance) {
      fail(`/can/frames message ${i}: ${JSON.stringify(r)} at ${raw[i].logTime}, trace: ${f.line}`);
    }
  });

  // Every decoded channel against mrm-trace decode.
  const decodedByTopic = new Map();
  let shadow = 0, inStep = 0;
  const status = (byTopic.get("/bridge/status") ?? []).length;
  for (const [topic, list] of byTopic) {
    if (topic === "/bridge/status") continue;
    const sh = /^\/joint(\d+)\/shadow$/.exec(topic);
    if (sh) {
      const commands = byTopic.get(`/joint${sh[1]}/command`) ?? [];
      if (list.length > commands.length) fail(`${topic}: ${list.length} messages, more than COMMANDs`);
      shadow += list.length;
      inStep += list.filter((x) => x.msg.in_step).length;
    } else if (topic !== "/can/frames") {
      decodedByTopic.set(topic, list.map((x) => x.msg));
    }
  }
  if (wantInStep && (shadow === 0 || inStep !== shadow)) {
    fail(`shadow: ${inStep} of ${shadow} messages in step with the joints`);
  }
  let decoded, refused;
  try {
    ({decoded, refused} = checkTopics(decodedByTopic, fs.readFileSync(decodePath, "utf8")));
  } catch (e) {
    fail(e.message);
  }
  if (total !== frameLines.length + decoded + shadow + status) {
    fail(`${total} messages != ${frameLines.length} frames + ${decoded} decoded + ${shadow} ` +
         `shadow + ${status} status`);
  }
  console.log(`check_mcap: ${file}: CRCs ok (summary, data, ${indexed.chunkIndexes.length} ` +
              `chunks); ${total} messages on ${indexed.channelsById.size} channels = ` +
              `${frameLines.length} frames + ${decoded} decoded (${refused} refused) + ${shadow} shadow ` +
              `(${inStep} in step), all valid ` +
              `against their schemas and equal to mrm-trace decode`);
}

main().catch((e) => fail(e.stack || String(e)));
