// Prints the digest of every golden case computed by the wasm32 build, `case INDEX DIGEST`:
//   node rollchain-golden/node.mjs target/wasm32-unknown-unknown/release/rollchain_golden.wasm
import { readFileSync } from "node:fs";
const bytes = readFileSync(process.argv[2]);
const { instance } = await WebAssembly.instantiate(bytes, {});
for (let c = 0; c < instance.exports.cases(); c++) {
  console.log(`case ${c} ${BigInt.asUintN(64, instance.exports.digest_case(c))}`);
}
