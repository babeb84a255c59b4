// Clients that misbehave while swarm view serves a lockstep run: garbage and invalid requests
// (each answered with an error status, the connection still usable), binary messages, no
// subprotocol, handshakes and frames cut off mid-message, an oversized frame, and a client that
// subscribes to everything and never reads. None of it disturbs the view (a good client still
// gets every update to the run's last tick, poses equal to log.csv) or the run (its log.csv is
// byte for byte `swarm sim`'s). DDS domain 179.
import assert from "node:assert/strict";
import fs from "node:fs";
import net from "node:net";
import path from "node:path";
import { test } from "node:test";

import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

import { binDir, kPatienceMs, lockstepRun, readLogCsv, run, shortScenario, startView, testDir, waitFor } from "../lib/swarm.mjs";

const { FoxgloveClient } = wsProtocol;
const kDomain = 179;
const kProtocol = FoxgloveClient.SUPPORTED_SUBPROTOCOL;

/** A raw ws connection that records the server's text messages. */
async function rawClient(port, protocols = [kProtocol]) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}`, protocols);
  const texts = [];
  const binaries = [];
  ws.on("message", (data, isBinary) => (isBinary ? binaries : texts).push(isBinary ? data : JSON.parse(data.toString())));
  await new Promise((resolve, reject) => { ws.once("open", resolve); ws.once("error", reject); });
  return { ws, texts, binaries };
}

/** Opens a TCP connection, writes `bytes`, then drops it at once (mid-message). */
function cutOff(port, bytes) {
  return new Promise((resolve) => {
    const s = net.connect(port, "127.0.0.1", () => { s.write(bytes); setTimeout(() => { s.destroy(); resolve(); }, 50); });
    s.on("error", () => resolve());
  });
}

const kUpgrade = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n" +
  "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
  `Sec-WebSocket-Protocol: ${kProtocol}\r\n\r\n`;

test("misbehaving clients disturb neither the view nor the run", async (t) => {
  const dir = testDir("view_bad");
  const scenario = shortScenario("experiment4", 6, dir);
  const view = await startView(kDomain, scenario);
  const good = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${view.port}`, [kProtocol]) });
  t.after(() => { good.close(); view.stop(); });
  const topicOf = new Map();
  const robots = [];
  let finished = false;
  good.on("advertise", (channels) => {
    for (const c of channels) if (["/swarm/robots", "/swarm/run"].includes(c.topic)) topicOf.set(good.subscribe(c.id), c.topic);
  });
  good.on("message", (m) => {
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    if (topicOf.get(m.subscriptionId) === "/swarm/robots") robots.push(msg);
    else if (msg.state === "finished") finished = true;
  });

  // Garbage and invalid requests: one error status each, and the connection stays usable.
  const bad = await rawClient(view.port);
  await waitFor(() => bad.texts.some((m) => m.op === "advertise"), kPatienceMs, "advertise");
  const advertised = bad.texts.find((m) => m.op === "advertise").channels;
  const garbage = ["not json", "{}", '{"op":"launch"}', '{"op":"subscribe"}',
    '{"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]}',
    '{"op":"unsubscribe","subscriptionIds":[42]}', '{"op":"advertise","channels":[]}'];
  for (const g of garbage) bad.ws.send(g);
  bad.ws.send(Buffer.from([0x01, 0xff, 0x00, 0x13]));  // binary: no client publishing
  await waitFor(() => bad.texts.filter((m) => m.op === "status").length === garbage.length + 1, kPatienceMs,
    "an error status per bad message");
  for (const s of bad.texts.filter((m) => m.op === "status")) assert.equal(s.level, 2, s.message);
  const frame = advertised.find((c) => c.topic === "/swarm/frame");
  bad.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 5, channelId: frame.id }] }));
  bad.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 5, channelId: frame.id }] }));  // again

  // No subprotocol: refused.
  await assert.rejects(rawClient(view.port, []));
  // Cut off mid-handshake, mid-frame header, mid-payload; an oversized frame.
  await cutOff(view.port, kUpgrade.slice(0, 40));
  await cutOff(view.port, kUpgrade + "\x81\xfe");
  await cutOff(view.port, Buffer.concat([Buffer.from(kUpgrade), Buffer.from([0x81, 0x8a, 1, 2, 3, 4, 0x7a, 0x20])]));
  await cutOff(view.port, Buffer.concat([Buffer.from(kUpgrade),
    Buffer.from([0x81, 0xff, 0, 0, 0, 0, 0x7f, 0xff, 0xff, 0xff, 1, 2, 3, 4])]));  // 2 GiB claimed
  // Subscribes to everything, then never reads again.
  const deaf = await rawClient(view.port);
  await waitFor(() => deaf.texts.some((m) => m.op === "advertise"), kPatienceMs, "advertise (deaf client)");
  deaf.ws.send(JSON.stringify({ op: "subscribe",
    subscriptions: advertised.map((c, i) => ({ id: i + 1, channelId: c.id })) }));
  await new Promise((r) => setTimeout(r, 200));
  deaf.ws._socket.pause();

  const r = await lockstepRun(scenario, kDomain, dir);
  assert.equal(r.code, 0, r.output);
  const lastTick = Math.max(...readLogCsv(path.join(r.out, "log.csv")).byTick.keys());
  // The end of the run and its last frame travel on different topics: wait for both.
  await waitFor(() => finished && robots.length && robots[robots.length - 1].tick === lastTick, kPatienceMs,
    () => `the good client to see the run finish at tick ${lastTick} (finished: ${finished}, ` +
      `last tick seen: ${robots.length ? robots[robots.length - 1].tick : "none"})`);
  assert.ok(bad.binaries.length > 0, "the bad client's valid subscription works");
  assert.equal(view.child.exitCode, null, "the view still runs");

  // The good client: a stream of updates (how many depends on how fast the run went against
  // the view's 30 Hz, so only more than one tick), ticks never going back (the end of the run
  // sends the last frame again), each a tick of the log with its poses, up to the last tick.
  const log = readLogCsv(path.join(r.out, "log.csv"));
  assert.ok(new Set(robots.map((m) => m.tick)).size >= 2, `robots updates: ${robots.length}`);
  for (let i = 1; i < robots.length; ++i) {
    assert.ok(robots[i].tick >= robots[i - 1].tick, `update ${i}: tick ${robots[i].tick} after ${robots[i - 1].tick}`);
  }
  for (const m of robots) {
    const row = log.byTick.get(m.tick);
    assert.ok(row, `tick ${m.tick}`);
    for (const rb of m.robots) assert.equal(rb.x_m, row[`x_${rb.id}`]);
  }
  assert.equal(robots[robots.length - 1].tick, Math.max(...log.byTick.keys()));

  // The run: exactly the reference runner's log.
  const sim = await run(path.join(binDir, "swarm"), ["sim", scenario, "--out", path.join(dir, "sim"), "--quiet"]);
  assert.equal(sim.code, 0, sim.output);
  assert.equal(fs.readFileSync(path.join(r.out, "log.csv"), "utf8"),
    fs.readFileSync(path.join(dir, "sim", "log.csv"), "utf8"));

  bad.ws.terminate();
  deaf.ws.terminate();
  good.close();
  view.stop();
  const ended = await view.done;
  assert.equal(ended.code, 0, view.output());
  const summary = /(\d+) frames sent, (\d+) dropped for slow clients, (\d+) bad client messages/.exec(view.output());
  assert.ok(summary, view.output());
  assert.ok(Number(summary[3]) >= garbage.length + 2, `bad messages counted: ${summary[3]}`);
  fs.rmSync(dir, { recursive: true, force: true });
});
