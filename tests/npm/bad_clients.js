// SPDX-License-Identifier: Apache-2.0
// Clients that misbehave, each on its own connection, against a running
// bridge: one without the subprotocol (must be refused), one that sends
// garbage, one that subscribes to nothing, one to a channel that does not
// exist, one binary junk, one that keeps sending garbage (must be closed).
// Each must get the server's status error (or refusal); prints one line per
// case and exits 1 if any case went otherwise.
//   node bad_clients.js ws://127.0.0.1:8765
"use strict";
const WebSocket = require("ws");
const url = process.argv[2];
const SUB = "foxglove.websocket.v1";
let failed = 0;

function report(name, ok, detail) {
  console.log(`${ok ? "ok  " : "FAIL"} bad client ${name}: ${detail}`);
  if (!ok) failed = 1;
}

// Opens, waits for serverInfo + advertise, sends `send` (a list), then
// resolves with the status messages seen and whether the server closed: once
// `wantStatuses` status messages came or the server closed, or after waitMs
// (generous: under user-mode Linux on a loaded host the advertise of every
// channel can take seconds).
function session(protocols, send, wantStatuses = 1, waitMs = 20000) {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, protocols);
    const seen = {statuses: [], closed: null, opened: false, error: null, texts: 0};
    ws.on("open", () => { seen.opened = true; });
    const done = () => { try { ws.terminate(); } catch (_) { /* gone */ } resolve(seen); };
    ws.on("message", (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      ++seen.texts;
      if (m.op === "status") seen.statuses.push(m);
      if (m.op === "advertise") for (const s of send) ws.send(s);
      if (seen.statuses.length >= wantStatuses) setTimeout(done, 200);
    });
    ws.on("error", (e) => { seen.error = e.message; });
    ws.on("close", (code) => { seen.closed = code; done(); });
    setTimeout(done, waitMs);
  });
}

async function main() {
  let s = await session([], []);
  report("no subprotocol", !s.opened, s.error ? `refused (${s.error})` : "was accepted");
  s = await session([SUB], ["this is not json {"]);
  report("garbage text", s.statuses.some((m) => m.level === 2), JSON.stringify(s.statuses[0]));
  s = await session([SUB], [JSON.stringify({op: "subscribe", subscriptions: []})]);
  report("subscribes to nothing", s.statuses.some((m) => /nothing/.test(m.message)),
         JSON.stringify(s.statuses[0]));
  s = await session([SUB], [JSON.stringify({op: "subscribe", subscriptions: [{id: 1, channelId: 99999}]})]);
  report("unknown channel", s.statuses.some((m) => /no channel 99999/.test(m.message)),
         JSON.stringify(s.statuses[0]));
  s = await session([SUB], [Buffer.from([0xff, 0x00, 0x13])]);
  report("binary junk", s.statuses.some((m) => /binary/.test(m.message)), JSON.stringify(s.statuses[0]));
  s = await session([SUB], Array.from({length: 20}, (_, i) => `junk ${i}`), 20);
  // The server closes it after 16 errors; the status errors it sent before
  // may be lost to the TCP reset of a close with the client's junk unread.
  report("keeps sending garbage", s.closed !== null,
         `${s.statuses.length} status errors seen, closed with ${s.closed}`);
  process.exit(failed);
}
main();
