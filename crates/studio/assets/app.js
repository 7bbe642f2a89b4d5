// dualspin studio page. It draws and handles input; every number comes from the JSON API
// (docs/studio-api.md). Complex numbers are [re, im]; a compensator's complex roots are kept
// once, with im > 0, standing for the conjugate pair.
"use strict";

const NS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);

const studio = {
  loops: [],          // GET /api/loops
  design: null,       // {loop, gain, zeros, poles, feedback}
  last: null,         // last /api/design answer
  view: null,         // locus view {re0, re1, im0, im1}
  history: [], future: [],
  seq: 0,
  inFlight: false, pending: false,
  run: null,          // the orbit run: {id, status, ...} from /api/run
};
window.studio = studio;

function fmt(x, d = 4) {
  if (x === null || x === undefined) return "—";
  if (x === 0) return "0";
  const a = Math.abs(x);
  return (a >= 1e5 || a < 1e-3) ? x.toExponential(d - 1) : x.toPrecision(d);
}
function fmtC(p) {
  const [re, im] = p;
  if (im === 0) return fmt(re, 5);
  return `${fmt(re, 5)}${im < 0 ? "−" : "+"}${fmt(Math.abs(im), 5)}j`;
}
function copy(d) { return JSON.parse(JSON.stringify(d)); }
function el(tag, attrs, parent) {
  const e = document.createElementNS(NS, tag);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}
function status(text) { $("status").textContent = text; }

async function api(path, body) {
  const opts = body === undefined ? {} : {
    method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body),
  };
  const r = await fetch(path, opts);
  const ct = r.headers.get("content-type") || "";
  const data = ct.includes("json") ? await r.json() : await r.text();
  if (!r.ok) {
    const e = data && data.error ? data.error : { message: String(data) };
    throw new Error((e.field ? e.field + ": " : "") + e.message);
  }
  return data;
}

function requirements() {
  const num = (id) => { const v = $(id).value.trim(); return v === "" ? null : Number(v); };
  const r = {};
  const z = num("req-zeta"), ts = num("req-ts"), lo = num("req-wn-min"), hi = num("req-wn-max");
  if (z !== null) r.min_zeta = z;
  if (ts !== null) r.max_settling_time_s = ts;
  if (lo !== null) r.min_wn_rad_s = lo;
  if (hi !== null) r.max_wn_rad_s = hi;
  return r;
}

function designBody() {
  const d = studio.design;
  return { loop: d.loop, gain: d.gain, zeros: d.zeros, poles: d.poles, feedback: d.feedback };
}

// One evaluation in flight at a time; the latest design wins (drags send many).
async function evaluate() {
  if (studio.inFlight) { studio.pending = true; return; }
  studio.inFlight = true;
  document.body.dataset.status = "busy";
  try {
    const body = designBody();
    body.requirements = requirements();
    // The plots' sizes: the server marches the locus in 16 px steps of the 640 px plot and
    // sends the response's exact samples min–max selected for the 560 px plot.
    body.locus = { width_px: LW, step_px: 16 };
    body.response = { width_px: 560 };
    const t0 = performance.now();
    const ev = await api("/api/design", body);
    studio.last = ev;
    studio.seq += 1;
    status(`updated in ${(performance.now() - t0).toFixed(0)} ms`);
    render();
    document.body.dataset.seq = String(studio.seq);
  } catch (e) {
    status("error: " + e.message);
  } finally {
    studio.inFlight = false;
    if (studio.pending) { studio.pending = false; evaluate(); }
    else document.body.dataset.status = "ready";
  }
}

// ---- undo / redo ----
function commit() {
  studio.history.push(copy(studio.design));
  if (studio.history.length > 200) studio.history.shift();
  studio.future = [];
}
function setDesign(d) { studio.design = d; syncControls(); evaluate(); }
function undo() {
  if (studio.history.length < 2) return;
  studio.future.push(studio.history.pop());
  setDesign(copy(studio.history[studio.history.length - 1]));
}
function redo() {
  if (!studio.future.length) return;
  const d = studio.future.pop();
  studio.history.push(copy(d));
  setDesign(copy(d));
}
function change(mutate) { mutate(studio.design); commit(); syncControls(); evaluate(); }

