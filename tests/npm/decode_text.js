// SPDX-License-Identifier: Apache-2.0
// Reads `mrm-trace decode` output (one line per frame, key=value) into the
// values each decoded channel must carry, per topic and in order: the
// reference the MCAP file and the live bridge are compared with. Its own
// parser of the decoder's text, so a wrong field name or scale in the JSON
// channels shows up as a difference.
"use strict";

// decode's word -> [JSON field, decimals printed (null: exact text/integer)]
const FIELDS = {
  SENSOR: {position: ["Position", 6], joint_torque: ["JointTorque", 3], cycle: ["Cycle"],
           enc_fault: ["EncoderFault"], tq_fault: ["TorqueSensorFault"], amp_wd: ["AmpWatchdog"]},
  COMMAND: {motor_torque: ["MotorTorque", 5], cycle: ["Cycle"], enable: ["TorqueEnable"]},
  STATUS_drive: {state: ["DriveState_name"], fault: ["FaultCode_name"], missed: ["MissedCycles"],
                 rejected: ["RejectedFrames"], limits: ["limits"]},
  STATUS_timing: {wake_p99: ["WakeLatencyP99"], wake_max: ["WakeLatencyMax"],
                  compute_max: ["ComputeMax"]},
  EMCY: {code: ["ErrorCode"], register: ["ErrorRegister"], fault: ["FaultCode_name"],
         cycle: ["Cycle"], detail: ["Detail"]},
  HEARTBEAT: {state: ["NmtState_name"]},
  NMT: {command: ["Command_name"], node: ["Node"]},
  SYNC: {counter: ["Counter"]},
  CONTACT: {episode: ["Episode"], peak: ["PeakTorque", 2], duration: ["Duration"],
            pulses: ["Pulses"]},
};
// CONTACT's class is printed by name, its Active flag as a bare word.
const CONTACT_CLASSES = ["none", "tap", "handshake", "beating"];

function parseLine(line) {
  // "   6 (ts) vcan0 181#...  SENSOR j1 position=0.000000 rad ..."
  const m = /^\s*\d+\s+\(\d+\.\d+\)\s+\S+\s+\S+\s+([A-Z]+)(?: j(\d+))?(.*)$/.exec(line);
  if (!m) return null;
  let type = m[1];
  const node = m[2] ? Number(m[2]) : 0;
  const rest = m[3];
  if (/<--/.test(rest) && !/<-- (alive|DBC)/.test(rest)) return {refused: true};
  if (m[1] === "UNKNOWN") return {refused: true};
  const kv = {};
  for (const [, k, v] of rest.matchAll(/(\w+)=(\S+)/g)) kv[k] = v;
  if (type === "STATUS") type += "_" + kv.page;
  const table = FIELDS[type];
  if (!table) return null;
  const fields = {};
  for (const [word, [field, decimals]] of Object.entries(table)) {
    if (!(word in kv)) continue;
    const text = kv[word];
    if (word === "limits") {
      const bits = parseInt(text, 16);
      fields.TorqueLimitActive = [bits & 1, null];
      fields.VelocityLimitActive = [(bits >> 1) & 1, null];
      fields.PositionLimitActive = [(bits >> 2) & 1, null];
    } else if (field.endsWith("_name")) {
      fields[field] = [text.replace(/^\(|\)$/g, ""), null];
    } else {
      fields[field] = [Number(text), decimals ?? null];
    }
  }
  if (type === "CONTACT" && "class" in kv) {
    fields.Class = [CONTACT_CLASSES.indexOf(kv.class), null];
    fields.Active = [/ open /.test(rest) ? 1 : 0, null];
  }
  if (type === "EMCY" && "code" in kv) {
    const name = /code=0x[0-9A-F]+ \((\w+)\)/.exec(rest);
    if (name) fields.ErrorCode_name = [name[1], null];
  }
  const kind = type.toLowerCase();
  const topic = node ? `/joint${node}/${kind}` : `/${kind}`;
  return {topic, fields};
}

// text: decode's whole output -> Map topic -> [fields, ...]
function expectedByTopic(text) {
  const out = new Map();
  let refused = 0;
  for (const line of text.split("\n")) {
    const p = parseLine(line);
    if (!p) continue;
    if (p.refused) {
      ++refused;
      continue;
    }
    if (!out.has(p.topic)) out.set(p.topic, []);
    out.get(p.topic).push(p.fields);
  }
  return {byTopic: out, refused};
}

// The first difference between a decoded JSON message and decode's fields, or null.
function compare(msg, fields) {
  for (const [field, [want, decimals]] of Object.entries(fields)) {
    const got = msg[field];
    if (decimals === null) {
      if (got !== want) return `${field}: ${JSON.stringify(got)} != decode's ${want}`;
    } else {
      const tol = 0.5 * 10 ** -decimals + 1e-12;
      if (typeof got !== "number" || Math.abs(got - want) > tol) {
        return `${field}: ${got} != decode's ${want} (printed with ${decimals} decimals)`;
      }
    }
  }
  return null;
}

// got: Map topic -> [decoded JSON message, ...] (every topic but /can/frames
// and /bridge/status); decodeText: decode's output. Throws at the first
// difference; returns {decoded, refused, counts: Map topic -> decode's frames}.
function checkTopics(got, decodeText) {
  const {byTopic: want, refused} = expectedByTopic(decodeText);
  let decoded = 0;
  for (const [topic, list] of want) {
    const msgs = got.get(topic) ?? [];
    if (msgs.length !== list.length) {
      throw new Error(`${topic}: ${msgs.length} messages, decode has ${list.length}`);
    }
    list.forEach((fields, i) => {
      const d = compare(msgs[i], fields);
      if (d) throw new Error(`${topic} message ${i}: ${d}`);
    });
    decoded += list.length;
  }
  for (const [topic, msgs] of got) {
    if (!want.has(topic) && msgs.length) throw new Error(`${topic}: not in decode's output`);
  }
  const counts = new Map([...want].map(([topic, list]) => [topic, list.length]));
  return {decoded, refused, counts};
}

// The frame lines of a candump log: [{iface, id, data (hex, upper), ns (BigInt)}].
function candumpFrames(text) {
  const re = /^\s*\((\d+)\.(\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#(#?)([0-9A-Fa-f.]*|R\d?)/;
  const out = [];
  for (const line of text.split("\n")) {
    const m = re.exec(line);
    if (!m) continue;
    let data = m[6].replace(/\./g, "").toUpperCase();
    if (m[5] === "#") data = data.slice(1);  // the FD flags nibble
    if (data.startsWith("R")) data = "";
    out.push({iface: m[3], id: parseInt(m[4], 16), data, line,
              ns: BigInt(m[1]) * 1000000000n + BigInt(m[2].padEnd(9, "0"))});
  }
  return out;
}

module.exports = {expectedByTopic, compare, checkTopics, candumpFrames};
