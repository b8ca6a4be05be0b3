// The real-browser test (run by .ci/run after build.sh):
//   node --experimental-websocket hosts/web/browser-test.mjs OUT_DIR
// serves hosts/web on 127.0.0.1 (a port the system picks), starts headless Chromium, loads
// index.html?selftest and prints the self-test's lines (selftest.mjs) once it is done, then
// loads the live page, lets it run and saves a screenshot to OUT_DIR/page.png. Exits 1 if the
// self-test does not finish (3 minutes) or the page reports an exception. Everything it
// starts, it stops.
import { spawn } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { createServer } from "node:http";
import { tmpdir } from "node:os";
import { extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";

const root = fileURLToPath(new URL(".", import.meta.url));
const out = process.argv[2] || ".";
const TYPES = { ".html": "text/html", ".mjs": "text/javascript", ".js": "text/javascript", ".wasm": "application/wasm" };

const server = createServer((req, res) => {
  const path = normalize(decodeURIComponent(new URL(req.url, "http://x").pathname)).replace(/^\/+/, "");
  try {
    const body = readFileSync(join(root, path || "index.html"));
    res.writeHead(200, { "content-type": TYPES[extname(path || ".html")] || "application/octet-stream" });
    res.end(body);
  } catch {
    res.writeHead(404);
    res.end();
  }
});
await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
const base = `http://127.0.0.1:${server.address().port}/`;

const profile = mkdtempSync(join(tmpdir(), "rollchain-chromium-"));
const browser = spawn(process.env.CHROMIUM || "chromium", [
  "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
  "--disable-background-networking", "--disable-extensions", "--no-first-run",
  "--remote-debugging-port=0", `--user-data-dir=${profile}`, "--window-size=1200,1000", "about:blank",
], { stdio: ["ignore", "ignore", "pipe"] });
const exited = new Promise((ok) => browser.on("exit", ok));
let stopped = false;
const stop = async (code) => {
  if (!stopped) {
    stopped = true;
    browser.kill("SIGKILL");
    server.close();
    await Promise.race([exited, new Promise((ok) => setTimeout(ok, 5000))]);
    try {
      rmSync(profile, { recursive: true, force: true, maxRetries: 5, retryDelay: 200 });
    } catch {
      // a profile left in the system's temporary directory is harmless
    }
  }
  process.exit(code);
};
setTimeout(() => { console.error("browser test: timed out"); stop(1); }, 240_000).unref();

const endpoint = await new Promise((ok, fail) => {
  let err = "";
  browser.stderr.on("data", (d) => {
    err += d;
    const m = err.match(/DevTools listening on (ws:\/\/\S+)/);
    if (m) ok(m[1]);
  });
  browser.on("exit", (c) => fail(new Error(`chromium exited (${c}): ${err}`)));
}).catch((e) => { console.error(e.message); stop(1); });

// A minimal DevTools-protocol client over the browser's WebSocket.
const ws = new WebSocket(endpoint);
await new Promise((ok) => ws.addEventListener("open", ok));
let id = 0;
const pending = new Map(), exceptions = [];
ws.addEventListener("message", (ev) => {
  const msg = JSON.parse(ev.data);
  if (msg.id && pending.has(msg.id)) {
    pending.get(msg.id)(msg);
    pending.delete(msg.id);
  } else if (msg.method === "Runtime.exceptionThrown") {
    exceptions.push(msg.params.exceptionDetails);
  }
});
const send = (method, params = {}, sessionId) => new Promise((ok, fail) => {
  const n = ++id;
  pending.set(n, (m) => (m.error ? fail(new Error(`${method}: ${m.error.message}`)) : ok(m.result)));
  ws.send(JSON.stringify({ id: n, method, params, sessionId }));
});
const open = async (url) => {
  const { targetId } = await send("Target.createTarget", { url: "about:blank" });
  const { sessionId } = await send("Target.attachToTarget", { targetId, flatten: true });
  await send("Runtime.enable", {}, sessionId);
  await send("Page.enable", {}, sessionId);
  await send("Page.navigate", { url }, sessionId);
  return sessionId;
};
const evaluate = async (session, expression) =>
  (await send("Runtime.evaluate", { expression, returnByValue: true }, session)).result.value;
const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));

// The self-test.
const test = await open(base + "index.html?selftest");
let text = "";
for (let k = 0; k < 360 && !text.includes("selftest done"); k++) {
  await sleep(500);
  text = (await evaluate(test, "document.getElementById('selftest')?.textContent ?? ''")) || "";
  if (exceptions.length) break;
}
process.stdout.write(text);
if (!text.includes("selftest done") || exceptions.length) {
  console.error("browser test: the self-test did not finish", JSON.stringify(exceptions, null, 1));
  stop(1);
}

// The live page, after a few seconds of running.
const live = await open(base + "index.html");
await sleep(6000);
const status = await evaluate(live, "document.getElementById('status').textContent");
const shot = await send("Page.captureScreenshot", { format: "png", captureBeyondViewport: true }, live);
writeFileSync(join(out, "page.png"), Buffer.from(shot.data, "base64"));
console.log(`page status: ${status}`);
if (exceptions.length || !/t′ = /.test(status) || /stopped/.test(status)) {
  console.error("browser test: the live page failed", JSON.stringify(exceptions, null, 1));
  stop(1);
}
stop(0);