// ---- controls ----
function syncControls() {
  const d = studio.design;
  $("loop").value = d.loop;
  $("feedback").value = d.feedback;
  if (document.activeElement !== $("gain")) $("gain").value = String(d.gain);
  const tb = $("roots").querySelector("tbody");
  tb.textContent = "";
  for (const kind of ["zeros", "poles"]) {
    d[kind].forEach((r, i) => {
      const tr = document.createElement("tr");
      const pair = Array.isArray(r);
      tr.innerHTML = `<td>${kind === "zeros" ? "zero" : "pole"}${pair ? " pair" : ""}</td><td><input size="18" spellcheck="false"></td><td><button>remove</button></td>`;
      const inp = tr.querySelector("input");
      inp.value = pair ? `${r[0]}, ${r[1]}` : String(r);
      inp.dataset.kind = kind; inp.dataset.index = String(i);
      inp.addEventListener("change", () => {
        const v = inp.value.split(",").map((x) => Number(x.trim()));
        if (v.some((x) => !Number.isFinite(x)) || v.length !== (pair ? 2 : 1)) { status(`error: ${kind}[${i}]: expected ${pair ? "re, im" : "a number"}`); return; }
        change((d) => { d[kind][i] = pair ? [v[0], Math.abs(v[1]) || 1e-3] : v[0]; });
      });
      tr.querySelector("button").addEventListener("click", () => change((d) => { d[kind].splice(i, 1); }));
      tb.appendChild(tr);
    });
  }
  $("undo").disabled = studio.history.length < 2;
  $("redo").disabled = !studio.future.length;
}

function addRoot(kind, pair) {
  change((d) => {
    const v = studio.view;
    const re = v ? (v.re0 + 0.25 * (v.re1 - v.re0)) : -1;
    const im = v ? 0.25 * (v.im1 - v.im0) : 1;
    d[kind].push(pair ? [Number(re.toPrecision(4)), Number(Math.abs(im).toPrecision(4))] : Number(re.toPrecision(4)));
  });
}

// ---- root-locus view ----
const LW = 640, LH = 480;
function fitView() {
  const ev = studio.last;
  if (!ev) return;
  const v = ev.locus.view;
  const pts = [...ev.locus.poles, ...ev.locus.zeros, ...ev.closed_loop_poles];
  let re0 = v.re_min, re1 = v.re_max, im0 = v.im_min, im1 = v.im_max;
  for (const [re, im] of pts) { re0 = Math.min(re0, re); re1 = Math.max(re1, re); im0 = Math.min(im0, im); im1 = Math.max(im1, im); }
  const w = Math.max(re1 - re0, 1e-6), h = Math.max(im1 - im0, 1e-6);
  studio.view = squareView((re0 + re1) / 2, (im0 + im1) / 2, 0.6 * Math.max(w, h * LW / LH) + 1e-9);
}
function squareView(cre, cim, halfW) {
  const halfH = halfW * LH / LW;
  return { re0: cre - halfW, re1: cre + halfW, im0: cim - halfH, im1: cim + halfH };
}
const X = (re) => (re - studio.view.re0) / (studio.view.re1 - studio.view.re0) * LW;
const Y = (im) => (studio.view.im1 - im) / (studio.view.im1 - studio.view.im0) * LH;
const RE = (x) => studio.view.re0 + x / LW * (studio.view.re1 - studio.view.re0);
const IM = (y) => studio.view.im1 - y / LH * (studio.view.im1 - studio.view.im0);

function svgPoint(svg, evt) {
  const r = svg.getBoundingClientRect();
  return [(evt.clientX - r.left) * LW / r.width, (evt.clientY - r.top) * LH / r.height];
}

function ticks(a, b, n) {
  const span = b - a, raw = span / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
  const out = [];
  for (let t = Math.ceil(a / step) * step; t <= b + 1e-12 * span; t += step) out.push(Math.abs(t) < step * 1e-9 ? 0 : t);
  return out;
}

