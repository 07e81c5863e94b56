// The demo page: runs the sdpd core (sdpd_wasm.wasm) and draws it. Every number
// comes from the core; this file only steps, reads views and draws.

import { Sdpd, P } from './sdpd.js';

const $ = (id) => document.getElementById(id);
const BG = '#0f1420';
const SOLVENT = 'rgba(90, 170, 255, 0.55)';
const SOLVENT_3D = 'rgba(90, 170, 255, 0.12)'; // faded: the chain is what a 3D scene shows
const BEAD = '#ff8a3d';
const WALL = 'rgba(102, 112, 133, 0.9)';
const WALL_3D = 'rgba(102, 112, 133, 0.35)';
const BOND = '#ffc49a';
const FRAME_BUDGET_MS = 12; // stepping time per animation frame
const HISTORY = 600; // points kept in the time plots

let sim = null;
let running = true;
let target = null; // "run to step" target
let stepsPerFrame = 1;
let modified = false; // controls changed since the preset was loaded
let yaw = 0.7;
let pitch = 0.45;
let history = [];
const PROFILE_WINDOW = 100; // frames in the running mean of the profile
let profFrames = []; // recent profiles (mean vx per slab), newest last
let profSlabs = 0;
let lastProfStep = -1;
let rate = { t: 0, step: 0, value: 0 };
// What the last frame drew, for the tests: the chains' bead positions as drawn
// (3D: unwrapped around each chain's centre of mass) and the v_x colour scale.
window.demo = { chains: [], vxScale: 0, box: [0, 0, 0] };

function showError(msg) {
  $('message').textContent = msg;
}

function clearError() {
  $('message').textContent = '';
}

// Run `fn`; a failure becomes the visible message, never an exception that stops the page.
function guarded(fn) {
  try {
    fn();
    return true;
  } catch (e) {
    showError(e.message || String(e));
    return false;
  }
}

