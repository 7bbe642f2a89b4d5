// Drives `dualspin studio` in Debian's headless Chromium over the DevTools protocol (Node's
// built-in WebSocket, `node --experimental-websocket`; no npm package) and fails unless:
// 1. the page loads the lateral loop and shows the library's closed-loop poles;
// 2. dragging a compensator zero changes the zeros, the closed-loop poles and the response, and
//    dragging a closed-loop pole along its branch changes the gain;
// 3. after the drags the page's closed-loop poles equal `dualspin rlocus --zeros … --poles …
//    --gain … --feedback … --json` for the same design (1e-9 relative), its doublet response
//    equals `dualspin simulate` on the exported scenario (1e-9 of the peak), and `dualspin analyze
//    --scenario` on the exported scenario gives the same poles;
// 4. undo restores the previous design;
// 5. the screenshots before and after are PNGs of plausible size that differ;
// 6. a tuned loop is offered: choosing it, dragging its zero changes its poles, and `dualspin
//    analyze` on its export (model physical) gives the page's poles;
// 7. the orbit run panel shows a long run's progress and cancels it, then runs 10 orbits to
//    the end with a pointing verdict equal to `dualspin simulate` on the export;
// 8. the page logged no console message and threw no exception.
//
// Usage: node --experimental-websocket tests/browser/studio.mjs DUALSPIN_BINARY OUT_DIR
// Exit code 1 on a failed check, 2 on a usage or environment problem.
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync, existsSync, rmSync, mkdirSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const [bin, outDir] = process.argv.slice(2);
if (!bin || !outDir) { console.error("usage: studio.mjs DUALSPIN_BINARY OUT_DIR"); process.exit(2); }
mkdirSync(outDir, { recursive: true });
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync"];
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
// A page of figures and tables is far larger than this; a blank one is a few kB.
const MIN_PNG_BYTES = 30_000;
// Whole-run wall-clock limit, ms.
const TIMEOUT_MS = 90_000;

const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); console.log(`${ok ? "ok  " : "FAIL"} ${what}`); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const children = [];
const cleanup = () => { for (const c of children) { try { c.kill("SIGTERM"); } catch { /* gone */ } } };
setTimeout(() => { console.error("studio.mjs: timed out"); cleanup(); process.exit(1); }, TIMEOUT_MS).unref();

function startStudio() {
  const p = spawn(bin, ["studio", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
  children.push(p);
  return new Promise((resolve, reject) => {
    let out = "";
    p.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) resolve(m[0]);
    });
    p.on("exit", (code) => reject(new Error(`dualspin studio exited with ${code}: ${out}`)));
  });
}

async function startChromium() {
  const profile = mkdtempSync(join(tmpdir(), "dualspin-studio-chromium-"));
  const p = spawn(CHROMIUM, [...FLAGS, `--user-data-dir=${profile}`, "--remote-debugging-port=0",
    "--window-size=1400,1200", "about:blank"], { stdio: ["ignore", "ignore", "pipe"] });
  children.push(p);
  p.stderr.on("data", () => {});
  const file = join(profile, "DevToolsActivePort");
  for (let i = 0; i < 300 && !existsSync(file); i++) await sleep(100);
  if (!existsSync(file)) throw new Error("chromium did not open its DevTools port");
  await sleep(100);
  const [port, path] = readFileSync(file, "utf8").trim().split("\n");
  return { ws: `ws://127.0.0.1:${port}${path}`, profile };
}

class Cdp {
  constructor(url) {
    this.ws = new WebSocket(url);
    this.id = 0; this.calls = new Map(); this.handlers = [];
    this.ws.onmessage = (m) => {
      const msg = JSON.parse(m.data);
      if (msg.id && this.calls.has(msg.id)) {
        const { resolve, reject } = this.calls.get(msg.id);
        this.calls.delete(msg.id);
        msg.error ? reject(new Error(JSON.stringify(msg.error))) : resolve(msg.result);
      } else for (const h of this.handlers) h(msg);
    };
    this.open = new Promise((r, e) => { this.ws.onopen = r; this.ws.onerror = e; });
  }
  send(method, params = {}, sessionId) {
    const id = ++this.id;
    this.ws.send(JSON.stringify({ id, method, params, sessionId }));
    return new Promise((resolve, reject) => this.calls.set(id, { resolve, reject }));
  }
}

