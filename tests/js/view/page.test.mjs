// swarm view's own page in headless Chromium (Debian's /usr/bin/chromium driven by
// playwright-core, a fresh profile): during a lockstep run the robots move, the strip charts
// fill and the final poses are the log's; with N = 256 robots (a synthetic log replayed by
// swarm-mocap) the page still draws every robot and reaches the last tick. Screenshots go to
// the test's working directory. DDS domains 180, 181.
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { launchChromium } from "../lib/chromium.mjs";
import { binDir, lockstepRun, readLogCsv, shortScenario, start, startView, testDir, waitFor } from "../lib/swarm.mjs";

/** Chromium with a fresh profile in `dir`, and a page on `url` whose errors are collected. */
async function openPage(t, dir, url) {
  const { context, page } = await launchChromium(path.join(dir, "chromium-profile"));
  t.after(() => context.close());
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  await page.goto(url);
  await page.waitForFunction(() => window.__swarmView && window.__swarmView.connected && window.__swarmView.scenario);
  return { page, errors, context };
}

const snapshot = (page) => page.evaluate(() => {
  const v = window.__swarmView;
  return { tick: v.tick, robots: v.robots, chartPoints: v.chartPoints, rendered: v.rendered,
    runState: v.runState, edges: v.edges, drawMs: v.drawMs };
});

test("the page follows a lockstep run: robots move, charts update, final poses are the log's", async (t) => {
  const dir = testDir("view_page");
  const scenario = shortScenario("experiment2", 30, dir);
  const view = await startView(180, scenario);
  t.after(() => view.stop());
  const { page, errors, context } = await openPage(t, dir, `http://127.0.0.1:${view.port}/`);

  const runDone = lockstepRun(scenario, 180, dir);
  const samples = [];
  let finished = false;
  runDone.then(() => (finished = true));
  while (!finished) {
    samples.push(await snapshot(page));
    await new Promise((r) => setTimeout(r, 25));
  }
  const r = await runDone;
  assert.equal(r.code, 0, r.output);
  await page.waitForFunction(() => window.__swarmView.runState === "finished", null, { timeout: 30000 });
  const last = await snapshot(page);
  samples.push(last);
  await page.screenshot({ path: path.join(process.cwd(), "view_page_experiment2.png") });

  const ticks = new Set(samples.map((s) => s.tick).filter((k) => k !== null));
  assert.ok(ticks.size >= 3, `distinct ticks drawn: ${ticks.size}`);
  const firstWithRobots = samples.find((s) => s.robots.length === 4);
  assert.ok(firstWithRobots, "the robots were drawn");
  const moved = last.robots.some((rb, k) => Math.hypot(rb.x - firstWithRobots.robots[k].x,
    rb.y - firstWithRobots.robots[k].y) > 0.01);
  assert.ok(moved, "robots moved");
  assert.ok(last.chartPoints > firstWithRobots.chartPoints, "the strip charts got new points");
  assert.ok(last.rendered > firstWithRobots.rendered, "the arena was redrawn");
  const row = readLogCsv(path.join(r.out, "log.csv")).byTick.get(last.tick);
  assert.ok(row, `tick ${last.tick} in log.csv`);
  for (const rb of last.robots) {
    assert.equal(rb.x, row[`x_${rb.id}`]);
    assert.equal(rb.y, row[`y_${rb.id}`]);
  }
  assert.deepEqual(errors, [], "no errors in the page");
  console.log(`drew ${last.rendered} frames over ${ticks.size} sampled ticks; draw time mean ` +
    `${last.drawMs.mean.toFixed(2)} ms, max ${last.drawMs.max.toFixed(2)} ms`);
  await context.close();
  fs.rmSync(dir, { recursive: true, force: true });
});

/** A 16 x 16 grid of single integrators (0.9 m apart) and a log of it turning slowly. */
function grid256(dir, rows) {
  const ids = [...Array(256).keys()].map((k) => k + 1);
  const pos = (k, tick) => {
    const a = 0.002 * tick, x0 = (k % 16) * 0.9 - 6.75, y0 = Math.floor(k / 16) * 0.9 - 6.75;
    return [x0 * Math.cos(a) - y0 * Math.sin(a), x0 * Math.sin(a) + y0 * Math.cos(a), a];
  };
  const scenario = ["name: grid256", "model: single_integrator", "controller: bounded",
    "parameters: {kc: 1.0, kf: 1.0, ka: 0.1, alpha: 0.0, alpha_bar: 1.0, rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}",
    "rate: 100", "duration: 10", "robots:",
    ...ids.map((id, k) => `  - {id: ${id}, start: [${pos(k, 0).join(", ")}]}`)].join("\n") + "\n";
  const header = ["t", "tick", ...ids.flatMap((id) => ["x", "y", "theta", "v", "omega"].map((f) => `${f}_${id}`)),
    "det_m", "log_det_m", "lambda2", "beta", "min_pair_distance"].join(",");
  const lines = [header];
  for (let tick = 0; tick < rows; tick++) {
    const cells = [tick / 100, tick];
    for (let k = 0; k < 256; k++) cells.push(...pos(k, tick), 0, 0);
    lines.push([...cells, 1, 0, 1, 0, 0.9].join(","));
  }
  fs.writeFileSync(path.join(dir, "grid256.yaml"), scenario);
  fs.writeFileSync(path.join(dir, "grid256.csv"), lines.join("\n") + "\n");
  return { scenario: path.join(dir, "grid256.yaml"), log: path.join(dir, "grid256.csv") };
}

test("the page keeps up with N = 256", async (t) => {
  const dir = testDir("view_page_256");
  const { scenario, log } = grid256(dir, 400);
  const view = await startView(181, scenario);
  t.after(() => view.stop());
  const { page, errors, context } = await openPage(t, dir, `http://127.0.0.1:${view.port}/`);
  const replay = start(path.join(binDir, "swarm-mocap"),
    ["--replay", log, "--scenario", scenario, "--domain", "181"], { timeoutMs: 60000 });
  t.after(() => replay.stop());
  const ended = await replay.done;
  assert.equal(ended.code, 0, ended.output());
  // Bounds only (a loaded 2-core machine draws 256 robots slowly); the test asserts what is drawn.
  await page.waitForFunction(() => window.__swarmView.runState === "finished", null, { timeout: 90000 });
  await waitFor(async () => (await snapshot(page)).tick === 399, 90000, "the page to show the last tick");
  const last = await snapshot(page);
  await page.screenshot({ path: path.join(process.cwd(), "view_page_256.png") });
  assert.equal(last.robots.length, 256);
  assert.ok(last.edges > 256, `edges drawn: ${last.edges}`);
  assert.ok(last.rendered > 1);
  assert.deepEqual(errors, []);
  console.log(`N = 256: drew ${last.rendered} frames; draw time mean ${last.drawMs.mean.toFixed(2)} ms, ` +
    `max ${last.drawMs.max.toFixed(2)} ms`);
  await context.close();
  fs.rmSync(dir, { recursive: true, force: true });
});
