// The page: the chain drawn on its moving plane, omega'(t') plotted live, the phase-I length;
// with ?selftest, the self-test instead (selftest.mjs).
import { load } from "./rollchain.mjs";
import { selftest } from "./selftest.mjs";

const rc = await load("rollchain.wasm");

if (new URLSearchParams(location.search).has("selftest")) {
  const pre = document.getElementById("selftest");
  pre.hidden = false;
  await selftest(rc, "rollchain_golden.wasm", (line) => { pre.textContent += line + "\n"; });
} else {
  start();
}

/** Display scale: radians drawn per unit of the reduced angle theta' (and R per unit of t' of
 * the plane), i.e. the page's v_p^2 / (g R), exaggerated so that the motion is visible. */
const SCALE = 0.6;
/** Tolerance on |omega'| = 1 for the phase-I length (the sign stepper chatters by ~dt a). */
const PATTERN_TOL = 0.02;
/** Plotted time window (t'). */
const WINDOW = 300;
const PLUS = "#2166ac", MINUS = "#d6604d", REST = "#999";
const TRACES = ["#111", "#7b3294", "#1b7837", "#e08214"];
/** Dashes, so that traces that coincide (at omega' = +-1) stay visible under each other. */
const DASHES = [[], [9, 5], [3, 4], [12, 4, 3, 4]];