function drawRegions(svg) {
  const r = requirements();
  const v = studio.view;
  const R = 10 * Math.max(v.re1 - v.re0, v.im1 - v.im0, Math.abs(v.re0), Math.abs(v.re1), Math.abs(v.im0), Math.abs(v.im1));
  const poly = (pts) => el("polygon", { class: "region", points: pts.map(([re, im]) => `${X(re)},${Y(im)}`).join(" ") }, svg);
  if (r.min_zeta !== undefined && r.min_zeta > -1 && r.min_zeta <= 1) {
    const z = r.min_zeta, s = Math.sqrt(1 - z * z);
    const ux = -z * R, uy = s * R;
    poly([[0, 0], [ux, uy], [ux, 2 * R], [2 * R, 2 * R], [2 * R, -2 * R], [ux, -2 * R], [ux, -uy]]);
  }
  if (r.max_settling_time_s > 0) {
    const x = -4 / r.max_settling_time_s;
    poly([[x, 2 * R], [2 * R, 2 * R], [2 * R, -2 * R], [x, -2 * R]]);
  }
  const circle = (w) => `M ${X(w)} ${Y(0)} A ${X(w) - X(0)} ${Y(-w) - Y(0)} 0 1 0 ${X(-w)} ${Y(0)} A ${X(w) - X(0)} ${Y(-w) - Y(0)} 0 1 0 ${X(w)} ${Y(0)} Z`;
  if (r.min_wn_rad_s > 0) el("path", { class: "region", d: circle(r.min_wn_rad_s) }, svg);
  if (r.max_wn_rad_s > 0) {
    el("path", { class: "region", "fill-rule": "evenodd", d: `M -10 -10 H ${LW + 10} V ${LH + 10} H -10 Z ` + circle(r.max_wn_rad_s) }, svg);
  }
}

function drawLocus() {
  const svg = $("locus");
  svg.textContent = "";
  const ev = studio.last;
  if (!ev) return;
  if (!studio.view) fitView();
  const v = studio.view;
  for (const t of ticks(v.re0, v.re1, 8)) {
    el("line", { class: "grid", x1: X(t), x2: X(t), y1: 0, y2: LH }, svg);
    el("text", { class: "tick", x: X(t) + 2, y: LH - 3 }, svg).textContent = fmt(t, 3);
  }
  for (const t of ticks(v.im0, v.im1, 6)) {
    el("line", { class: "grid", x1: 0, x2: LW, y1: Y(t), y2: Y(t) }, svg);
    el("text", { class: "tick", x: 2, y: Y(t) - 2 }, svg).textContent = fmt(t, 3);
  }
  drawRegions(svg);
  el("line", { class: "axis", x1: 0, x2: LW, y1: Y(0), y2: Y(0) }, svg);
  el("line", { class: "axis", x1: X(0), x2: X(0), y1: 0, y2: LH }, svg);
  // Branches: the part with the design's gain sign solid, the other dashed.
  const L = ev.locus, k = ev.root_locus_gain, breaks = new Set(L.breaks);
  const on = (g) => (k >= 0 ? g >= 0 : g <= 0);
  for (const br of L.branches) {
    for (const want of [false, true]) {
      let d = "", pen = false;
      br.forEach(([re, im], i) => {
        if (on(L.gains[i]) !== want) { pen = false; return; }
        if (breaks.has(i)) pen = false;
        d += (pen ? " L " : " M ") + X(re).toFixed(1) + " " + Y(im).toFixed(1);
        pen = true;
      });
      if (d) el("path", { class: want ? "branch-on" : "branch-off", d }, svg);
    }
  }
  // Plant poles and zeros (black), compensator ones (red, draggable).
  const comp = studio.design;
  const isComp = (p, kind) => comp[kind].some((r) => {
    const [re, im] = Array.isArray(r) ? r : [r, 0];
    return Math.hypot(re - p[0], Math.abs(im) - Math.abs(p[1])) <= 1e-9 * (1 + Math.hypot(re, im));
  });
  for (const p of L.poles) if (!isComp(p, "poles")) cross(svg, p, "#000", null);
  for (const z of L.zeros) if (!isComp(z, "zeros")) ring(svg, z, "#000", null);
  for (const c of L.near_cancellations || []) { cross(svg, c.pole, "#888", null); ring(svg, c.zero, "#888", null); }
  comp.zeros.forEach((r, i) => rootHandles(svg, r, "zeros", i));
  comp.poles.forEach((r, i) => rootHandles(svg, r, "poles", i));
  // Closed-loop poles: draggable along the branches.
  ev.closed_loop_poles.forEach((p, i) => {
    const h = el("rect", { class: "handle cl-pole", x: X(p[0]) - 4, y: Y(p[1]) - 4, width: 8, height: 8, fill: "#e07b00", stroke: "#000", "data-index": i }, svg);
    h.addEventListener("mousedown", (e) => startGainDrag(e));
  });
}

