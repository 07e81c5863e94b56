// Benchmark: steps per second of the wasm module under node against the native
// core (the preset_hash example) for the same preset, measured in one run. The
// two final state hashes must agree.
//
//   node wasm/tests/bench.mjs WASM PRESET_HASH_BINARY [PRESET|all [STEPS]]

import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { Sdpd } from '../www/sdpd.js';

const [wasmPath, native, which = 'all', stepsArg = '200'] = process.argv.slice(2);
if (!wasmPath || !native) {
  console.error('usage: node bench.mjs WASM PRESET_HASH_BINARY [PRESET|all [STEPS]]');
  process.exit(2);
}
const steps = Number(stepsArg);
if (!Number.isInteger(steps) || steps < 1) {
  console.error(`error: steps = ${stepsArg} is out of range: allowed an integer >= 1`);
  process.exit(2);
}
const sim = await Sdpd.load(readFileSync(wasmPath));
const names = sim.presets().map((p) => p.name);
if (which !== 'all' && !names.includes(which)) {
  console.error(`error: preset = ${which} is not a browser preset: allowed all, ${names.join(', ')}`);
  process.exit(2);
}

// Steps per second of the wasm module, stepping one step per call as the page
// does, after a warm-up that lets the engine compile the hot code optimised.
function wasmRun(index) {
  sim.init(index);
  const warm = performance.now();
  while (performance.now() - warm < 1000) sim.step(1);
  sim.init(index);
  const t0 = process.hrtime.bigint();
  for (let k = 0; k < steps; k++) sim.step(1);
  const secs = Number(process.hrtime.bigint() - t0) / 1e9;
  return { rate: steps / secs, hash: sim.hashHex(), n: sim.len() };
}

function nativeRun(name) {
  const args = sim.presets().find((p) => p.name === name).args;
  const out = execFileSync(native, [name, String(steps), ...args], { encoding: 'utf8' });
  return {
    hash: out.match(/^state-hash: (0x[0-9a-f]{16})$/m)?.[1],
    rate: Number(out.match(/^steps\/s: ([0-9.]+)$/m)?.[1]),
  };
}

let bad = 0;
console.log(`${steps} steps per scene; wasm under node ${process.version}, native preset_hash`);
console.log('scene      particles  wasm steps/s  native steps/s  wasm/native  hashes');
for (const [index, name] of names.entries()) {
  if (which !== 'all' && which !== name) continue;
  const w = wasmRun(index);
  const n = nativeRun(name);
  const same = w.hash === n.hash;
  if (!same) bad++;
  console.log(
    `${name.padEnd(10)} ${String(w.n).padStart(9)}  ${w.rate.toFixed(1).padStart(12)}  ` +
      `${n.rate.toFixed(1).padStart(14)}  ${(w.rate / n.rate).toFixed(2).padStart(11)}  ` +
      (same ? `equal ${w.hash}` : `DIFFER wasm ${w.hash} native ${n.hash}`),
  );
}
if (bad) {
  console.error('error: wasm and native hashes differ');
  process.exit(1);
}