async function main() {
  const url = await startStudio();
  console.log(`studio at ${url}`);
  const { ws, profile } = await startChromium();
  const cdp = new Cdp(ws);
  await cdp.open;
  const { targetId } = await cdp.send("Target.createTarget", { url: "about:blank" });
  const { sessionId } = await cdp.send("Target.attachToTarget", { targetId, flatten: true });
  const S = (m, p) => cdp.send(m, p, sessionId);
  const consoleMessages = [];
  cdp.handlers.push((msg) => {
    if (msg.sessionId !== sessionId) return;
    if (msg.method === "Runtime.consoleAPICalled") consoleMessages.push(`console.${msg.params.type}: ${msg.params.args.map((a) => a.value ?? a.description).join(" ")}`);
    if (msg.method === "Runtime.exceptionThrown") consoleMessages.push(`exception: ${msg.params.exceptionDetails.exception?.description ?? msg.params.exceptionDetails.text}`);
    if (msg.method === "Log.entryAdded") consoleMessages.push(`log ${msg.params.entry.level}: ${msg.params.entry.text} ${msg.params.entry.url ?? ""}`);
  });
  await S("Runtime.enable"); await S("Log.enable"); await S("Page.enable");
  await S("Emulation.setDeviceMetricsOverride", { width: 1400, height: 1200, deviceScaleFactor: 1, mobile: false });
  const evaluate = async (expr) => {
    const r = await S("Runtime.evaluate", { expression: expr, awaitPromise: true, returnByValue: true });
    if (r.exceptionDetails) throw new Error(`${expr}: ${JSON.stringify(r.exceptionDetails)}`);
    return r.result.value;
  };
  // Waits until the page finished an evaluation after `seq` and has none pending.
  const settled = async (seq) => {
    for (let i = 0; i < 400; i++) {
      const s = await evaluate(`document.body ? [Number(document.body.dataset.seq), document.body.dataset.status] : [0, "loading"]`);
      if (s[0] > seq && s[1] === "ready") return s[0];
      if (s[1] === "error") throw new Error(await evaluate(`document.getElementById("status").textContent`));
      await sleep(50);
    }
    throw new Error("the page did not update");
  };
  const state = () => evaluate(`JSON.stringify({design: studio.design, poles: studio.last.closed_loop_poles, gain: studio.last.compensator.gain, y: studio.last.response.y, t: studio.last.response.t})`).then(JSON.parse);
  const shot = async (name) => {
    const { data } = await S("Page.captureScreenshot", { format: "png" });
    const buf = Buffer.from(data, "base64");
    writeFileSync(join(outDir, name), buf);
    console.log(`screenshot ${join(outDir, name)}: ${buf.length} bytes`);
    return buf;
  };
  const drag = async (selector, dx, dy) => {
    const [x, y] = await evaluate(`(() => { const r = document.querySelector(${JSON.stringify(selector)}).getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; })()`);
    await S("Input.dispatchMouseEvent", { type: "mouseMoved", x, y });
    await S("Input.dispatchMouseEvent", { type: "mousePressed", x, y, button: "left", buttons: 1, clickCount: 1 });
    for (let k = 1; k <= 8; k++) {
      await S("Input.dispatchMouseEvent", { type: "mouseMoved", x: x + dx * k / 8, y: y + dy * k / 8, button: "left", buttons: 1 });
      await sleep(30);
    }
    await S("Input.dispatchMouseEvent", { type: "mouseReleased", x: x + dx, y: y + dy, button: "left", buttons: 0, clickCount: 1 });
  };

  await S("Page.navigate", { url: `${url}?loop=lateral` });
  let seq = await settled(0);
  const before = await state();
  check(before.design.loop === "lateral" && before.gain === 1.5e6, `the page starts on the paper's lateral design (K = ${before.gain})`);
  const lib = JSON.parse(execFileSync(bin, ["analyze", "--json"]).toString()).loops.lateral.closed_loop_poles;
  check(close(before.poles, lib, 1e-9), "its closed-loop poles are `dualspin analyze`'s");
  const shot1 = await shot("studio-before.png");

  // Drag the compensator zero (at -4.1) to the left.
  await drag("#locus .comp-zero", -40, 0);
  seq = await settled(seq);
  await sleep(300);
  seq = await settledIfBusy(evaluate, seq);
  const afterZero = await state();
  const z = afterZero.design.zeros[0];
  check(typeof z === "number" && Math.abs(z + 4.1) > 0.05, `dragging the zero moved it (-4.1 → ${z})`);
  check(!close(afterZero.poles, before.poles, 1e-6), "the closed-loop poles changed");
  check(maxDiff(afterZero.y, before.y) > 1e-3 * maxAbs(before.y), "the response changed");

  // Drag a closed-loop pole of the nutation pair along its branch: the gain changes.
  const idx = afterZero.poles.findIndex((p) => p[1] > 1.0);
  await drag(`#locus .cl-pole[data-index="${idx}"]`, -25, -25);
  seq = await settled(seq);
  await sleep(300);
  seq = await settledIfBusy(evaluate, seq);
  const after = await state();
  check(after.gain !== afterZero.gain, `dragging a closed-loop pole changed the gain (${afterZero.gain} → ${after.gain})`);
  check(!close(after.poles, afterZero.poles, 1e-6), "and the closed-loop poles");

  // The CLI on the same design.
  const d = after.design;
  const roots = (rs) => rs.map((r) => (Array.isArray(r) ? `${r[0]}+${r[1]}j` : String(r))).join(",");
  const cli = JSON.parse(execFileSync(bin, ["rlocus", "--loop", "lateral", "--json", `--zeros=${roots(d.zeros)}`,
    `--poles=${roots(d.poles)}`, `--gain=${d.gain}`, `--feedback=${d.feedback}`]).toString());
  check(cli.design.compensator.gain === after.gain, `the CLI's design gain is the page's (${cli.design.compensator.gain})`);
  check(close(after.poles, cli.design.closed_loop_poles, 1e-9), "the page's closed-loop poles equal `dualspin rlocus … --json`");

  // Export, then analyze and simulate the exported scenario.
  const toml = await evaluate(`studioExport()`);
  const file = join(outDir, "design.toml");
  writeFileSync(file, toml);
  const analyzed = JSON.parse(execFileSync(bin, ["analyze", "--scenario", file, "--json"]).toString()).loops.lateral.closed_loop_poles;
  check(close(after.poles, analyzed, 1e-12), "`dualspin analyze --scenario` on the export gives the same poles");
  const csv = join(outDir, "design-run.csv");
  execFileSync(bin, ["simulate", "--scenario", file, "--loop", "lateral", "--duration", "500", "--dt", "0.1", "--csv", csv]);
  const rows = readFileSync(csv, "utf8").split("\n").filter((l) => l && !l.startsWith("#") && !l.startsWith("t_s"));
  const p = rows.map((l) => Number(l.split(",")[1]));
  // The page gets exact samples min–max selected for its plot: each (t, y) is compared with
  // simulate's sample at t (the grid index t/0.1), over the first 100 s (a design dragged into
  // instability grows without bound later).
  const picked = after.t.map((t, i) => [Math.round(t / 0.1), after.y[i]]).filter(([k]) => k <= 1000);
  const pw = picked.map(([k]) => p[k]), yw = picked.map(([, y]) => y);
  const peak = maxAbs(p.slice(0, 1001));
  check(picked.length > 100 && picked.every(([k], i) => Math.abs(after.t[i] - 0.1 * k) < 1e-9) && maxDiff(pw, yw) <= 1e-9 * peak && Math.abs(maxAbs(yw) - peak) <= 1e-9 * peak,
    `the page's response samples equal \`dualspin simulate\` on the export and keep its peak (${picked.length} samples of the first 100 s, largest difference ${maxDiff(pw, yw).toExponential(2)} of peak ${peak.toExponential(2)})`);

  const shot2 = await shot("studio-after.png");
  for (const [name, b] of [["before", shot1], ["after", shot2]]) {
    check(b.subarray(0, 8).equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a])) && b.length >= MIN_PNG_BYTES,
      `screenshot ${name} is a PNG of ${b.length} bytes (a blank page is under ${MIN_PNG_BYTES})`);
  }
  check(!shot1.equals(shot2), "the screenshots differ");

  // Undo twice: back to the paper's design.
  await evaluate(`document.getElementById("undo").click()`);
  seq = await settled(seq);
  await evaluate(`document.getElementById("undo").click()`);
  seq = await settled(seq);
  const undone = await state();
  check(undone.gain === before.gain && JSON.stringify(undone.design.zeros) === JSON.stringify(before.design.zeros) && close(undone.poles, before.poles, 1e-12), "undo twice restores the paper's design");

  // A tuned loop: choose it, drag its zero, export, and `dualspin analyze` gives its poles.
  await evaluate(`(() => { const s = document.getElementById("loop"); s.value = "lateral_tuned"; s.dispatchEvent(new Event("change")); })()`);
  seq = await settled(seq);
  const tunedStart = await state();
  check(tunedStart.design.loop === "lateral_tuned" && tunedStart.gain !== before.gain,
    `the tuned lateral loop is offered (K = ${tunedStart.gain}) and explained: ${await evaluate(`document.getElementById("loop-note").textContent`)}`);
  await drag("#locus .comp-zero", -30, 0);
  seq = await settled(seq);
  await sleep(300);
  seq = await settledIfBusy(evaluate, seq);
  const tuned = await state();
  check(!close(tuned.poles, tunedStart.poles, 1e-6), "dragging the tuned loop's zero changed its closed-loop poles");
  const tunedToml = await evaluate(`studioExport()`);
  const tunedFile = join(outDir, "design-tuned.toml");
  writeFileSync(tunedFile, tunedToml);
  const tunedLib = JSON.parse(execFileSync(bin, ["analyze", "--scenario", tunedFile, "--json"]).toString()).loops.lateral.closed_loop_poles;
  check(close(tuned.poles, tunedLib, 1e-12), "`dualspin analyze` on the tuned export (model physical) gives the page's poles");

  // The orbit run panel: a long run cancelled after it showed progress, then a 10-orbit run to
  // the end, whose pointing equals `dualspin simulate` on the export.
  const runState = () => evaluate(`JSON.stringify({run: document.body.dataset.run || "", progress: Number(document.getElementById("run-progress").value), status: document.getElementById("run-status").textContent, verdict: document.getElementById("run-verdict").textContent})`).then(JSON.parse);
  const waitRun = async (want, ms) => {
    for (let i = 0; i < ms / 50; i++) {
      const r = await runState();
      if (want(r)) return r;
      await sleep(50);
    }
    throw new Error(`the orbit run did not reach the state wanted: ${JSON.stringify(await runState())}`);
  };
  await evaluate(`document.getElementById("run-orbits").value = "100"; document.getElementById("run-start").click()`);
  const moving = await waitRun((r) => r.run === "running" && r.progress > 0, 20_000);
  check(moving.progress > 0 && moving.progress < 1, `the run shows its progress (${moving.status})`);
  await evaluate(`document.getElementById("run-cancel").click()`);
  const stopped = await waitRun((r) => r.run === "cancelled", 20_000);
  check(/cancelled at t = /.test(stopped.verdict) && stopped.progress < 1, `cancel stops it (${stopped.verdict}, ${stopped.status})`);
  await evaluate(`document.getElementById("run-orbits").value = "10"; document.getElementById("run-start").click()`);
  const finished = await waitRun((r) => r.run === "done" || r.run === "failed", 60_000);
  check(finished.run === "done" && /pointing budget/.test(finished.verdict), `a 10-orbit run finishes with the pointing verdict: ${finished.verdict}`);
  const page = await evaluate(`JSON.stringify(studio.runResult.pointing)`).then(JSON.parse);
  const sim = JSON.parse(execFileSync(bin, ["simulate", "--scenario", tunedFile, "--loop", "lateral", "--model", "physical",
    "--e", "0.2", "--i-deg", "30", "--orbits", "10", "--dt", "0.1", "--json"]).toString()).pointing;
  check(page.ns_max_abs_deg === sim.ns_max_abs_deg && page.ew_after_transient_max_abs_deg === sim.ew_after_transient_max_abs_deg,
    `the run's pointing equals \`dualspin simulate\` on the export (N–S ${page.ns_max_abs_deg}°, E–W after transient ${page.ew_after_transient_max_abs_deg}°)`);
  await evaluate(`document.getElementById("run-verdict").scrollIntoView()`);
  await sleep(100);
  const shot3 = await shot("studio-orbit-run.png");
  check(shot3.length >= MIN_PNG_BYTES && !shot3.equals(shot2), `screenshot of the run is a PNG of ${shot3.length} bytes, unlike the others`);

  const distinct = [...new Set(consoleMessages)];
  check(distinct.length === 0, `no console messages${distinct.length ? ": " + distinct.slice(0, 3).join("; ") : ""}`);
  await cdp.send("Browser.close").catch(() => {});
  await sleep(300);
  try { rmSync(profile, { recursive: true, force: true }); } catch { /* chromium still closing: left in the temporary directory */ }
}

