// swarm view against the reference client @foxglove/ws-protocol during a lockstep run: it lists
// the channels with JSON Schemas, every message decodes and validates against its channel's
// schema, the Foxglove ones also against Foxglove's published schemas (@foxglove/schemas), and
// the poses, ticks and metrics match the run's log.csv. DDS domain 178.
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import foxgloveSchemas from "@foxglove/schemas/jsonschema.js";
import wsProtocol from "@foxglove/ws-protocol";
import Ajv from "ajv";
import WebSocket from "ws";

import { jsonNumber, kPatienceMs, lockstepRun, readLogCsv, shortScenario, startView, testDir, waitFor } from "../lib/swarm.mjs";

const { FoxgloveClient } = wsProtocol;
const kDomain = 178;
const kChannels = {
  "/swarm/scene": "foxglove.SceneUpdate",
  "/swarm/poses": "foxglove.PosesInFrame",
  "/swarm/metrics": "swarm.view.Metrics",
  "/swarm/robots": "swarm.view.Robots",
  "/swarm/run": "swarm.view.Run",
  "/swarm/scenario": "swarm.view.Scenario",
  "/swarm/frame": "swarm.view.Frame",
};

/** Every property path of `ours` exists in `published` with the same type (if it has one). */
function checkCompatible(ours, published, where) {
  if (ours.type && published.type) assert.deepEqual(ours.type, published.type, where);
  if (ours.type === "array") checkCompatible(ours.items, published.items, `${where}[]`);
  for (const [key, sub] of Object.entries(ours.properties ?? {})) {
    assert.ok(published.properties && key in published.properties, `${where}.${key} is a published field`);
    checkCompatible(sub, published.properties[key], `${where}.${key}`);
  }
}