window.addEventListener('error', (e) => showError(`internal error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => showError(`internal error: ${e.reason}`));

const numeric = [
  ['kt', P.kt],
  ['g', P.g],
  ['eta', P.eta],
  ['dtfrac', P.dtFraction],
  ['beads', P.beads],
  ['seed', P.seed],
];
// The speed-accuracy preset is the way the noise's normal deviates are made.
const NORMALS_LABELS = {
  ziggurat: 'exact, fast',
  'box-muller': 'exact, slower',
  uniform: 'approximate, fastest',
};
const choices = [
  ['noise', P.noise],
  ['kernel', P.kernel],
  ['normals', P.normals],
];

function refreshControls() {
  const round = (x) => (Number.isFinite(x) ? Number(x.toPrecision(6)) : '');
  for (const [id, p] of numeric) {
    const v = sim.get(p);
    $(id).value = p === P.dtFraction ? Number(v.toFixed(3)) : round(v);
  }
  for (const [id, p] of choices) $(id).value = String(sim.get(p));
  $('preset').value = String(sim.presetIndex());
  $('about').textContent = sim.presets()[sim.presetIndex()].about;
}

function restartAverages() {
  profFrames = [];
  lastProfStep = -1;
}

function restartHistory() {
  history = [];
  restartAverages();
  rate = { t: performance.now(), step: 0, value: 0 };
}

function loadPreset(index, seed = -1) {
  if (guarded(() => sim.init(index, seed))) {
    clearError();
    modified = false;
    restartHistory();
  }
  refreshControls();
}

function setRunning(on) {
  running = on;
  if (!on) target = null;
  $('run').textContent = on ? 'Pause' : 'Run';
  document.body.dataset.running = on ? '1' : '0';
}

function wireControls() {
  const presets = sim.presets();
  for (const p of presets) $('preset').add(new Option(p.name, String(p.index)));
  for (const [id, p] of choices) {
    sim.choices(p).forEach((name, i) => {
      const label = p === P.normals ? `${NORMALS_LABELS[name] ?? ''} (${name})`.trim() : name;
      $(id).add(new Option(label, String(i)));
    });
  }
  $('preset').addEventListener('change', () => loadPreset(Number($('preset').value)));
  for (const [id, p] of numeric) {
    $(id).addEventListener('change', () => {
      const rebuild = p === P.beads || p === P.seed;
      if (guarded(() => sim.set(p, $(id).valueAsNumber))) {
        clearError();
        modified = true;
        if (rebuild) restartHistory();
        else restartAverages();
      }
      refreshControls();
    });
  }
  for (const [id, p] of choices) {
    $(id).addEventListener('change', () => {
      if (guarded(() => sim.set(p, Number($(id).value)))) {
        clearError();
        modified = true;
        restartAverages();
      }
      refreshControls();
    });
  }
  $('run').addEventListener('click', () => {
    target = null;
    setRunning(!running);
  });
  $('step').addEventListener('click', () => {
    setRunning(false);
    if (guarded(() => sim.step(1))) clearError();
  });
  $('reset').addEventListener('click', () => {
    if (guarded(() => sim.reset())) {
      clearError();
      restartHistory();
    }
    refreshControls();
  });
  $('runto').addEventListener('click', () => {
    const n = $('runto-n').valueAsNumber;
    const now = sim.stepCount();
    if (!(Number.isInteger(n) && n >= 0)) {
      showError(`run to step = ${$('runto-n').value} is out of range: allowed an integer >= 0`);
      return;
    }
    if (n <= now) {
      showError(`run to step = ${n} is out of range: allowed a step after the current one (${now}); Reset first`);
      return;
    }
    clearError();
    setRunning(true);
    target = n;
  });
  document.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && !(e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement)) {
      e.preventDefault();
      $('run').click();
    }
  });
  $('show-solvent').addEventListener('change', () => draw());
  $('color-vx').addEventListener('change', () => draw());
  let drag = null;
  const view = $('view');
  view.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY };
    view.setPointerCapture(e.pointerId);
  });
  view.addEventListener('pointermove', (e) => {
    if (!drag) return;
    yaw += (e.clientX - drag.x) * 0.01;
    pitch = Math.max(-1.55, Math.min(1.55, pitch + (e.clientY - drag.y) * 0.01));
    drag = { x: e.clientX, y: e.clientY };
    if (!running) draw();
  });
  const end = () => { drag = null; };
  view.addEventListener('pointerup', end);
  view.addEventListener('pointercancel', end);
}

// ---- stepping ----

function advance() {
  if (!running) return;
  const now = sim.stepCount();
  let n = stepsPerFrame;
  if (target !== null) n = Math.min(n, target - now);
  if (n > 0) {
    const t0 = performance.now();
    const ok = guarded(() => sim.step(n));
    const ms = performance.now() - t0;
    if (!ok) {
      setRunning(false);
      return;
    }
    const perStep = ms / n;
    stepsPerFrame = Math.max(1, Math.min(500, Math.floor(FRAME_BUDGET_MS / Math.max(perStep, 1e-3))));
  }
  if (target !== null && sim.stepCount() >= target) setRunning(false);
}

// ---- readouts and averages ----

function fmt(x, digits = 3) {
  if (!Number.isFinite(x)) return '-';
  if (x !== 0 && (Math.abs(x) >= 1e5 || Math.abs(x) < 1e-3)) return x.toExponential(digits - 1);
  return x.toFixed(digits);
}

function updateReadouts(o) {
  const t = performance.now();
  if (t - rate.t >= 1000) {
    rate.value = ((o.step - rate.step) * 1000) / (t - rate.t);
    rate = { t, step: o.step, value: rate.value };
  }
  if (o.step < rate.step) rate = { t, step: o.step, value: 0 };
  const dim = o.dim;
  $('stepcount').textContent = String(o.step);
  $('time').textContent = fmt(o.time);
  $('sps').textContent = running ? rate.value.toFixed(1) : 'paused';
  $('particles').textContent = String(o.particles);
  $('chains').textContent = `${o.chains} x ${sim.get(P.beads)}`;
  $('temp-axes').textContent = o.temperature.slice(0, dim).map((x) => fmt(x)).join(', ');
  $('temp').textContent = fmt(o.temperatureMean);
  $('ptemp-axes').textContent = o.peculiarTemperature.slice(0, dim).map((x) => fmt(x)).join(', ');
  $('rg').textContent = o.chains > 0 ? fmt(o.rgRms) : '-';
  const ratio = o.dt / o.dtLimit;
  $('dtinfo').textContent = `${fmt(ratio, 2)} (${o.dtLimitName})`;
  $('hash').textContent = sim.hashHex();
  const { name, args } = sim.presets()[sim.presetIndex()];
  $('cli').textContent = `sdpd run ${[name, ...args].join(' ')} --steps ${o.step} --print-hash`;
  $('cli-note').textContent = modified ? 'Controls were changed: that command runs the unchanged preset.' : '';
}

function sample(o) {
  if (history.length && history[history.length - 1].step === o.step) return;
  history.push({ step: o.step, t: o.peculiarTemperature.slice(0, o.dim), rg: o.rgRms, re: o.reRms, kt: sim.get(P.kt) });
  if (history.length > HISTORY) history.shift();
}

function sampleProfile(o) {
  const slabs = Math.max(4, Math.min(64, Math.round(o.box[1] / 2)));
  const prof = sim.profile(slabs);
  if (profSlabs !== slabs) {
    profFrames = [];
    profSlabs = slabs;
  }
  if (o.step !== lastProfStep) {
    const vx = new Float64Array(slabs);
    for (let s = 0; s < slabs; s++) vx[s] = prof[6 * s + 1];
    profFrames.push(vx);
    if (profFrames.length > PROFILE_WINDOW) profFrames.shift();
    lastProfStep = o.step;
  }
  const rows = [];
  for (let s = 0; s < slabs; s++) {
    let sum = 0;
    for (const f of profFrames) sum += f[s];
    rows.push({ y: prof[6 * s], vx: profFrames.length ? sum / profFrames.length : 0, newton: prof[6 * s + 2] });
  }
  return rows;
}

// ---- drawing ----

function fitCanvas(c) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(c.clientWidth * dpr));
  const h = Math.max(1, Math.round(c.clientHeight * dpr));
  if (c.width !== w || c.height !== h) {
    c.width = w;
    c.height = h;
  }
  return dpr;
}

// Draw the scene; `o`: this frame's observables (computed afresh when not given).
function draw(o = sim.observe()) {
  const c = $('view');
  const dpr = fitCanvas(c);
  const ctx = c.getContext('2d');
  const W = c.width;
  const H = c.height;
  ctx.fillStyle = BG;
  ctx.fillRect(0, 0, W, H);
  if (!o) return;
  const n = sim.len();
  const pos = sim.positions();
  const kinds = sim.kinds();
  const bonds = sim.bonds();
  const [lx, ly, lz] = o.box;
  const showSolvent = $('show-solvent').checked;
  const pad = 12 * dpr;
  let project;
  let rot;
  let r;
  if (o.dim === 2) {
    const s = Math.min((W - 2 * pad) / lx, (H - 2 * pad) / ly);
    const ox = (W - s * lx) / 2;
    const oy = (H + s * ly) / 2;
    project = (i) => [ox + s * pos[3 * i], oy - s * pos[3 * i + 1], 1];
    r = 0.22 * s;
    ctx.strokeStyle = '#3a4660';
    ctx.lineWidth = dpr;
    ctx.strokeRect(ox, oy - s * ly, s * lx, s * ly);
  } else {
    const L = Math.max(lx, ly, lz);
    const s = (Math.min(W, H) - 2 * pad) / (1.8 * L);
    const [cy, sy, cp, sp] = [Math.cos(yaw), Math.sin(yaw), Math.cos(pitch), Math.sin(pitch)];
    const D = 3 * L;
    rot = (x, y, z) => {
      x -= lx / 2; y -= ly / 2; z -= lz / 2;
      const x1 = cy * x + sy * z;
      const z1 = -sy * x + cy * z;
      const y2 = cp * y - sp * z1;
      const z2 = sp * y + cp * z1;
      const f = D / (D - z2);
      return [W / 2 + s * f * x1, H / 2 - s * f * y2, f];
    };
    project = (i) => rot(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    r = 0.2 * s;
    ctx.strokeStyle = '#3a4660';
    ctx.lineWidth = dpr;
    ctx.beginPath();
    const corners = [];
    for (let k = 0; k < 8; k++) corners.push(rot(k & 1 ? lx : 0, k & 2 ? ly : 0, k & 4 ? lz : 0));
    for (let a = 0; a < 8; a++) {
      for (const bit of [1, 2, 4]) {
        if (!(a & bit)) {
          ctx.moveTo(corners[a][0], corners[a][1]);
          ctx.lineTo(corners[a | bit][0], corners[a | bit][1]);
        }
      }
    }
    ctx.stroke();
  }
  // Colour by v_x: a diverging scale (blue negative, red positive) over
  // +-2 sqrt(T_x) (the plain kinetic T_x, which includes the flow), in bins so
  // that each colour is one path.
  const byVx = $('color-vx').checked;
  const vel = byVx ? sim.velocities() : null;
  const vxScale = byVx ? 2 * Math.sqrt(Math.max(o.temperature[0], 1e-12)) : 0;
  window.demo.vxScale = vxScale;
  const BINS = 15;
  const binOf = (i) => Math.max(0, Math.min(BINS - 1, Math.floor(((vel[3 * i] / vxScale + 1) / 2) * BINS)));
  const binColor = (b, alpha) => {
    const t = (b + 0.5) / BINS * 2 - 1; // -1 .. 1
    const [r, g, bl] = t < 0
      ? [200 + 170 * t, 200 + 80 * t, 200 - 55 * t]
      : [200 + 55 * t, 200 - 160 * t, 200 - 160 * t];
    return `rgba(${Math.round(r)}, ${Math.round(g)}, ${Math.round(bl)}, ${alpha})`;
  };
  if (showSolvent) {
    const rs = Math.max(1, (o.dim === 2 ? 0.8 : 0.5) * r);
    const alpha = o.dim === 2 ? 0.8 : 0.2;
    const paths = byVx ? Array.from({ length: BINS }, () => new Path2D()) : [new Path2D()];
    for (let i = 0; i < n; i++) {
      if (kinds[i] === 1 || kinds[i] === o.wallKind) continue;
      const [x, y, f] = project(i);
      const path = paths[byVx ? binOf(i) : 0];
      path.moveTo(x + rs * f, y);
      path.arc(x, y, rs * f, 0, 2 * Math.PI);
    }
    paths.forEach((path, b) => {
      ctx.fillStyle = byVx ? binColor(b, alpha) : o.dim === 2 ? SOLVENT : SOLVENT_3D;
      ctx.fill(path);
    });
  }
  // Wall particles (frozen), in grey whatever the colouring: they are not fluid.
  if (o.wallKind >= 0) {
    const rs = Math.max(1, (o.dim === 2 ? 0.8 : 0.5) * r);
    const walls = new Path2D();
    for (let i = 0; i < n; i++) {
      if (kinds[i] !== o.wallKind) continue;
      const [x, y, f] = project(i);
      walls.moveTo(x + rs * f, y);
      walls.arc(x, y, rs * f, 0, 2 * Math.PI);
    }
    ctx.fillStyle = o.dim === 2 ? WALL : WALL_3D;
    ctx.fill(walls);
  }
  // The chains. 2D: beads where they are, bonds that cross a periodic boundary
  // skipped. 3D: each chain unwrapped around its centre of mass (the core's
  // observe::for_each_unwrapped_centred), so it is drawn in one piece, bonds
  // between consecutive beads.
  const drawn = [];
  if (o.dim === 3) {
    for (let c = 0; c < o.chains; c++) drawn.push(sim.chainUnwrapped(c));
  }
  window.demo.chains = drawn;
  window.demo.box = o.box;
  ctx.strokeStyle = BOND;
  ctx.lineWidth = Math.max(1.5, (o.dim === 3 ? 0.45 : 0.25) * r);
  ctx.lineCap = 'round';
  ctx.beginPath();
  if (o.dim === 3) {
    for (const ch of drawn) {
      for (let k = 0; k + 3 < ch.length; k += 3) {
        const pa = rot(ch[k], ch[k + 1], ch[k + 2]);
        const pb = rot(ch[k + 3], ch[k + 4], ch[k + 5]);
        ctx.moveTo(pa[0], pa[1]);
        ctx.lineTo(pb[0], pb[1]);
      }
    }
  } else {
    for (let k = 0; k < bonds.length; k += 2) {
      const a = bonds[k];
      const b = bonds[k + 1];
      if (Math.abs(pos[3 * a] - pos[3 * b]) > lx / 2 || Math.abs(pos[3 * a + 1] - pos[3 * b + 1]) > ly / 2) continue;
      const pa = project(a);
      const pb = project(b);
      ctx.moveTo(pa[0], pa[1]);
      ctx.lineTo(pb[0], pb[1]);
    }
  }
  ctx.stroke();
  const beads = [];
  if (o.dim === 3) {
    drawn.forEach((ch, c) => {
      const first = sim.chainFirst(c);
      for (let k = 0; k < ch.length; k += 3) beads.push([...rot(ch[k], ch[k + 1], ch[k + 2]), first + k / 3]);
    });
    beads.sort((p, q) => p[2] - q[2]);
  } else {
    for (let i = 0; i < n; i++) if (kinds[i] === 1 && kinds[i] !== o.wallKind) beads.push([...project(i), i]);
  }
  ctx.strokeStyle = '#7a3300';
  ctx.lineWidth = Math.max(1, 0.08 * r);
  for (const [x, y, f, i] of beads) {
    ctx.fillStyle = byVx ? binColor(binOf(i), 1) : BEAD;
    ctx.beginPath();
    ctx.arc(x, y, Math.max(1.5, (o.dim === 3 ? 0.8 : 1.2) * r * f), 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
  }
  if (byVx) {
    // Legend: the scale's ends.
    const bw = 10 * dpr;
    for (let b = 0; b < BINS; b++) {
      ctx.fillStyle = binColor(b, 1);
      ctx.fillRect(pad + b * bw, H - pad - 8 * dpr, bw, 8 * dpr);
    }
    ctx.fillStyle = '#cfd4dc';
    ctx.font = `${11 * dpr}px system-ui, sans-serif`;
    ctx.textAlign = 'left';
    ctx.fillText(`v_x from ${fmt(-vxScale, 2)} to ${fmt(vxScale, 2)}`, pad, H - pad - 12 * dpr);
  }
}

// A small line plot. `series`: [{ points: [[x, y]...], color, dash, dots }].
function plot(canvas, series, xlabel, ylabel, { xInteger = false, yRange = null } = {}) {
  const dpr = fitCanvas(canvas);
  const ctx = canvas.getContext('2d');
  const W = canvas.width;
  const H = canvas.height;
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, W, H);
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (const s of series) {
    for (const [x, y] of s.points) {
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      x0 = Math.min(x0, x); x1 = Math.max(x1, x);
      y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
  }
  if (!(x0 <= x1)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  if (x1 - x0 < 1e-12) { x0 -= 0.5; x1 += 0.5; }
  if (y1 - y0 < 1e-12) { y0 -= 0.5; y1 += 0.5; }
  if (yRange) {
    [y0, y1] = yRange;
  } else {
    const my = 0.05 * (y1 - y0);
    y0 -= my; y1 += my;
  }
  const L = 46 * dpr, R = 8 * dpr, T = 8 * dpr, B = 26 * dpr;
  const X = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R);
  const Y = (y) => H - B - ((y - y0) / (y1 - y0)) * (H - T - B);
  ctx.strokeStyle = '#98a2b3';
  ctx.lineWidth = dpr;
  ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.fillStyle = '#475467';
  ctx.font = `${10 * dpr}px system-ui, sans-serif`;
  ctx.textAlign = 'right';
  ctx.fillText(fmt(y1, 2), L - 3 * dpr, T + 9 * dpr);
  ctx.fillText(fmt(y0, 2), L - 3 * dpr, H - B);
  ctx.textAlign = 'left';
  const xl = (x) => (xInteger ? String(Math.round(x)) : fmt(x, 2));
  ctx.fillText(xl(x0), L, H - B + 12 * dpr);
  ctx.textAlign = 'right';
  ctx.fillText(xl(x1), W - R, H - B + 12 * dpr);
  ctx.textAlign = 'center';
  ctx.fillText(xlabel, (L + W - R) / 2, H - 4 * dpr);
  ctx.save();
  ctx.translate(11 * dpr, (T + H - B) / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(ylabel, 0, 0);
  ctx.restore();
  let ly = T + 10 * dpr;
  for (const s of series) {
    ctx.strokeStyle = s.color;
    ctx.fillStyle = s.color;
    ctx.lineWidth = 1.5 * dpr;
    ctx.setLineDash(s.dash ? [5 * dpr, 4 * dpr] : []);
    ctx.beginPath();
    s.points.forEach(([x, y], k) => (k ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
    ctx.stroke();
    if (s.dots) for (const [x, y] of s.points) ctx.fillRect(X(x) - 1.5 * dpr, Y(y) - 1.5 * dpr, 3 * dpr, 3 * dpr);
    ctx.setLineDash([]);
    if (s.label) {
      ctx.textAlign = 'right';
      const w = ctx.measureText(s.label).width;
      ctx.fillStyle = 'rgba(255, 255, 255, 0.85)';
      ctx.fillRect(W - R - 6 * dpr - w, ly - 9 * dpr, w + 4 * dpr, 12 * dpr);
      ctx.fillStyle = s.color;
      ctx.fillText(s.label, W - R - 4 * dpr, ly);
      ly += 12 * dpr;
    }
  }
}

// The first plot: the velocity profile of a driven flow (body force, moving walls
// or shear) against its steady Newtonian profile; without a flow there is no mean
// flow to show (the profile would be auto-scaled noise), so the chains'
// end-to-end distance over time instead.
function drawPlots(rows, o) {
  const canvas = $('plot-profile');
  if (o.flow) {
    canvas.dataset.plot = 'profile';
    $('plot1-title').innerHTML = 'velocity profile v<sub>x</sub>(y)';
    plot(canvas, [
      { points: rows.map((r) => [r.vx, r.y]), color: '#1570ef', dots: true, label: `SDPD, mean of last ${profFrames.length} frames` },
      { points: rows.map((r) => [r.newton, r.y]), color: '#d92d20', dash: true, label: 'Newtonian (analytic)' },
    ], 'v_x', 'y', { yRange: [0, o.box[1]] });
  } else {
    canvas.dataset.plot = 'end-to-end';
    $('plot1-title').innerHTML = 'end-to-end distance R<sub>e</sub> (no driven flow: no flow profile)';
    plot(canvas, [
      { points: o.chains > 0 ? history.map((h) => [h.step, h.re]) : [], color: '#0e9384', label: 'rms over chains' },
    ], 'step', 'R_e', { xInteger: true });
  }
  const colors = ['#1570ef', '#12b76a', '#f79009'];
  const temp = [];
  for (let a = 0; a < o.dim; a++) {
    temp.push({ points: history.map((h) => [h.step, h.t[a]]), color: colors[a], label: `T_${'xyz'[a]} peculiar` });
  }
  temp.push({ points: history.map((h) => [h.step, h.kt]), color: '#667085', dash: true, label: 'kT set' });
  plot($('plot-temp'), temp, 'step', 'kT', { xInteger: true });
  plot($('plot-rg'), [
    { points: o.chains > 0 ? history.map((h) => [h.step, h.rg]) : [], color: '#7a5af8', label: 'rms over chains' },
  ], 'step', 'R_g', { xInteger: true });
}

function frame() {
  try {
    advance();
    const o = sim.observe();
    sample(o);
    const rows = sampleProfile(o);
    updateReadouts(o);
    draw(o);
    drawPlots(rows, o);
  } catch (e) {
    setRunning(false);
    showError(`internal error: ${e.message}`);
  }
  requestAnimationFrame(frame);
}

async function main() {
  try {
    sim = await Sdpd.load(await fetch('sdpd_wasm.wasm'));
  } catch (e) {
    showError(`cannot load sdpd_wasm.wasm (${e.message}); build it with: bash wasm/build.sh`);
    return;
  }
  wireControls();
  const q = new URLSearchParams(location.search);
  const names = sim.presets().map((p) => p.name);
  let index = 0;
  if (q.has('preset')) {
    // A name or its index in the drop-down (whose values are the indices).
    const want = q.get('preset');
    index = /^[0-9]+$/.test(want) ? Number(want) : names.indexOf(want);
    if (!(index >= 0 && index < names.length)) {
      const allowed = names.map((n, i) => `${n} (${i})`).join(', ');
      showError(`preset = ${want} is unknown: allowed ${allowed}`);
      index = 0;
    }
  }
  const seed = q.has('seed') ? Number(q.get('seed')) : -1;
  const msg = $('message').textContent;
  loadPreset(index, seed);
  if (msg && !$('message').textContent) showError(msg);
  setRunning(q.get('paused') !== '1');
  document.body.dataset.ready = '1';
  requestAnimationFrame(frame);
}

main();