function start() {
  const ui = Object.fromEntries([...document.querySelectorAll("input, select")].map((e) => [e.id, e]));
  const status = document.getElementById("status");
  const play = document.getElementById("play");
  let chain = null, history = [], playing = true, error = "";

  const params = () => ({
    cylinders: +ui.L.value, mu: +ui.mu.value, muPlane: +ui.muPlane.value, muWall: +ui.muWall.value,
    control: +ui.control.value, compression: +ui.compression.value, amplitude: +ui.amplitude.value,
    angularFrequency: +ui.angularFrequency.value, stepper: +ui.stepper.value, dt: +ui.dt.value,
  });
  const reset = () => {
    error = "";
    history = [];
    try {
      if (chain) chain.reset(params());
      else chain = rc.chain(params());
    } catch (e) {
      error = e.message;
      playing = false;
    }
    record();
    play.textContent = playing ? "Pause" : "Play";
  };
  const record = () => {
    if (!chain || error) return;
    history.push({ t: chain.time, w: chain.omega() });
    while (history.length > 2 && history[history.length - 1].t - history[0].t > WINDOW) history.shift();
  };
  for (const e of Object.values(ui)) if (e.id !== "speed") e.addEventListener("change", reset);
  play.addEventListener("click", () => { playing = !playing && !error; play.textContent = playing ? "Pause" : "Play"; });
  document.getElementById("reset").addEventListener("click", () => { playing = true; reset(); });
  reset();

  const frame = () => {
    if (playing && chain) {
      try {
        chain.step(Math.max(1, +ui.speed.value | 0));
      } catch (e) {
        error = e.message; // the chain is as before the refused step
        playing = false;
        play.textContent = "Play";
      }
      record();
    }
    if (chain) {
      drawChain(document.getElementById("chain"), chain);
      drawPlot(document.getElementById("plot"), history, chain.n);
      const l1 = phaseOne(history.length ? history[history.length - 1].w : []);
      status.innerHTML = `t′ = ${chain.time.toFixed(2)} &nbsp; C(t′) = ${compressionAt(params(), chain.time).toFixed(3)} m g`
        + ` &nbsp; phase I: ${l1.steady ? `L₁ = ${l1.length}` : `transient (leading ω′ ≈ 1: ${l1.length})`}`
        + (error ? ` &nbsp; <span class="error">stopped: ${error}</span>` : "");
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

function compressionAt(p, t) {
  return p.compression + (p.amplitude ? p.amplitude * Math.cos(p.angularFrequency * t) : 0);
}

/** The phase-I length of a steady pattern: omega' = +1 for i <= L1, then -1, +1, ...
 * (within PATTERN_TOL); `steady` false in a transient. */
export function phaseOne(w) {
  const near = (x, s) => Math.abs(x - s) <= PATTERN_TOL;
  let length = 0;
  while (length < w.length && near(w[length], 1)) length++;
  let steady = true;
  for (let k = length; k < w.length; k++) steady &&= near(w[k], (k - length) % 2 === 0 ? -1 : 1);
  return { length, steady };
}

function drawChain(canvas, chain) {
  const g = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, n = chain.n;
  g.clearRect(0, 0, W, H);
  const wall = 14, margin = 60;
  const r = Math.min(34, (W - 2 * margin - 2 * wall) / (2 * n));
  const left = (W - 2 * r * n) / 2, cy = H - 62 - r;
  const omega = chain.omega(), theta = chain.theta(), t = chain.time;
  // the plane, moving to the right at v_p (its marks shift by R t' SCALE)
  const py = cy + r;
  g.fillStyle = "#eee";
  g.fillRect(0, py, W, 22);
  g.strokeStyle = "#bbb";
  const pitch = 24, shift = ((t * SCALE * r) % pitch + pitch) % pitch;
  for (let x = shift - pitch; x < W; x += pitch) {
    g.beginPath(); g.moveTo(x, py + 4); g.lineTo(x + 8, py + 18); g.stroke();
  }
  g.fillStyle = "#555";
  g.font = "13px system-ui, sans-serif";
  g.fillText("plane → vₚ", W - 100, py + 38);
  // the walls
  g.fillStyle = "#666";
  g.fillRect(left - wall, cy - r - 18, wall, 2 * r + 18);
  g.fillRect(left + 2 * r * n, cy - r - 18, wall, 2 * r + 18);
  subscripted(g, "N", "0", left - wall - 28, cy);
  subscripted(g, "N", "L", left + 2 * r * n + wall + 6, cy);
  // the cylinders: colour by sense of rotation, a mark turning with the angle (clockwise for
  // omega' > 0: the bottom moves with the plane)
  for (let i = 0; i < n; i++) {
    const cx = left + r * (2 * i + 1);
    g.beginPath();
    g.arc(cx, cy, r - 0.5, 0, 2 * Math.PI);
    g.fillStyle = omega[i] > 0.05 ? PLUS : omega[i] < -0.05 ? MINUS : REST;
    g.fill();
    if (r >= 3) {
      const a = theta[i] * SCALE - Math.PI / 2;
      g.strokeStyle = "#fff";
      g.lineWidth = Math.max(1, r / 8);
      g.beginPath(); g.moveTo(cx, cy); g.lineTo(cx + 0.85 * r * Math.cos(a), cy + 0.85 * r * Math.sin(a)); g.stroke();
      g.lineWidth = 1;
    }
  }
  // legend
  const items = [[PLUS, "ω′ > 0 (turns with the plane)"], [MINUS, "ω′ < 0 (counter-rotates)"], [REST, "|ω′| ≤ 0.05"]];
  let x = 12;
  for (const [c, label] of items) {
    g.fillStyle = c; g.beginPath(); g.arc(x + 7, 18, 7, 0, 2 * Math.PI); g.fill();
    g.fillStyle = "#333"; g.fillText(label, x + 20, 23);
    x += 28 + g.measureText(label).width + 24;
  }
}

function drawPlot(canvas, history, n) {
  const g = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height;
  const m = { l: 78, r: 150, t: 16, b: 46 };
  g.clearRect(0, 0, W, H);
  if (history.length < 2) return;
  const t1 = history[history.length - 1].t, t0 = Math.max(history[0].t, t1 - WINDOW);
  const span = Math.max(t1 - t0, 1e-9);
  const X = (t) => m.l + (W - m.l - m.r) * (t - t0) / span;
  const Y = (w) => m.t + (H - m.t - m.b) * (1.25 - w) / 2.5;
  // axes, grid at omega' = -1, 0, 1
  g.strokeStyle = "#ccc"; g.fillStyle = "#333"; g.font = "13px system-ui, sans-serif";
  for (const w of [-1, -0.5, 0, 0.5, 1]) {
    g.beginPath(); g.moveTo(m.l, Y(w)); g.lineTo(W - m.r, Y(w)); g.stroke();
    g.fillText(w.toFixed(1), m.l - 34, Y(w) + 4);
  }
  const step = niceStep(span / 6);
  for (let t = Math.ceil(t0 / step) * step; t <= t1; t += step) {
    g.beginPath(); g.moveTo(X(t), m.t); g.lineTo(X(t), H - m.b); g.stroke();
    g.fillText(String(+t.toFixed(2)), X(t) - 10, H - m.b + 16);
  }
  g.strokeStyle = "#333";
  g.strokeRect(m.l, m.t, W - m.l - m.r, H - m.t - m.b);
  g.fillText("t′ = t g / vₚ", (W - m.r + m.l) / 2 - 40, H - 8);
  g.save(); g.translate(20, (H - m.b + m.t) / 2 + 60); g.rotate(-Math.PI / 2);
  g.fillText("ω′ᵢ = ωᵢ R / vₚ", 0, 0); g.restore();
  // traces of cylinders 1, 2, n/2, n (the distinct ones)
  const picks = [...new Set([1, 2, Math.ceil(n / 2), n])].filter((i) => i >= 1 && i <= n);
  picks.forEach((i, k) => {
    g.strokeStyle = TRACES[k % TRACES.length];
    g.setLineDash(DASHES[k % DASHES.length]);
    g.lineWidth = 2.6 - 0.5 * k;
    g.beginPath();
    history.forEach((h, j) => {
      if (h.t < t0) return;
      const w = Math.max(-1.25, Math.min(1.25, h.w[i - 1]));
      if (j === 0) g.moveTo(X(h.t), Y(w)); else g.lineTo(X(h.t), Y(w));
    });
    g.stroke();
    const ly = m.t + 18 + 22 * k;
    g.beginPath(); g.moveTo(W - m.r + 10, ly); g.lineTo(W - m.r + 42, ly); g.stroke();
    g.setLineDash([]);
    g.fillText(`cylinder i = ${i}`, W - m.r + 46, ly + 4);
  });
  g.lineWidth = 1;
}

/** `base` with the subscript `sub`, at (x, y). */
function subscripted(g, base, sub, x, y) {
  g.fillText(base, x, y);
  const w = g.measureText(base).width;
  const font = g.font;
  g.font = "10px system-ui, sans-serif";
  g.fillText(sub, x + w + 1, y + 4);
  g.font = font;
}

function niceStep(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  return [1, 2, 5, 10].map((k) => k * p).find((s) => s >= x);
}
