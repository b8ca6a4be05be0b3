// Prints the digests computed by the wasm32 build, one per line:
//   node host-tests/wasm-digest/digest.mjs target/wasm32-unknown-unknown/release/rollchain_digest.wasm
import { readFileSync } from "node:fs";
const bytes = readFileSync(process.argv[2]);
const { instance } = await WebAssembly.instantiate(bytes, {});
for (let c = 0; c < instance.exports.cases(); c++) {
  console.log(BigInt.asUintN(64, instance.exports.digest_case(c)).toString());
}
