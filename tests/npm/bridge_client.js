// SPDX-License-Identifier: Apache-2.0
// A Foxglove WebSocket client built on @foxglove/ws-protocol's FoxgloveClient
// (over the ws package): subscribes to every channel the server advertises,
// checks every message against its channel's JSON Schema (ajv) as it comes,
// and writes what it got to OUT (JSON): per topic the messages with their
// timestamps, the schema failures, the server's status messages, its time
// messages and the last /bridge/status. It writes on SIGUSR1 once it has
// caught up: OUT.frames then holds the number of frames on the bus (the
// caller counted them); the client first takes as many raw frames and then a
// /bridge/status that says the bus is quiet (60 s at most). SIGTERM / SIGINT
// write at once.
//   node bridge_client.js ws://127.0.0.1:8765 OUT.json
"use strict";
const fs = require("fs");
const WebSocket = require("ws");
const {FoxgloveClient} = require("@foxglove/ws-protocol");
const Ajv = require("ajv");

const [url, out] = process.argv.slice(2);
if (!out) {
  console.error("usage: node bridge_client.js URL OUT.json");
  process.exit(2);
}
const ajv = new Ajv({strict: true});
const channels = new Map();  // subscription id -> {topic, validate}
const got = {serverInfo: null, advertised: [], topics: {}, schemaFailures: [], statuses: [],
             times: 0, lastBridgeStatus: null, closed: null, errors: []};
const client = new FoxgloveClient({ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL])});
client.on("serverInfo", (info) => { got.serverInfo = info; });
client.on("advertise", (list) => {
  for (const ch of list) {
    got.advertised.push({id: ch.id, topic: ch.topic, schemaName: ch.schemaName});
    if (ch.encoding !== "json" || ch.schemaEncoding !== "jsonschema") {
      got.schemaFailures.push(`${ch.topic}: encoding ${ch.encoding} / ${ch.schemaEncoding}`);
      continue;
    }
    const validate = ajv.compile(JSON.parse(ch.schema));
    const sub = client.subscribe(ch.id);
    channels.set(sub, {topic: ch.topic, validate});
    got.topics[ch.topic] = [];
  }
  console.log(`bridge_client: subscribed to ${list.length} channels`);
});
const decoder = new TextDecoder();
client.on("message", ({subscriptionId, timestamp, data}) => {
  const ch = channels.get(subscriptionId);
  if (!ch) {
    got.errors.push(`message for unknown subscription ${subscriptionId}`);
    return;
  }
  const msg = JSON.parse(decoder.decode(data));
  if (!ch.validate(msg)) {
    got.schemaFailures.push(`${ch.topic}: ${ajv.errorsText(ch.validate.errors)}: ${JSON.stringify(msg)}`);
  }
  got.topics[ch.topic].push([timestamp.toString(), msg]);
  if (ch.topic === "/bridge/status") {
    got.lastBridgeStatus = msg;
    const raw = got.topics["/can/frames"]?.length ?? 0;
    if (expectFrames !== null && raw >= expectFrames && msg.bus_quiet) finish();
  }
});
let expectFrames = null;
process.on("SIGUSR1", () => {
  expectFrames = Number(fs.readFileSync(out + ".frames", "utf8"));
  setTimeout(finish, 60000);
});
client.on("time", () => { ++got.times; });
client.on("status", (s) => { got.statuses.push(s); });
client.on("error", (e) => { got.errors.push(String(e && e.message || e)); });
client.on("close", (e) => { got.closed = e && e.code; });

function finish() {
  fs.writeFileSync(out, JSON.stringify(got));
  const n = Object.values(got.topics).reduce((a, l) => a + l.length, 0);
  console.log(`bridge_client: ${n} messages on ${Object.keys(got.topics).length} channels, ` +
              `${got.schemaFailures.length} schema failures, ${got.times} time messages`);
  process.exit(0);
}
process.on("SIGTERM", finish);
process.on("SIGINT", finish);