function cross(svg, [re, im], color, cls) {
  const x = X(re), y = Y(im), s = 5;
  const g = el("g", cls ? { class: cls } : {}, svg);
  el("path", { d: `M ${x - s} ${y - s} L ${x + s} ${y + s} M ${x - s} ${y + s} L ${x + s} ${y - s}`, stroke: color, "stroke-width": 2 }, g);
  el("rect", { x: x - 7, y: y - 7, width: 14, height: 14, fill: "transparent" }, g);
  return g;
}
function ring(svg, [re, im], color, cls) {
  return el("circle", { cx: X(re), cy: Y(im), r: 5, fill: cls ? "#fff" : "none", "fill-opacity": cls ? 0.01 : 0, stroke: color, "stroke-width": 2, class: cls || "" }, svg);
}
function rootHandles(svg, r, kind, i) {
  const pts = Array.isArray(r) ? [[r[0], r[1]], [r[0], -r[1]]] : [[r, 0]];
  for (const p of pts) {
    const h = kind === "zeros" ? ring(svg, p, "#c00", "handle comp-zero") : cross(svg, p, "#c00", "handle comp-pole");
    h.dataset.kind = kind; h.dataset.index = String(i);
    h.addEventListener("mousedown", (e) => startRootDrag(e, kind, i, p[1] < 0));
  }
}

// ---- dragging ----
function startRootDrag(e, kind, i, lower) {
  e.preventDefault(); e.stopPropagation();
  const svg = $("locus");
  const move = (m) => {
    const [x, y] = svgPoint(svg, m);
    const re = Number(RE(x).toPrecision(6));
    studio.design[kind][i] = Array.isArray(studio.design[kind][i])
      ? [re, Number(Math.max(Math.abs(IM(y)) * (lower ? 1 : 1), 1e-6).toPrecision(6))]
      : re;
    syncControls(); evaluate();
  };
  const up = () => { window.removeEventListener("mousemove", move); window.removeEventListener("mouseup", up); commit(); syncControls(); };
  window.addEventListener("mousemove", move);
  window.addEventListener("mouseup", up);
}

function nearestLocusPoint(re, im) {
  let best = null, bd = Infinity;
  for (const br of studio.last.locus.branches) for (const p of br) {
    const d = Math.hypot((X(p[0]) - X(re)), (Y(p[1]) - Y(im)));
    if (d < bd) { bd = d; best = p; }
  }
  return best;
}

function startGainDrag(e) {
  e.preventDefault(); e.stopPropagation();
  const svg = $("locus");
  let busy = false, next = null;
  const query = async (p) => {
    if (busy) { next = p; return; }
    busy = true;
    try {
      const a = await api("/api/gain", { ...designBody(), at_point: p });
      if (a.answers.length) {
        studio.design.gain = Number(a.answers[0].compensator_gain.toPrecision(8));
        syncControls(); evaluate();
      }
    } catch (err) { status("error: " + err.message); }
    busy = false;
    if (next) { const q = next; next = null; query(q); }
  };
  const move = (m) => {
    const [x, y] = svgPoint(svg, m);
    const p = nearestLocusPoint(RE(x), IM(y));
    if (p) query(p);
  };
  const up = () => { window.removeEventListener("mousemove", move); window.removeEventListener("mouseup", up); commit(); syncControls(); };
  window.addEventListener("mousemove", move);
  window.addEventListener("mouseup", up);
}

function setupLocusView() {
  const svg = $("locus");
  svg.addEventListener("wheel", (e) => {
    if (!studio.view) return;
    e.preventDefault();
    const [x, y] = svgPoint(svg, e);
    const cre = RE(x), cim = IM(y), f = e.deltaY > 0 ? 1.25 : 0.8, v = studio.view;
    studio.view = { re0: cre + (v.re0 - cre) * f, re1: cre + (v.re1 - cre) * f, im0: cim + (v.im0 - cim) * f, im1: cim + (v.im1 - cim) * f };
    drawLocus();
  }, { passive: false });
  svg.addEventListener("mousedown", (e) => {
    if (!e.shiftKey || !studio.view) return;
    const [x0, y0] = svgPoint(svg, e), v0 = { ...studio.view };
    const move = (m) => {
      const [x, y] = svgPoint(svg, m);
      const dre = (x - x0) / LW * (v0.re1 - v0.re0), dim = (y - y0) / LH * (v0.im1 - v0.im0);
      studio.view = { re0: v0.re0 - dre, re1: v0.re1 - dre, im0: v0.im0 + dim, im1: v0.im1 + dim };
      drawLocus();
    };
    const up = () => { window.removeEventListener("mousemove", move); window.removeEventListener("mouseup", up); };
    window.addEventListener("mousemove", move);
    window.addEventListener("mouseup", up);
  });
}

