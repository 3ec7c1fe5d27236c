// SPDX-License-Identifier: Apache-2.0
// Every path of a Foxglove layout (tools/foxglove/arm-layout.json) names a
// channel of an exported MCAP file and a property of that channel's schema:
//   node check_layout.js LAYOUT.json FILE.mcap
// /bridge/status is the live bridge's own channel, not in a file.
"use strict";
const fs = require("fs");
const {McapIndexedReader} = require("@mcap/core");

const BRIDGE_ONLY = new Set(["/bridge/status"]);

async function main() {
  const [layoutPath, file] = process.argv.slice(2);
  const layout = JSON.parse(fs.readFileSync(layoutPath, "utf8"));
  const bytes = fs.readFileSync(file);
  const reader = await McapIndexedReader.Initialize({readable: {
    size: async () => BigInt(bytes.length),
    read: async (o, n) => bytes.subarray(Number(o), Number(o + n)),
  }});
  const props = new Map();
  for (const ch of reader.channelsById.values()) {
    const schema = JSON.parse(new TextDecoder().decode(reader.schemasById.get(ch.schemaId).data));
    props.set(ch.topic, new Set(Object.keys(schema.properties)));
  }
  const paths = [];
  const walk = (x) => {
    if (Array.isArray(x)) return x.forEach(walk);
    if (x && typeof x === "object") {
      for (const [k, v] of Object.entries(x)) {
        if ((k === "value" || k === "topicPath") && typeof v === "string") paths.push(v);
        else walk(v);
      }
    }
  };
  walk(layout.configById);
  const bad = [];
  for (const p of paths) {
    const m = /^(\/[^.]+)(?:\.(\w+))?$/.exec(p);
    if (!m) { bad.push(`${p}: not /topic or /topic.field`); continue; }
    if (BRIDGE_ONLY.has(m[1])) continue;
    if (!props.has(m[1])) bad.push(`${p}: no channel ${m[1]} in ${file}`);
    else if (m[2] && !props.get(m[1]).has(m[2])) bad.push(`${p}: ${m[1]}'s schema has no ${m[2]}`);
  }
  if (bad.length) {
    console.error(`check_layout: FAIL:\n  ${bad.join("\n  ")}`);
    process.exit(1);
  }
  console.log(`check_layout: ${paths.length} paths of ${layoutPath}, each a channel and field of ${file}`);
}
main().catch((e) => { console.error(e.stack || String(e)); process.exit(1); });
