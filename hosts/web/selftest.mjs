// The page's self-test (index.html?selftest): the same bits as the native build, and the
// browser's speed. Each result is one line:
//   digest <case> <value>    the golden cases through the C interface (Case::C_INTERFACE of
//                            rollchain-golden, as hosts/ffi/tests/golden.c runs them)
//   fixed <case> <value>     every golden case (Case::ALL), from rollchain_golden.wasm
//   steps_per_second <stepper> <L> <value>
//   selftest done
// .ci/run compares the digests with the native ones.
import { Fnv, IMPLICIT, LEFT, SIGN, TOTAL } from "./rollchain.mjs";

/** The golden scenes: parameters of each case, as in golden.c. */
export const GOLDEN = [
  { id: 0, steps: 6000, p: { cylinders: 4, mu: 0.4, muPlane: 0.3, muWall: 0, control: TOTAL, compression: 1.4, dt: 0.01, stepper: SIGN } },
  { id: 1, steps: 20000, p: { cylinders: 4, mu: 0.4, muPlane: 0.3, muWall: 0, control: TOTAL, compression: 1.58, amplitude: 0.2, angularFrequency: 0.2, dt: 0.015, stepper: SIGN } },
  { id: 3, steps: 3000, p: { cylinders: 16, mu: 0.1, muPlane: 0.2, muWall: 0.1, control: LEFT, compression: 0.5, dt: 0.01, stepper: SIGN } },
  { id: 4, steps: 20000, p: { cylinders: 4, mu: 0.4, muPlane: 0.3, muWall: 0, control: TOTAL, compression: 1.58, amplitude: 0.2, angularFrequency: 0.2, dt: 0.015, stepper: IMPLICIT } },
];

/** Digest of every state of one golden scene. */
export function golden(rc, { steps, p }) {
  const chain = rc.chain(p);
  const h = new Fnv();
  for (let k = 0; k < steps; k++) {
    chain.step(1);
    h.add(chain.omega());
    h.add(chain.theta());
  }
  return h.value;
}

/** Steps per second of a chain of `cylinders` on the benches' scene (mu = 0.05, mu' = 0.02,
 * total 0.02 L + 0.5, dt' = 0.01), over about `ms` milliseconds. */
export function speed(rc, stepper, cylinders, ms = 1000) {
  const chain = rc.chain({ cylinders, mu: 0.05, muPlane: 0.02, compression: 0.02 * cylinders + 0.5, dt: 0.01, stepper });
  chain.step(2000);
  const batch = stepper === SIGN ? 10000 : 1000;
  let steps = 0;
  const t0 = performance.now();
  while (performance.now() - t0 < ms) {
    chain.step(batch);
    steps += batch;
  }
  return steps / ((performance.now() - t0) / 1000);
}

/** Runs everything, handing each line to `out`. */
export async function selftest(rc, digestUrl, out) {
  for (const scene of GOLDEN) out(`digest ${scene.id} ${golden(rc, scene)}`);
  const bytes = await (await fetch(digestUrl)).arrayBuffer();
  const { instance } = await WebAssembly.instantiate(bytes, {});
  const d = instance.exports;
  for (let c = 0; c < d.cases(); c++) out(`fixed ${c} ${BigInt.asUintN(64, d.digest_case(c))}`);
  for (const [name, stepper] of [["sign", SIGN], ["implicit", IMPLICIT]]) {
    out(`steps_per_second ${name} 16 ${Math.round(speed(rc, stepper, 16))}`);
  }
  out("selftest done");
}