// ---- tables and plots ----
function renderTable() {
  const ev = studio.last;
  const v = $("verdict");
  v.textContent = ev.verdict + (ev.meets_requirements ? "" : " — some poles miss the requirements");
  v.className = ev.stable ? "stable" : "unstable";
  const tb = $("cl-poles").querySelector("tbody");
  tb.textContent = "";
  for (const row of ev.poles) {
    const tr = document.createElement("tr");
    const m = row.meets;
    const ok = [m.zeta, m.settling, m.wn].every((x) => x !== false);
    tr.className = row.pole[0] > 1e-12 ? "bad" : (ok ? "" : "warn");
    const met = [m.zeta, m.settling, m.wn].filter((x) => x !== null).length ? (ok ? "yes" : "no") : "—";
    tr.innerHTML = `<td>${fmtC(row.pole)}</td><td>${fmt(row.mode.zeta)}</td><td>${fmt(row.mode.wn_rad_s)}</td><td>${fmt(row.mode.time_constant_s)}</td><td>${fmt(row.settling_time_s)}</td><td>${met}</td>`;
    tb.appendChild(tr);
  }
  $("cl-poles").dataset.json = JSON.stringify(ev.closed_loop_poles);
  const gm = ev.margins.gain_margin, pm = ev.margins.phase_margin;
  $("margins").textContent = `gain margin ${gm ? fmt(gm.margin_db) + " dB at " + fmt(gm.omega_rad_s) + " rad/s" : "none (no phase crossover)"}; phase margin ${pm ? fmt(pm.margin_deg) + "° at " + fmt(pm.omega_rad_s) + " rad/s" : "none (no gain crossover)"}`;
}

