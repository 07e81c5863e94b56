// A thin JavaScript wrapper over the raw exports of sdpd_wasm.wasm, shared by the
// page (browser) and the tests and benchmark (node). Arrays are typed-array views
// of the wasm memory, made afresh on every call: positions move between two
// buffers at every step, and a view dies when the memory grows.

export const P = {
  kt: 0,
  g: 1,
  eta: 2,
  dtFraction: 3,
  noise: 4,
  kernel: 5,
  normals: 6,
  beads: 7,
  seed: 8,
  dt: 9,
  chains: 10,
};

// Layout of the observables array (mirrors `stat` in wasm/src/lib.rs).
const S = {
  step: 0, time: 1, particles: 2, temperature: 3, temperatureMean: 6, rgRms: 7,
  dt: 8, dtLimit: 9, dtLimitKind: 10, maxStretch: 11, densityMean: 12, chains: 13,
  bonds: 14, dim: 15, box: 16, kineticEnergy: 19, peculiarTemperature: 20, reRms: 23,
  flow: 24, wallKind: 25, len: 26,
};
export const LIMIT_NAMES = ['sound', 'viscous', 'body-force', 'fene'];
export const PROFILE_COLUMNS = 6;

export class SdpdError extends Error {
  constructor(code, message) {
    super(message);
    this.name = 'SdpdError';
    this.code = code;
  }
}

const utf8 = new TextDecoder();

export class Sdpd {
  constructor(instance) {
    this.x = instance.exports;
    this.memory = this.x.memory;
    this.realBytes = this.x.sdpd_real_bytes();
  }

  // Instantiate from bytes (node) or a fetch Response (browser, streaming).
  static async load(source) {
    let result;
    if (typeof Response !== 'undefined' && source instanceof Response) {
      if (WebAssembly.instantiateStreaming) {
        result = await WebAssembly.instantiateStreaming(source, {});
      } else {
        result = await WebAssembly.instantiate(await source.arrayBuffer(), {});
      }
    } else {
      result = await WebAssembly.instantiate(source, {});
    }
    return new Sdpd(result.instance);
  }

  bytes(ptr, len) {
    return new Uint8Array(this.memory.buffer, ptr, len);
  }

  text(len) {
    return utf8.decode(this.bytes(this.x.sdpd_text_ptr(), len));
  }

  message() {
    return utf8.decode(this.bytes(this.x.sdpd_message_ptr(), this.x.sdpd_message_len()));
  }

  check(code) {
    if (code !== 0) throw new SdpdError(code, this.message());
  }

  presets() {
    const out = [];
    for (let i = 0; i < this.x.sdpd_preset_count(); i++) {
      const name = this.text(this.x.sdpd_preset_name(i));
      const about = this.text(this.x.sdpd_preset_about(i));
      // The CLI arguments that make the core preset `name` into this scene.
      const cli = this.text(this.x.sdpd_preset_args(i)).trim();
      out.push({ index: i, name, about, args: cli ? cli.split(' ') : [] });
    }
    return out;
  }

  choices(param) {
    const out = [];
    for (let i = 0; ; i++) {
      const len = this.x.sdpd_choice_name(param, i);
      if (len === 0) return out;
      out.push(this.text(len));
    }
  }

  capacity() {
    const c = (k) => this.x.sdpd_capacity(k);
    return { particles: c(0), cells: c(1), bonds: c(2), chains: c(3) };
  }

  // seed < 0: the preset's own seed.
  init(preset, seed = -1) { this.check(this.x.sdpd_init(preset, seed)); }
  reset() { this.check(this.x.sdpd_reset()); }
  step(n = 1) { this.check(this.x.sdpd_step(n)); }
  set(param, value) { this.check(this.x.sdpd_set(param, Number(value))); }
  get(param) { return this.x.sdpd_get(param); }
  presetIndex() { return this.x.sdpd_preset_index(); }
  stepCount() { return this.x.sdpd_step_count(); }
  len() { return this.x.sdpd_len(); }
  dim() { return this.x.sdpd_dim(); }
  hashHex() { return this.text(this.x.sdpd_hash_hex()); }
  bindingName() { return this.text(this.x.sdpd_binding_name()); }

  reals(ptr, len) {
    return this.realBytes === 8
      ? new Float64Array(this.memory.buffer, ptr, len)
      : new Float32Array(this.memory.buffer, ptr, len);
  }

  // x y z per particle, in increasing id order (valid until the next step).
  positions() { return this.reals(this.x.sdpd_positions_ptr(), 3 * this.len()); }
  velocities() { return this.reals(this.x.sdpd_velocities_ptr(), 3 * this.len()); }
  kinds() { return this.bytes(this.x.sdpd_kinds_ptr(), this.len()); }
  // Particle index pairs.
  bonds() {
    return new Uint32Array(this.memory.buffer, this.x.sdpd_bonds_ptr(), 2 * this.x.sdpd_bond_count());
  }

  observe() {
    const ptr = this.x.sdpd_observe();
    if (ptr === 0) return null;
    const s = new Float64Array(this.memory.buffer, ptr, S.len);
    const chains = s[S.chains];
    return {
      step: s[S.step],
      time: s[S.time],
      particles: s[S.particles],
      temperature: [s[S.temperature], s[S.temperature + 1], s[S.temperature + 2]],
      temperatureMean: s[S.temperatureMean],
      rgRms: s[S.rgRms],
      rg: new Float64Array(this.memory.buffer, this.x.sdpd_rg_ptr(), chains),
      dt: s[S.dt],
      dtLimit: s[S.dtLimit],
      dtLimitName: LIMIT_NAMES[s[S.dtLimitKind]],
      maxStretch: s[S.maxStretch],
      densityMean: s[S.densityMean],
      chains,
      bonds: s[S.bonds],
      dim: s[S.dim],
      box: [s[S.box], s[S.box + 1], s[S.box + 2]],
      kineticEnergy: s[S.kineticEnergy],
      peculiarTemperature: [s[S.peculiarTemperature], s[S.peculiarTemperature + 1], s[S.peculiarTemperature + 2]],
      reRms: s[S.reRms],
      flow: s[S.flow] === 1,
      wallKind: s[S.wallKind],
    };
  }

  // The beads of chain `c`, x y z each, unwrapped around its centre of mass (a
  // copy: valid after the next step).
  chainFirst(c) { return this.x.sdpd_chain_first(c); }

  chainUnwrapped(c) {
    const n = this.x.sdpd_chain_unwrapped(c);
    return new Float64Array(this.memory.buffer, this.x.sdpd_chain_buf_ptr(), 3 * n).slice();
  }

  // PROFILE_COLUMNS numbers per slab: y, mean vx, Newtonian vx, count,
  // density of solvent, density of beads.
  profile(slabs) {
    this.check(this.x.sdpd_profile(slabs));
    return new Float64Array(this.memory.buffer, this.x.sdpd_profile_ptr(), PROFILE_COLUMNS * slabs);
  }
}
