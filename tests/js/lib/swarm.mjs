// Helpers of the JavaScript integration tests: where the programs are, running them with a
// bounded time, scenarios cut short, log.csv parsing. Paths come from ctest's environment
// (SWARM_BIN_DIR, SWARM_SOURCE_DIR).
import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

export const binDir = process.env.SWARM_BIN_DIR;
export const sourceDir = process.env.SWARM_SOURCE_DIR;
if (!binDir || !sourceDir) throw new Error("SWARM_BIN_DIR and SWARM_SOURCE_DIR must be set (ctest sets them)");

/** A fresh directory for one test. */
export function testDir(name) {
  const dir = path.join(os.tmpdir(), `swarm_js_${name}_${process.pid}`);
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  return dir;
}

/** A copy of scenarios/NAME.yaml with its duration set to `seconds`. */
export function shortScenario(name, seconds, dir) {
  const text = fs.readFileSync(path.join(sourceDir, "scenarios", `${name}.yaml`), "utf8");
  const out = path.join(dir, `${name}.yaml`);
  fs.writeFileSync(out, text.replace(/^duration:.*$/m, `duration: ${seconds}`));
  return out;
}

/**
 * A child process with its output collected; `done` resolves to {code, signal, output}. It is
 * killed (SIGTERM, then SIGKILL) after `timeoutMs`, and by stop().
 */
export function start(program, args, { timeoutMs = 120000 } = {}) {
  const child = spawn(program, args, { stdio: ["ignore", "pipe", "pipe"] });
  let output = "";
  child.stdout.on("data", (d) => (output += d));
  child.stderr.on("data", (d) => (output += d));
  const timer = setTimeout(() => stop(), timeoutMs);
  function stop() {
    if (child.exitCode !== null || child.signalCode !== null) return;
    child.kill("SIGTERM");
    setTimeout(() => {
      if (child.exitCode === null && child.signalCode === null) child.kill("SIGKILL");
    }, 3000).unref();
  }
  const done = new Promise((resolve) => {
    child.on("exit", (code, signal) => {
      clearTimeout(timer);
      resolve({ code, signal, output: () => output });
    });
  });
  return { child, done, stop, output: () => output };
}

/** Runs a program to its end; resolves to {code, signal, output}. */
export async function run(program, args, options) {
  const r = await start(program, args, options).done;
  return { code: r.code, signal: r.signal, output: r.output() };
}

/**
 * How long a wait may take before the test gives up: a bound for a machine under load (the
 * suite runs beside busy loops), not an expectation; well inside ctest's timeout.
 */
export const kPatienceMs = 60000;

/**
 * Waits until `predicate()` is true, polling every 20 ms; throws after `timeoutMs`, naming
 * `what` (a string, or a function called then, to say what was seen instead).
 */
export async function waitFor(predicate, timeoutMs, what) {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    if (await predicate()) return;
    if (Date.now() > deadline) {
      throw new Error(`timed out after ${timeoutMs} ms waiting for ${typeof what === "function" ? what() : what}`);
    }
    await new Promise((r) => setTimeout(r, 20));
  }
}

/** A number as C++ streams print it (inf, -inf, nan included). */
export function cppNumber(text) {
  if (text === "inf") return Infinity;
  if (text === "-inf") return -Infinity;
  if (text === "nan" || text === "-nan") return NaN;
  const v = Number(text);
  if (Number.isNaN(v)) throw new Error(`not a number: '${text}'`);
  return v;
}

/** A JSON number of our messages: a number, or the strings inf, -inf, nan. */
export function jsonNumber(v) {
  return typeof v === "string" ? cppNumber(v) : v;
}

/** log.csv: {columns, byTick: Map(tick -> {column: value})}. */
export function readLogCsv(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const columns = lines[0].split(",");
  const byTick = new Map();
  for (const line of lines.slice(1)) {
    const cells = line.split(",");
    const row = {};
    columns.forEach((c, i) => (row[c] = cppNumber(cells[i])));
    byTick.set(row.tick, row);
  }
  return { columns, byTick };
}

/** Same value, NaN equal to NaN. */
export function same(a, b) {
  return a === b || (Number.isNaN(a) && Number.isNaN(b));
}

/**
 * swarm-view on `domain` with the scenario file, on a free port; resolves once it listens to
 * {child, done, stop, output, port}.
 */
export async function startView(domain, scenario, extra = []) {
  const view = start(path.join(binDir, "swarm-view"),
    ["--domain", `${domain}`, "--scenario", scenario, "--port", "0", ...extra], { timeoutMs: 170000 });
  let port = 0;
  await waitFor(() => {
    const m = /serving http:\/\/127\.0\.0\.1:(\d+)\//.exec(view.output());
    if (m) port = Number(m[1]);
    return port > 0 || view.child.exitCode !== null;
  }, kPatienceMs, "swarm-view to listen");
  if (!port) throw new Error(`swarm-view did not start:\n${view.output()}`);
  return { ...view, port };
}

/** `swarm run SCENARIO --lockstep` on `domain` into DIR/out; resolves to {code, output, out}. */
export async function lockstepRun(scenario, domain, dir) {
  const out = path.join(dir, "out");
  const r = await run(path.join(binDir, "swarm"),
    ["run", scenario, "--out", out, "--lockstep", "--domain", `${domain}`], { timeoutMs: 150000 });
  return { ...r, out };
}