function plot(svg, W, H, xs, series, opts) {
  svg.textContent = "";
  const pad = { l: 58, r: 8, t: 8, b: 22 };
  const fx = opts.logx ? Math.log10 : (x) => x;
  const x0 = fx(xs[0]), x1 = fx(xs[xs.length - 1]);
  let y0 = Infinity, y1 = -Infinity;
  for (const ys of series) for (const y of ys) if (Number.isFinite(y)) { y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
  if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
  const m = 0.05 * (y1 - y0); y0 -= m; y1 += m;
  const px = (x) => pad.l + (fx(x) - x0) / (x1 - x0 || 1) * (W - pad.l - pad.r);
  const py = (y) => pad.t + (y1 - y) / (y1 - y0) * (H - pad.t - pad.b);
  for (const t of ticks(y0, y1, 4)) {
    el("line", { class: "grid", x1: pad.l, x2: W - pad.r, y1: py(t), y2: py(t) }, svg);
    el("text", { class: "tick", x: 2, y: py(t) + 3 }, svg).textContent = fmt(t, 3);
  }
  const xt = opts.logx ? ticks(x0, x1, 6).map((t) => Math.pow(10, Math.round(t))) : ticks(x0, x1, 6);
  for (const t of xt) {
    el("line", { class: "grid", x1: px(t), x2: px(t), y1: pad.t, y2: H - pad.b }, svg);
    el("text", { class: "tick", x: px(t) - 8, y: H - 6 }, svg).textContent = fmt(t, 2);
  }
  if (opts.hline !== undefined) el("line", { class: "axis", x1: pad.l, x2: W - pad.r, y1: py(opts.hline), y2: py(opts.hline) }, svg);
  series.forEach((ys, j) => {
    let d = "";
    const step = Math.max(1, Math.floor(xs.length / 2000));
    for (let i = 0; i < xs.length; i += step) if (Number.isFinite(ys[i])) d += (d ? " L " : "M ") + px(xs[i]).toFixed(1) + " " + py(ys[i]).toFixed(1);
    el("path", { class: j ? "curve alt" : "curve", d }, svg);
  });
  el("text", { class: "tick", x: pad.l + 4, y: pad.t + 10 }, svg).textContent = opts.label || "";
}

function renderPlots() {
  const ev = studio.last;
  plot($("response"), 560, 220, ev.response.t, [ev.response.y], { label: "y(t) vs t, s", hline: 0 });
  const svg = $("bode");
  const b = ev.bode;
  const top = el("svg", { x: 0, y: 0, width: 560, height: 150 }, null);
  const bottom = el("svg", { x: 0, y: 150, width: 560, height: 150 }, null);
  plot(top, 560, 150, b.omega_rad_s, [b.magnitude_db], { logx: true, label: "|L|, dB", hline: 0 });
  plot(bottom, 560, 150, b.omega_rad_s, [b.phase_deg], { logx: true, label: "arg L, deg vs ω, rad/s", hline: -180 });
  svg.textContent = "";
  svg.appendChild(top); svg.appendChild(bottom);
}

function render() { drawLocus(); renderTable(); renderPlots(); }

// ---- in orbit ----
async function floquet() {
  const emax = Number($("orbit-emax").value), i = Number($("orbit-i").value);
  const n = 11, e = [];
  for (let k = 0; k < n; k++) e.push(Number((emax * k / (n - 1)).toFixed(6)));
  $("floquet-status").textContent = "computing…";
  try {
    const t0 = performance.now();
    const r = await api("/api/floquet", { ...designBody(), e, i_deg: i });
    const worst = r.points.filter((p) => p.stability !== "stable");
    $("floquet-status").textContent = `${worst.length ? "not stable at e = " + worst.map((p) => p.e).join(", ") : "stable at every e"} (${((performance.now() - t0) / 1000).toFixed(1)} s)`;
    plot($("orbit"), 560, 180, r.points.map((p) => p.e), [r.points.map((p) => p.max_real_exponent)], { label: "largest Re μ, 1/s vs e", hline: 0 });
    studio.floquet = r;
  } catch (err) { $("floquet-status").textContent = "error: " + err.message; }
}

// ---- orbit run ----
// POST /api/run starts it; GET /api/run/{id} is polled for progress; DELETE cancels.
async function startRun() {
  const body = { ...designBody(), e: Number($("run-e").value), i_deg: Number($("run-i").value), orbits: Number($("run-orbits").value) };
  $("run-verdict").textContent = "";
  try {
    const r = await api("/api/run", body);
    studio.run = r;
    $("run-cancel").disabled = false;
    document.body.dataset.run = "running";
    pollRun(r.id);
  } catch (e) { $("run-status").textContent = "error: " + e.message; }
}
async function pollRun(id) {
  let r;
  try { r = await api(`/api/run/${id}`); } catch (e) { $("run-status").textContent = "error: " + e.message; return; }
  if (!studio.run || studio.run.id !== id) return;
  studio.run = r;
  $("run-progress").value = r.progress;
  $("run-status").textContent = `${r.status}: ${(100 * r.progress).toFixed(0)} % (t = ${fmt(r.t_s, 5)} s, ${r.elapsed_s.toFixed(1)} s)`;
  if (r.status === "running" || r.status === "cancelling") { setTimeout(() => pollRun(id), 100); return; }
  $("run-cancel").disabled = true;
  if (r.status === "done") drawRun(r.result);
  if (r.status === "cancelled") $("run-verdict").textContent = `cancelled at t = ${fmt(r.cancelled_at_s, 5)} s`;
  if (r.status === "failed") $("run-verdict").textContent = "failed: " + r.error.message;
  document.body.dataset.run = r.status;
}
async function cancelRun() {
  if (!studio.run) return;
  try { await fetch(`/api/run/${studio.run.id}`, { method: "DELETE" }); } catch (e) { $("run-status").textContent = "error: " + e.message; }
}
function drawRun(res) {
  const v = $("run-verdict");
  v.textContent = res.verdict;
  v.className = res.pointing.within_budget_after_transient ? "stable" : "unstable";
  // φ and θ on one time axis (their envelopes), the budget ±0.047° as lines.
  const svg = $("run");
  const phi = res.angles.phi, theta = res.angles.theta, b = res.pointing.budget_deg;
  // φ and θ have their own sample times (each its own min–max selection): one frame, two lines.
  const all = [...phi.deg, ...theta.deg, b, -b].filter(Number.isFinite);
  let y0 = Math.min(...all), y1 = Math.max(...all);
  plot(svg, 560, 220, [0, res.duration_s], [[y0, y1]], { label: `φ (N–S) blue, θ (E–W) orange, deg vs t, s; ±${b}° budget dashed`, hline: 0 });
  svg.querySelector("path.curve").remove();
  // The frame plot() drew: the same 5 % margin on each side.
  const m = 0.05 * (y1 - y0); y0 -= m; y1 += m;
  const pad = { l: 58, r: 8, t: 8, b: 22 };
  const px = (t) => pad.l + t / res.duration_s * (560 - pad.l - pad.r);
  const py = (y) => pad.t + (y1 - y) / (y1 - y0) * (220 - pad.t - pad.b);
  const line = (s, cls) => {
    let d = "";
    s.t_s.forEach((t, i) => { if (Number.isFinite(s.deg[i])) d += (d ? " L " : "M ") + px(t).toFixed(1) + " " + py(s.deg[i]).toFixed(1); });
    el("path", { class: cls, d }, svg);
  };
  line(phi, "curve"); line(theta, "curve alt");
  for (const y of [b, -b]) if (y > y0 && y < y1) el("line", { class: "budget", x1: pad.l, x2: 560 - pad.r, y1: py(y), y2: py(y) }, svg);
  studio.runResult = res;
}

// ---- export / load ----
async function exportScenario() {
  const text = await api("/api/scenario/export", designBody());
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type: "application/toml" }));
  a.download = "design.toml";
  document.body.appendChild(a); a.click(); a.remove();
  return text;
}
window.studioExport = () => api("/api/scenario/export", designBody());