test("Foxglove WebSocket client: channels, schemas, messages and poses of a lockstep run", async (t) => {
  const dir = testDir("view_ws");
  const scenario = shortScenario("experiment2", 8, dir);
  const view = await startView(kDomain, scenario);
  const client = new FoxgloveClient({
    ws: new WebSocket(`ws://127.0.0.1:${view.port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  t.after(() => { client.close(); view.stop(); });
  let serverInfo = null;
  const channels = new Map();  // topic -> channel
  const topicOf = new Map();   // subscription id -> topic
  const received = [];         // {topic, logTime, message} in arrival order
  client.on("serverInfo", (info) => (serverInfo = info));
  client.on("advertise", (list) => {
    for (const c of list) {
      channels.set(c.topic, c);
      topicOf.set(client.subscribe(c.id), c.topic);
    }
  });
  client.on("message", (m) => {
    received.push({ topic: topicOf.get(m.subscriptionId), logTime: m.timestamp,
      message: JSON.parse(new TextDecoder().decode(m.data)) });
  });
  const statuses = [];
  client.on("status", (s) => statuses.push(s));
  await waitFor(() => channels.size === Object.keys(kChannels).length && received.some((r) => r.topic === "/swarm/scenario"),
    kPatienceMs, "advertise and the latched scenario");

  assert.equal(serverInfo.name, "swarm-view");
  assert.equal(serverInfo.metadata.scenario, "experiment2");
  const ajv = new Ajv({ allErrors: true, strict: false });
  const validate = new Map();
  for (const [topic, schemaName] of Object.entries(kChannels)) {
    const c = channels.get(topic);
    assert.ok(c, `channel ${topic}`);
    assert.equal(c.encoding, "json");
    assert.equal(c.schemaEncoding, "jsonschema");
    assert.equal(c.schemaName, schemaName);
    const schema = JSON.parse(c.schema);
    assert.equal(schema.type, "object");
    validate.set(topic, ajv.compile(schema));
  }
  checkCompatible(JSON.parse(channels.get("/swarm/scene").schema), foxgloveSchemas.SceneUpdate, "SceneUpdate");
  checkCompatible(JSON.parse(channels.get("/swarm/poses").schema), foxgloveSchemas.PosesInFrame, "PosesInFrame");
  const published = new Map([["/swarm/scene", ajv.compile(foxgloveSchemas.SceneUpdate)],
    ["/swarm/poses", ajv.compile(foxgloveSchemas.PosesInFrame)]]);

  const run = await lockstepRun(scenario, kDomain, dir);
  assert.equal(run.code, 0, run.output);
  const lastLogTick = Math.max(...readLogCsv(path.join(run.out, "log.csv")).byTick.keys());
  // The end of the run and its last frame travel on different topics: wait for both.
  await waitFor(() => received.some((r) => r.topic === "/swarm/run" && r.message.state === "finished") &&
    received.some((r) => r.topic === "/swarm/robots" && r.message.tick === lastLogTick),
  kPatienceMs, "the run's end and its last tick");
  client.close();
  view.stop();
  const ended = await view.done;
  assert.equal(ended.code, 0, view.output());
  assert.deepEqual(statuses, [], "no error status for a well-behaved client");

  // Every message validates against its channel's schema (and Foxglove's, where published).
  const count = {};
  for (const r of received) {
    count[r.topic] = (count[r.topic] ?? 0) + 1;
    assert.ok(validate.get(r.topic)(r.message), `${r.topic}: ${JSON.stringify(validate.get(r.topic).errors)}`);
    const p = published.get(r.topic);
    if (p) assert.ok(p(r.message), `${r.topic} vs @foxglove/schemas: ${JSON.stringify(p.errors)}`);
  }
  for (const topic of Object.keys(kChannels)) assert.ok(count[topic] >= 1, `messages on ${topic}`);
  assert.equal(count["/swarm/scenario"], 1, "the scenario once, latched");
  // How many updates depends on how fast the run went against the view's 30 Hz (9 were seen on
  // a quiet machine): only a stream, more than one tick, not a count.
  const robotTicks = new Set(received.filter((r) => r.topic === "/swarm/robots").map((r) => r.message.tick));
  assert.ok(robotTicks.size >= 2, `robots updates during the run: ${count["/swarm/robots"]}`);

  // Against the log: robots (ticks, poses), poses (sent just before the robots of the same
  // update), metrics (the closest pair of the same tick).
  const log = readLogCsv(path.join(run.out, "log.csv"));
  let lastTick = -1;
  let pendingPoses = null;
  for (const r of received) {
    if (r.topic === "/swarm/poses") pendingPoses = r.message;
    if (r.topic === "/swarm/metrics") {
      const row = log.byTick.get(r.message.tick);
      assert.ok(row, `metrics tick ${r.message.tick} in log.csv`);
      assert.equal(jsonNumber(r.message.min_pair_distance_m), row.min_pair_distance);
    }
    if (r.topic !== "/swarm/robots") continue;
    const { tick, robots } = r.message;
    const row = log.byTick.get(tick);
    assert.ok(row, `tick ${tick} in log.csv`);
    assert.ok(tick >= lastTick, "ticks never go back");
    lastTick = tick;
    const loggedRobots = Object.keys(row).filter((k) => k.startsWith("x_")).length;
    assert.equal(robots.length, loggedRobots, `tick ${tick}: every robot of the log`);
    robots.forEach((rb, k) => {
      assert.equal(rb.x_m, row[`x_${rb.id}`], `tick ${tick} robot ${rb.id} x`);
      assert.equal(rb.y_m, row[`y_${rb.id}`], `tick ${tick} robot ${rb.id} y`);
      assert.equal(rb.theta_rad, row[`theta_${rb.id}`], `tick ${tick} robot ${rb.id} theta`);
      assert.equal(rb.invalid, false);
      if (pendingPoses) {
        const p = pendingPoses.poses[k];
        assert.equal(p.position.x, rb.x_m);
        assert.equal(p.position.y, rb.y_m);
        const yaw = 2 * Math.atan2(p.orientation.z, p.orientation.w);
        assert.ok(Math.abs(Math.atan2(Math.sin(yaw - rb.theta_rad), Math.cos(yaw - rb.theta_rad))) < 1e-12);
      }
    });
    pendingPoses = null;
  }
  assert.equal(lastTick, Math.max(...log.byTick.keys()), "the last update is the run's last tick");
  fs.rmSync(dir, { recursive: true, force: true });
});
