// Browser test of the demo page in headless Chromium (Debian's /usr/bin/chromium,
// driven by playwright-core), with the page served on 127.0.0.1 by wasm/serve.mjs:
// the page loads without console errors, steps advance, the displayed hash after K
// steps equals the native one for every preset, controls take effect and bad values
// are refused visibly, 3D scenes rotate, the v_x colouring, the preset given by
// name or number, the first plot per scene, the 3D chain drawn in one piece, and
// the screenshot shows particles.
//
//   node wasm/tests/browser.mjs PRESET_HASH_BINARY SCREENSHOT.png [K [SCREENSHOT_STEP]]

import { mkdtempSync, rmSync, mkdirSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { execFileSync } from 'node:child_process';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';
import { serve } from '../serve.mjs';
import { decodePng, encodePngIndexed } from './png.mjs';
import { Sdpd } from '../www/sdpd.js';

const [native, shotPath, kArg] = process.argv.slice(2);
if (!native || !shotPath) {
  console.error('usage: node browser.mjs PRESET_HASH_BINARY SCREENSHOT.png [K [SCREENSHOT_STEP]]');
  process.exit(2);
}
const K = Number(kArg ?? 20);
const SHOT_STEP = Number(process.argv[5] ?? 150);
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';

// The CLI arguments that make each core preset into the page's scene.
const module = await Sdpd.load(readFileSync(new URL('../www/sdpd_wasm.wasm', import.meta.url)));
const presetArgs = Object.fromEntries(module.presets().map((p) => [p.name, p.args]));

function nativeHash(name, steps) {
  const args = [name, String(steps), ...presetArgs[name]];
  const out = execFileSync(native, args, { encoding: 'utf8' });
  const m = out.match(/^state-hash: (0x[0-9a-f]{16})$/m);
  assert.ok(m, `no state-hash line in: ${out}`);
  return m[1];
}

// Pixels of a screenshot that differ from the background colour, and how many
// look like solvent (blue) or beads (orange).
function pixelCounts(png, bg) {
  const { width, height, rgba } = decodePng(png);
  let other = 0;
  let blue = 0;
  let orange = 0;
  for (let p = 0; p < width * height; p++) {
    const [r, g, b] = [rgba[4 * p], rgba[4 * p + 1], rgba[4 * p + 2]];
    if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 30) other++;
    if (b > r + 40 && b > 120) blue++;
    if (r > 200 && g > 90 && g < 200 && b < 120) orange++;
  }
  return { total: width * height, other, blue, orange };
}

function pixelDiff(a, b) {
  const A = decodePng(a);
  const B = decodePng(b);
  assert.equal(A.width, B.width);
  let n = 0;
  for (let p = 0; p < A.width * A.height; p++) {
    let d = 0;
    for (let c = 0; c < 3; c++) d += Math.abs(A.rgba[4 * p + c] - B.rgba[4 * p + c]);
    if (d > 30) n++;
  }
  return n;
}

const server = await serve(0);
const url = `http://127.0.0.1:${server.address().port}/`;
const profile = mkdtempSync(join(tmpdir(), 'sdpd-chromium-'));
const errors = [];
let failures = 0;
let context;

async function check(label, fn) {
  try {
    await fn();
    console.log(`ok   ${label}`);
  } catch (e) {
    failures++;
    console.log(`FAIL ${label}\n     ${String(e.message).split('\n').join('\n     ')}`);
  }
}

