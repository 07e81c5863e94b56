// Node test of the wasm module: K steps of each browser preset must give the same
// state hash as the native core (the preset_hash example), and the controls must
// refuse bad values with a message while the simulation keeps running.
//
//   node wasm/tests/node-hash.mjs WASM PRESET_HASH_BINARY [K]

import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import assert from 'node:assert/strict';
import { Sdpd, SdpdError, P } from '../www/sdpd.js';

const [wasmPath, native, kArg] = process.argv.slice(2);
if (!wasmPath || !native) {
  console.error('usage: node node-hash.mjs WASM PRESET_HASH_BINARY [K]');
  process.exit(2);
}
const K = Number(kArg ?? 20);

let presetArgs = {}; // name -> the CLI arguments of the page's scene

function nativeHash(name, steps, seed) {
  const args = [name, String(steps)];
  if (seed !== undefined) args.push(String(seed));
  args.push(...(presetArgs[name] ?? []));
  const out = execFileSync(native, args, { encoding: 'utf8' });
  const m = out.match(/^state-hash: (0x[0-9a-f]{16})$/m);
  assert.ok(m, `no state-hash line in: ${out}`);
  return m[1];
}

let failures = 0;
function check(label, fn) {
  try {
    fn();
    console.log(`ok   ${label}`);
  } catch (e) {
    failures++;
    console.log(`FAIL ${label}\n     ${e.message.split('\n').join('\n     ')}`);
  }
}

function throwsCode(fn, code, pattern) {
  let err;
  try { fn(); } catch (e) { err = e; }
  assert.ok(err instanceof SdpdError, `expected an SdpdError, got ${err}`);
  assert.equal(err.code, code, `code of "${err.message}"`);
  assert.match(err.message, pattern);
  return err.message;
}

const sim = await Sdpd.load(readFileSync(wasmPath));
const presets = sim.presets();
presetArgs = Object.fromEntries(presets.map((p) => [p.name, p.args]));
assert.deepEqual(presets.map((p) => p.name), ['rpf-2d', 'chain-3d', 'melt-2d', 'couette-walls']);

for (const p of presets) {
  check(`${p.name}: ${K} steps, wasm hash equals native`, () => {
    sim.init(p.index);
    assert.equal(sim.get(P.seed), 1);
    const h0 = sim.hashHex();
    sim.step(K);
    const wasm = sim.hashHex();
    const nat = nativeHash(p.name, K);
    console.log(`     wasm ${wasm} native ${nat} (${sim.len()} particles)`);
    assert.equal(wasm, nat);
    assert.notEqual(wasm, h0, 'the state must change');
    assert.equal(sim.observe().step, K);
  });
}

check('rpf-2d seed 7: wasm hash equals native, differs from seed 1', () => {
  sim.init(0, 7);
  sim.step(K);
  const h = sim.hashHex();
  assert.equal(h, nativeHash('rpf-2d', K, 7));
  assert.notEqual(h, nativeHash('rpf-2d', K));
});

check('reset after a run reproduces the run', () => {
  sim.init(2);
  sim.step(K);
  const first = sim.hashHex();
  sim.step(3);
  sim.reset();
  assert.equal(sim.observe().step, 0);
  sim.step(K);
  assert.equal(sim.hashHex(), first);
});

check('views: positions inside the box, kinds and bonds consistent', () => {
  sim.init(0);
  sim.step(2);
  const n = sim.len();
  const pos = sim.positions();
  const box = sim.observe().box;
  assert.equal(pos.length, 3 * n);
  for (let i = 0; i < n; i++) {
    for (let a = 0; a < 2; a++) assert.ok(pos[3 * i + a] >= 0 && pos[3 * i + a] < box[a]);
    assert.equal(pos[3 * i + 2], 0);
  }
  const kinds = sim.kinds();
  const beads = kinds.reduce((s, k) => s + (k === 1 ? 1 : 0), 0);
  assert.equal(beads, 16 * 10);
  const bonds = sim.bonds();
  assert.equal(bonds.length, 2 * 16 * 9);
  for (let k = 0; k < bonds.length; k++) assert.equal(kinds[bonds[k]], 1);
  const prof = sim.profile(24);
  let count = 0;
  for (let s = 0; s < 24; s++) count += prof[6 * s + 3];
  assert.equal(count, n);
  // The Newtonian profile is antisymmetric about Ly/2 and positive below it.
  assert.ok(prof[6 * 5 + 2] > 0);
  assert.ok(Math.abs(prof[6 * 5 + 2] + prof[6 * 18 + 2]) < 1e-12);
});

check('bad values are refused with a message; the run goes on', () => {
  sim.init(0);
  sim.step(1);
  const before = sim.hashHex();
  console.log('     ' + throwsCode(() => sim.set(P.kt, -1), 2, /kt = -1 is out of range/));
  console.log('     ' + throwsCode(() => sim.set(P.dtFraction, 1.5), 1, /dt fraction = 1.5/));
  console.log('     ' + throwsCode(() => sim.set(P.noise, 9), 1, /noise = 9/));
  console.log('     ' + throwsCode(() => sim.set(P.beads, 100), 3, /chains need/));
  console.log('     ' + throwsCode(() => sim.set(P.seed, 1.5), 1, /seed = 1.5/));
  console.log('     ' + throwsCode(() => sim.init(7), 1, /preset = 7/));
  assert.equal(sim.hashHex(), before, 'a refused change must not touch the state');
  assert.equal(sim.get(P.beads), 10);
  sim.step(1);
  assert.equal(sim.observe().step, 2);
  assert.equal(sim.message(), '');
});

check('controls take effect: kT, viscosity, dt fraction, chain length, kernel', () => {
  sim.init(0);
  sim.set(P.kt, 2);
  sim.reset();
  const t = sim.observe().temperatureMean;
  assert.ok(Math.abs(t - 2) < 0.2, `kinetic temperature ${t} after kT = 2`);
  sim.set(P.eta, 2.5);
  assert.equal(sim.get(P.eta), 2.5);
  sim.set(P.dtFraction, 0.5);
  const o = sim.observe();
  assert.ok(Math.abs(o.dt / o.dtLimit - 0.5) < 1e-12);
  sim.set(P.kernel, 2);
  sim.step(2);
  sim.init(2);
  sim.set(P.beads, 5);
  assert.equal(sim.get(P.chains), 180, 'a melt keeps filling the box');
  assert.equal(sim.bonds().length, 2 * 180 * 4);
  sim.init(1);
  sim.set(P.beads, 40);
  assert.equal(sim.bonds().length, 2 * 39);
});

check('a failing step reports a message and keeps the last good state', () => {
  sim.init(0);
  sim.set(P.g, 1e6);
  const step = sim.observe().step;
  const h = sim.hashHex();
  let err;
  try { sim.step(50); } catch (e) { err = e; }
  assert.ok(err instanceof SdpdError && err.code === 5, `got ${err}`);
  console.log('     ' + err.message);
  const o = sim.observe();
  assert.ok(o.step >= step && o.step < step + 50);
  if (o.step === step) assert.equal(sim.hashHex(), h);
});

if (failures > 0) {
  console.log(`${failures} node check(s) failed`);
  process.exit(1);
}
console.log('all node checks passed');
