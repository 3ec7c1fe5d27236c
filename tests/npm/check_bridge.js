// SPDX-License-Identifier: Apache-2.0
// What bridge_client.js received from a live bridge against the bus's own
// record (candump -l of the same bus, and `mrm-trace decode` of that log):
//   node check_bridge.js CLIENT.json CANDUMP.log DECODE.txt
// - every advertised channel was subscribed and no message failed its schema;
// - /can/frames: one message per candump frame, in order, same iface, id and
//   data, the same kernel receive time (within 1 ms; the two sockets are
//   stamped apart);
// - every decoded channel equals mrm-trace decode, frame by frame;
// - the rates: per joint, SENSOR and COMMAND messages per SYNC as on the bus;
// - /joint<N>/shadow (the bridge's --situation): every message in step with
//   the joint (its firmware re-run gives the joint's own COMMAND);
// - the last /bridge/status: drops 0 (printed), frames equal to the log's.
// Exit 1 at the first failure.
"use strict";
const fs = require("fs");
const {checkTopics, candumpFrames} = require("./decode_text");

function fail(msg) {
  console.error(`check_bridge: FAIL: ${msg}`);
  process.exit(1);
}

const [clientPath, logPath, decodePath] = process.argv.slice(2);
if (!decodePath) fail("usage: node check_bridge.js CLIENT.json CANDUMP.log DECODE.txt");
const got = JSON.parse(fs.readFileSync(clientPath, "utf8"));
if (!got.serverInfo) fail("no serverInfo");
if (!got.serverInfo.capabilities.includes("time") || got.times === 0) fail("no server time");
if (got.schemaFailures.length) fail(`schema failures: ${got.schemaFailures.slice(0, 3).join("; ")}`);
if (got.errors.length) fail(`client errors: ${got.errors.join("; ")}`);
for (const ch of got.advertised) if (!(ch.topic in got.topics)) fail(`${ch.topic} not subscribed`);

const frames = candumpFrames(fs.readFileSync(logPath, "utf8"));
const raw = got.topics["/can/frames"] ?? [];
if (raw.length !== frames.length) {
  fail(`/can/frames: ${raw.length} messages, candump logged ${frames.length} frames`);
}
let maxDt = 0n;
frames.forEach((f, i) => {
  const [ts, r] = raw[i];
  if (r.iface !== f.iface || r.id !== f.id || r.data !== f.data) {
    fail(`/can/frames message ${i}: ${JSON.stringify(r)}, candump: ${f.line}`);
  }
  const dt = BigInt(ts) > f.ns ? BigInt(ts) - f.ns : f.ns - BigInt(ts);
  if (dt > maxDt) maxDt = dt;
});
if (maxDt > 1000000n) fail(`a frame's time differs from candump's by ${maxDt} ns`);

const decoded = new Map();
for (const [topic, list] of Object.entries(got.topics)) {
  if (/^\/joint\d+\/shadow$/.test(topic)) continue;
  if (topic !== "/can/frames" && topic !== "/bridge/status") decoded.set(topic, list.map((x) => x[1]));
}
let shadow = 0, inStep = 0;
for (const [topic, list] of Object.entries(got.topics)) {
  if (!/^\/joint\d+\/shadow$/.test(topic)) continue;
  shadow += list.length;
  inStep += list.filter((x) => x[1].in_step).length;
}
if (shadow === 0 || inStep !== shadow) fail(`shadow: ${inStep} of ${shadow} messages in step`);
let counts;
try {
  counts = checkTopics(decoded, fs.readFileSync(decodePath, "utf8"));
} catch (e) {
  fail(e.message);
}

const syncs = (got.topics["/sync"] ?? []).length;
if (syncs === 0) fail("no SYNC");
const rates = [];
for (const ch of got.advertised) {
  const m = /^\/joint(\d+)\/(sensor|command)$/.exec(ch.topic);
  if (!m) continue;
  const n = got.topics[ch.topic].length;
  rates.push(`${ch.topic} ${(n / syncs).toFixed(4)}`);
  if (Math.abs(n - syncs) > 1) fail(`${ch.topic}: ${n} messages for ${syncs} SYNC`);
}

const st = got.lastBridgeStatus;
if (!st) fail("no /bridge/status");
console.log(`check_bridge: bridge drop counter ${st.drops} (queue ${st.queue_drops}, kernel ` +
            `${st.kernel_drops}, clients ${st.client_drops}); refused clients ` +
            `${st.refused_clients}, client errors ${st.client_errors}`);
if (st.drops !== 0) fail(`the bridge dropped ${st.drops} messages`);
if (st.frames !== frames.length) fail(`the bridge saw ${st.frames} frames, candump ${frames.length}`);
console.log(`check_bridge: ${raw.length} frames and ${counts.decoded} decoded messages delivered, ` +
            `all valid against the advertised schemas and equal to mrm-trace decode ` +
            `(${counts.refused} refused); times within ${maxDt} ns of candump's; ` +
            `messages per SYNC: ${rates.join(", ")}; shadow: ${inStep} of ${shadow} in step`);