async function loadScenario(file) {
  const text = await file.text();
  const r = await fetch("/api/scenario/load", { method: "POST", body: text });
  const data = await r.json();
  if (!r.ok) { status("error: " + (data.error.field ? data.error.field + ": " : "") + data.error.message); return; }
  studio.loops = data.loops;
  selectLoop(studio.design.loop);
}

function selectLoop(name) {
  const l = studio.loops.find((x) => x.loop === name) || studio.loops[0];
  $("loop-note").textContent = l.drag;
  for (const id of ["export", "floquet", "run-start"]) $(id).disabled = !l.orbit_run;
  studio.design = { loop: l.loop, gain: l.gain, zeros: copy(l.zeros), poles: copy(l.poles), feedback: l.feedback };
  studio.view = null;
  commit(); syncControls(); evaluate().then(() => { fitView(); drawLocus(); });
}

async function main() {
  const r = await api("/api/loops");
  studio.loops = r.loops;
  for (const l of r.loops) {
    const o = document.createElement("option");
    o.value = l.loop; o.textContent = `${l.loop} (${l.kind}: ${l.sensed} on ${l.model})`;
    $("loop").appendChild(o);
  }
  $("loop").addEventListener("change", () => selectLoop($("loop").value));
  $("feedback").addEventListener("change", () => change((d) => { d.feedback = $("feedback").value; }));
  $("gain").addEventListener("change", () => {
    const g = Number($("gain").value);
    if (!Number.isFinite(g)) { status("error: gain: expected a number"); return; }
    change((d) => { d.gain = g; });
  });
  $("undo").addEventListener("click", undo);
  $("redo").addEventListener("click", redo);
  document.addEventListener("keydown", (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.target.tagName === "INPUT") return;
    if (e.key === "z") { e.preventDefault(); undo(); }
    if (e.key === "y") { e.preventDefault(); redo(); }
  });
  $("add-zero").addEventListener("click", () => addRoot("zeros", false));
  $("add-zero-pair").addEventListener("click", () => addRoot("zeros", true));
  $("add-pole").addEventListener("click", () => addRoot("poles", false));
  $("add-pole-pair").addEventListener("click", () => addRoot("poles", true));
  $("reset-view").addEventListener("click", () => { fitView(); drawLocus(); });
  for (const id of ["req-zeta", "req-ts", "req-wn-min", "req-wn-max"]) $(id).addEventListener("change", evaluate);
  $("floquet").addEventListener("click", floquet);
  $("run-start").addEventListener("click", startRun);
  $("run-cancel").addEventListener("click", cancelRun);
  $("export").addEventListener("click", () => exportScenario().catch((e) => status("error: " + e.message)));
  $("load").addEventListener("change", (e) => { if (e.target.files[0]) loadScenario(e.target.files[0]); });
  setupLocusView();
  selectLoop(new URLSearchParams(location.search).get("loop") || r.loops[0].loop);
}

window.addEventListener("error", (e) => { document.body.dataset.status = "error"; status("script error: " + e.message); });
main().catch((e) => { document.body.dataset.status = "error"; status("error: " + e.message); });