// After a drag the page may still be evaluating the last position.
async function settledIfBusy(evaluate, seq) {
  const s = await evaluate(`document.body ? [Number(document.body.dataset.seq), document.body.dataset.status] : [0, "loading"]`);
  if (s[1] === "ready") return s[0];
  for (let i = 0; i < 200; i++) {
    await sleep(50);
    const t = await evaluate(`document.body ? [Number(document.body.dataset.seq), document.body.dataset.status] : [0, "loading"]`);
    if (t[1] === "ready") return t[0];
  }
  return seq;
}

function close(a, b, rel) {
  return a.length === b.length && a.every((p, i) => Math.hypot(p[0] - b[i][0], p[1] - b[i][1]) <= rel * (1 + Math.hypot(b[i][0], b[i][1])));
}
function maxDiff(a, b) { let m = 0; for (let i = 0; i < Math.min(a.length, b.length); i++) m = Math.max(m, Math.abs(a[i] - b[i])); return m; }
function maxAbs(a) { return a.reduce((m, x) => Math.max(m, Math.abs(x)), 0); }

main().then(() => {
  cleanup();
  if (failures.length) { console.error(`studio browser check: ${failures.length} failed`); process.exit(1); }
  console.log("studio browser check passed");
  process.exit(0);
}, (e) => { console.error(`studio.mjs: ${e.stack || e}`); cleanup(); process.exit(1); });