try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 960, height: 720 },
    deviceScaleFactor: 1,
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
    ],
  });
  const page = context.pages()[0] ?? (await context.newPage());
  page.setDefaultTimeout(60_000);
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  page.on('response', (r) => {
    if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`);
  });

  const text = async (id) => (await page.textContent(`#${id}`)).trim();
  const stepCount = async () => Number(await text('stepcount'));
  // The readouts are redrawn once per animation frame: a change is on show after
  // the next two frames (the one that may have started, then a whole one).
  const nextFrames = () =>
    page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  const setInput = async (id, value) => {
    await page.fill(`#${id}`, String(value));
    await page.press(`#${id}`, 'Tab');
    await nextFrames();
  };
  const pause = async () => {
    if ((await page.getAttribute('body', 'data-running')) === '1') await page.click('#run');
    await page.waitForSelector('body[data-running="0"]');
  };
  const runTo = async (n) => {
    await page.fill('#runto-n', String(n));
    await page.click('#runto');
    await page.waitForFunction(
      (k) => document.body.dataset.running === '0' && document.getElementById('stepcount').textContent === String(k),
      n,
    );
  };

  await check('page loads and steps advance', async () => {
    await page.goto(url);
    await page.waitForSelector('body[data-ready="1"]');
    const names = await page.$$eval('#preset option', (o) => o.map((x) => x.textContent));
    assert.deepEqual(names, ['rpf-2d', 'chain-3d', 'melt-2d', 'couette-walls']);
    await page.waitForFunction(() => Number(document.getElementById('stepcount').textContent) > 0);
    const s0 = await stepCount();
    await page.waitForFunction((s) => Number(document.getElementById('stepcount').textContent) >= s + 10, s0);
    await page.waitForFunction(() => Number(document.getElementById('sps').textContent) > 0);
    console.log(`     rpf-2d in the page: ${await text('sps')} steps/s`);
    assert.equal(await text('particles'), '1152');
    assert.equal(await text('message'), '');
  });

  for (const [index, name] of ['rpf-2d', 'chain-3d', 'melt-2d', 'couette-walls'].entries()) {
    await check(`${name}: displayed hash after ${K} steps equals native`, async () => {
      await page.selectOption('#preset', String(index));
      await pause();
      await page.click('#reset');
      await page.waitForFunction(() => document.getElementById('stepcount').textContent === '0');
      await runTo(K);
      const shown = await text('hash');
      const nat = nativeHash(name, K);
      console.log(`     page ${shown} native ${nat}`);
      assert.equal(shown, nat);
      assert.equal(await text('message'), '');
    });
  }

  await check('single step advances by one', async () => {
    const s = await stepCount();
    await page.click('#step');
    await page.waitForFunction((k) => document.getElementById('stepcount').textContent === String(k), s + 1);
  });

  await check('temperature control takes effect (kinetic T and hash)', async () => {
    await page.selectOption('#preset', '0');
    await pause();
    const t1 = Number(await text('temp'));
    assert.ok(Math.abs(t1 - 1) < 0.15, `kinetic T ${t1} at kT = 1`);
    await setInput('kt', 3);
    assert.equal(await text('message'), '');
    await page.click('#reset');
    await page.waitForFunction(() => document.getElementById('stepcount').textContent === '0');
    const t3 = Number(await text('temp'));
    console.log(`     kinetic T ${t1} at kT = 1, ${t3} at kT = 3`);
    assert.ok(Math.abs(t3 - 3) < 0.45, `kinetic T ${t3} at kT = 3`);
    await runTo(K);
    assert.notEqual(await text('hash'), nativeHash('rpf-2d', K));
  });

  await check('a bad value is refused with a visible message; the page keeps running', async () => {
    await setInput('kt', -1);
    const msg = await text('message');
    console.log(`     message: ${msg}`);
    assert.match(msg, /kt = -1 is out of range/);
    assert.equal(await page.inputValue('#kt'), '3');
    await setInput('dtfrac', 7);
    assert.match(await text('message'), /dt fraction = 7 is out of range/);
    const s = await stepCount();
    await page.click('#run');
    await page.waitForFunction((k) => Number(document.getElementById('stepcount').textContent) > k + 5, s);
    await pause();
  });

  await check('chain length control rebuilds the scene', async () => {
    await setInput('beads', 20);
    assert.equal(await text('message'), '');
    assert.equal(await text('chains'), '16 x 20');
    assert.equal(await text('stepcount'), '0');
    await setInput('beads', 500);
    assert.match(await text('message'), /chains need/);
    assert.equal(await text('chains'), '16 x 20');
  });

  await check('3D scene rotates with a mouse drag', async () => {
    await page.selectOption('#preset', '1');
    await pause();
    const view = page.locator('#view');
    const a = await view.screenshot();
    const box = await view.boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 40, { steps: 6 });
    await page.mouse.up();
    const b = await view.screenshot();
    const moved = pixelDiff(a, b);
    console.log(`     ${moved} pixels changed by the drag`);
    assert.ok(moved > 1000, `only ${moved} pixels changed`);
    const c = pixelCounts(b, [0x0f, 0x14, 0x20]);
    assert.ok(c.orange > 50, `only ${c.orange} bead pixels in 3D`);
  });

  await check('chain-3d: 1000 particles, the CLI line names the smaller box', async () => {
    await page.selectOption('#preset', '1');
    await pause();
    assert.equal(await text('particles'), '1000');
    assert.match(await text('cli'), /^sdpd run chain-3d --set box\.n=\[10,10,10\] --steps \d+ --print-hash$/);
    await page.click('#run');
    await page.waitForFunction(() => Number(document.getElementById('sps').textContent) > 0);
    await page.waitForTimeout(2500);
    console.log(`     chain-3d in the page: ${await text('sps')} steps/s`);
    await pause();
  });

  await check('chain-3d: the chain is drawn in one piece around its centre of mass', async () => {
    await page.click('#reset');
    await runTo(400);
    const { chains, box } = await page.evaluate(() => ({
      chains: window.demo.chains.map((c) => Array.from(c)),
      box: window.demo.box,
    }));
    assert.equal(chains.length, 1);
    const ch = chains[0];
    assert.equal(ch.length, 3 * 16);
    let worst = 0;
    for (let k = 3; k < ch.length; k += 3) {
      const d = Math.hypot(ch[k] - ch[k - 3], ch[k + 1] - ch[k - 2], ch[k + 2] - ch[k - 1]);
      worst = Math.max(worst, d);
    }
    console.log(`     longest drawn bond ${worst.toFixed(3)} (box ${box[0]})`);
    assert.ok(worst < box[0] / 2, `drawn bond ${worst} longer than half the box`);
    for (let a = 0; a < 3; a++) {
      let com = 0;
      for (let k = a; k < ch.length; k += 3) com += ch[k] / 16;
      assert.ok(com >= 0 && com < box[a], `centre of mass ${com} outside the box on axis ${a}`);
    }
  });

  await check('the first plot: velocity profile of a driven flow, R_e without', async () => {
    for (const [index, want] of [[0, 'profile'], [3, 'profile'], [1, 'end-to-end'], [2, 'end-to-end']]) {
      await page.selectOption('#preset', String(index));
      await pause();
      await nextFrames();
      assert.equal(await page.getAttribute('#plot-profile', 'data-plot'), want, `preset ${index}`);
    }
    assert.match(await text('plot1-title'), /end-to-end/);
    await page.selectOption('#preset', '0');
    await nextFrames();
    assert.match(await text('plot1-title'), /velocity profile/);
  });

  await check('the temperature plot and readout are the peculiar temperature', async () => {
    await pause();
    await runTo(200);
    assert.match(await page.textContent('.plots'), /peculiar temperature per axis/);
    const t = (await text('ptemp-axes')).split(',').map(Number);
    assert.equal(t.length, 2);
    for (const x of t) assert.ok(Math.abs(x - 1) < 0.2, `peculiar T ${t} at kT = 1`);
  });

  await check('colour by v_x: the toggle changes the colours', async () => {
    await pause();
    const view = page.locator('#view');
    const a = await view.screenshot();
    await page.check('#color-vx');
    await nextFrames();
    const b = await view.screenshot();
    const red = (png) => {
      const { width, height, rgba } = decodePng(png);
      let n = 0;
      for (let p = 0; p < width * height; p++) {
        // Red, not orange (the beads): g and b alike, well below r.
        const [r, g, b] = [rgba[4 * p], rgba[4 * p + 1], rgba[4 * p + 2]];
        if (r > g + 50 && Math.abs(g - b) < 30) n++;
      }
      return n;
    };
    const changed = pixelDiff(a, b);
    const scale = await page.evaluate(() => window.demo.vxScale);
    console.log(`     ${changed} pixels changed, red pixels ${red(a)} -> ${red(b)}, scale +-${scale.toFixed(2)}`);
    assert.ok(changed > 1000, `only ${changed} pixels changed`);
    assert.ok(red(b) > red(a) + 200, 'no particles coloured by positive v_x');
    assert.ok(scale > 0);
    await page.uncheck('#color-vx');
    await nextFrames();
    assert.ok(pixelDiff(a, await view.screenshot()) < 200, 'unchecking does not restore the colours');
  });

  await check('the preset is taken by name or by number (drop-down and URL)', async () => {
    await page.selectOption('#preset', { label: 'melt-2d' });
    assert.equal(await page.inputValue('#preset'), '2');
    await page.selectOption('#preset', '1');
    await nextFrames();
    assert.equal(await text('particles'), '1000');
    for (const [q, index] of [['chain-3d', '1'], ['1', '1'], ['melt-2d', '2'], ['2', '2'], ['rpf-2d', '0']]) {
      await page.goto(`${url}?preset=${q}&paused=1`);
      await page.waitForSelector('body[data-ready="1"]');
      assert.equal(await page.inputValue('#preset'), index, `?preset=${q}`);
      assert.equal(await text('message'), '', `?preset=${q}`);
    }
    await page.goto(`${url}?preset=7&paused=1`);
    await page.waitForSelector('body[data-ready="1"]');
    assert.match(await text('message'), /preset = 7 is unknown: allowed rpf-2d \(0\), chain-3d \(1\), melt-2d \(2\), couette-walls \(3\)/);
    await page.goto(`${url}?paused=1`);
    await page.waitForSelector('body[data-ready="1"]');
  });

  await check('screenshot shows particles', async () => {
    await page.selectOption('#preset', '0');
    await pause();
    await page.click('#reset');
    await runTo(SHOT_STEP);
    // The README's caption names this step and hash (tests/ci/suite-docs.sh checks
    // it against the CLI).
    const shown = await text('hash');
    console.log(`     rpf-2d at step ${SHOT_STEP}: ${shown}`);
    assert.equal(shown, nativeHash('rpf-2d', SHOT_STEP));
    const c = pixelCounts(await page.locator('#view').screenshot(), [0x0f, 0x14, 0x20]);
    console.log(`     canvas: ${c.other} of ${c.total} pixels not background, ${c.blue} solvent, ${c.orange} bead`);
    assert.ok(c.other > 0.03 * c.total, 'canvas mostly blank');
    assert.ok(c.blue > 0.01 * c.total, 'too little solvent drawn');
    assert.ok(c.orange > 0.003 * c.total, 'too few beads drawn');
    // The kept screenshot colours by v_x, so that it shows the flow.
    await page.check('#color-vx');
    await nextFrames();
    mkdirSync(dirname(shotPath), { recursive: true });
    writeFileSync(shotPath, encodePngIndexed(decodePng(await page.screenshot({ fullPage: true }))));
    console.log(`     screenshot: ${shotPath}`);
  });

  await check('no console errors', async () => {
    assert.deepEqual(errors, []);
  });
} catch (e) {
  failures++;
  console.log(`FAIL browser test: ${e.stack || e}`);
} finally {
  if (context) await context.close();
  server.close();
  rmSync(profile, { recursive: true, force: true });
}

if (failures > 0) {
  console.log(`${failures} browser check(s) failed`);
  process.exit(1);
}
console.log('all browser checks passed');
