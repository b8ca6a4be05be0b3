// rollchain in the browser: the C interface (hosts/ffi/include/rollchain.h) compiled for
// wasm32-unknown-unknown (no imports), wrapped in a `Chain` class.
//
//   import { load } from "./rollchain.mjs";
//   const rc = await load("rollchain.wasm");
//   const chain = rc.chain({ cylinders: 16, mu: 0.4, muPlane: 0.3, compression: 6 });
//   chain.step(1000);
//   chain.omega(); // Float64Array of omega'_i = omega_i R / v_p, i = 1..n
//
// Units are the kernel's reduced ones: angular velocities omega' = omega R / v_p, time
// t' = t g / v_p, forces in units of m g, angles theta' (times v_p^2 / (g R) for radians).
// The module has no allocator: each chain's storage (and its output buffer) is taken from
// fresh pages of the module's memory, once, and reused by `reset`.

export const TOTAL = 0; // control N_0 + N_L = C
export const LEFT = 1; // control N_0 = C
export const SIGN = 0; // the paper's explicit sign-ansatz step
export const IMPLICIT = 1; // the stick-capturing implicit step

/** A failed call: `code` (negative, see rollchain.h), its message, and the details the chain
 * recorded (`value`: the refused parameter or the negative force; `index`; `time` t'). */
export class RollchainError extends Error {
  constructor(code, message, detail) {
    super(`${message} (code ${code}${detail ? `, value ${detail.value}, index ${detail.index}, t' = ${detail.time}` : ""})`);
    this.code = code;
    Object.assign(this, detail || {});
  }
}

/** Loads the module from `url` (or from bytes) and returns its interface. */
export async function load(source) {
  const bytes = source instanceof ArrayBuffer || ArrayBuffer.isView(source)
    ? source
    : await (await fetch(source)).arrayBuffer();
  const { instance } = await WebAssembly.instantiate(bytes, {});
  return new Rollchain(instance.exports);
}

class Rollchain {
  constructor(exports) {
    this.x = exports;
    this.capacity = exports.rollchain_capacity();
    this.size = Number(exports.rollchain_chain_size());
    this.align = Number(exports.rollchain_chain_align());
  }

  /** Bytes of fresh memory (aligned to 16), past everything the module uses. */
  take(bytes) {
    const memory = this.x.memory;
    const start = memory.buffer.byteLength;
    memory.grow(Math.ceil((bytes + 16) / 65536));
    return start; // a page boundary: aligned
  }

  /** The static message of `code`. */
  message(code) {
    const ptr = this.x.rollchain_error_message(code);
    const mem = new Uint8Array(this.x.memory.buffer);
    let end = ptr;
    while (mem[end] !== 0) end++;
    return new TextDecoder().decode(mem.subarray(ptr, end));
  }

  /** A new chain (see `Chain.reset` for the parameters). */
  chain(params) {
    return new Chain(this, params);
  }
}

/** One chain in its own storage. */
export class Chain {
  constructor(rc, params) {
    this.rc = rc;
    this.ptr = rc.take(rc.size + 8 * rc.capacity + 32);
    this.out = this.ptr + Math.ceil(rc.size / 16) * 16;
    this.scratch = this.out + 8 * rc.capacity; // value (f64), index (u32), time (f64)
    this.reset(params);
  }

  /** (Re)initialises the chain at rest at t' = 0: `cylinders` (1..capacity), `mu` (between
   * cylinders), `muPlane` (mu', on the plane), `muWall` (mu'', at the walls), `control`
   * (TOTAL or LEFT), `compression` C (m g), `dt` (dt' > 0), `stepper` (SIGN or IMPLICIT),
   * and the drive C + `amplitude` cos(`angularFrequency` t'). Throws a RollchainError. */
  reset({
    cylinders = 16, mu = 0.4, muPlane = 0.3, muWall = 0, control = TOTAL, compression = 6,
    dt = 0.01, stepper = IMPLICIT, amplitude = 0, angularFrequency = 0,
  } = {}) {
    const x = this.rc.x;
    this.check(x.rollchain_chain_init(this.ptr, cylinders, mu, muPlane, muWall, control,
      compression, dt, stepper));
    this.check(x.rollchain_chain_drive(this.ptr, amplitude, angularFrequency));
    this.n = x.rollchain_chain_cylinders(this.ptr);
  }

  check(code) {
    if (code === 0) return;
    const x = this.rc.x;
    const s = this.scratch;
    const last = x.rollchain_chain_last_error(this.ptr, s, s + 8, s + 16);
    const view = new DataView(x.memory.buffer);
    const detail = last === code
      ? { value: view.getFloat64(s, true), index: view.getUint32(s + 8, true), time: view.getFloat64(s + 16, true) }
      : null;
    throw new RollchainError(code, this.rc.message(code), detail);
  }

  /** `steps` steps (stops at the first that fails, which throws; the chain is then as before
   * that step). */
  step(steps = 1) {
    this.check(this.rc.x.rollchain_chain_step(this.ptr, BigInt(steps)));
  }

  read(f) {
    this.check(f(this.ptr, this.out, this.rc.capacity));
    return new Float64Array(this.rc.x.memory.buffer, this.out, this.n).slice();
  }

  /** omega'_i, i = 1..n (a copy). */
  omega() {
    return this.read(this.rc.x.rollchain_chain_omega);
  }

  /** theta'_i, i = 1..n (a copy). */
  theta() {
    return this.read(this.rc.x.rollchain_chain_theta);
  }

  /** The reduced time t'. */
  get time() {
    return this.rc.x.rollchain_chain_time(this.ptr);
  }
}

/** FNV-1a over the bytes of f64 values (little-endian), the digest of rollchain-golden:
 * the 64-bit state in two 32-bit halves (prime 2^40 + 0x1b3), `value` as a BigInt. */
export class Fnv {
  constructor() {
    this.hi = 0xcbf29ce4;
    this.lo = 0x84222325;
  }

  add(values) {
    const bytes = new Uint8Array(values.buffer, values.byteOffset, values.byteLength);
    let { hi, lo } = this;
    for (let k = 0; k < bytes.length; k++) {
      lo = (lo ^ bytes[k]) >>> 0;
      const p = lo * 0x1b3; // < 2^41: exact
      const carry = Math.floor(p / 4294967296);
      hi = (Math.imul(hi, 0x1b3) + carry + (lo << 8)) >>> 0;
      lo = (p - carry * 4294967296) >>> 0;
    }
    this.hi = hi;
    this.lo = lo;
  }

  get value() {
    return (BigInt(this.hi) << 32n) | BigInt(this.lo);
  }
}
