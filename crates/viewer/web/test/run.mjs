// The browser build of the viewer, driven in headless Chromium as a user would: the page loads
// with no console error, Fracture mode draws a pattern and dragging the branch-angle slider
// changes it, Blast mode simulates the default window to the bytes the native bake writes and
// its timeline plays. Screenshots of each step go to OUT (kept as CI artifacts).
//
// Usage: node run.mjs DIST NATIVE_WINDOW_GLB OUT
//   DIST: the folder crates/viewer/web/build wrote; NATIVE_WINDOW_GLB: `bake --scene window`'s
//   .glb; OUT: a folder for the screenshots. Chromium: /usr/bin/chromium (or $CHROMIUM).
import { chromium } from "playwright-core";
import { PNG } from "pngjs";
import http from "node:http";
import fs from "node:fs";
import path from "node:path";

const [dist, nativeGlb, out] = process.argv.slice(2);
if (!dist || !nativeGlb || !out) {
  console.error("usage: node run.mjs DIST NATIVE_WINDOW_GLB OUT");
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });

// FNV-1a, 64 bits: the digest the page prints of its simulated .glb.
function fnv1a64(bytes) {
  let h = 0xcbf29ce484222325n;
  for (const b of bytes) {
    h ^= BigInt(b);
    h = (h * 0x100000001b3n) & 0xffffffffffffffffn;
  }
  return "0x" + h.toString(16).padStart(16, "0");
}

// A static server for DIST, with the MIME types the browser insists on.
const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm" };
const server = http.createServer((req, res) => {
  const file = path.join(dist, decodeURIComponent(new URL(req.url, "http://x").pathname));
  const target = file.endsWith(path.sep) ? path.join(file, "index.html") : file;
  fs.readFile(target, (err, data) => {
    if (err) {
      res.writeHead(404);
      res.end();
      return;
    }
    res.writeHead(200, { "content-type": types[path.extname(target)] || "application/octet-stream" });
    res.end(data);
  });
});
await new Promise((r) => server.listen(0, "127.0.0.1", r));
const base = `http://127.0.0.1:${server.address().port}/`;

const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: [
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-quic",
    // WebGL2 on the CPU (SwiftShader): no GPU here.
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
  ],
});

// Opens the viewer in MODE; returns the page, its console lines and the load-to-first-frame time.
async function open(mode) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const lines = [];
  const errors = [];
  page.on("console", (m) => {
    lines.push(m.text());
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(`${base}?log=1&mode=${mode}`);
  await waitFor(lines, (l) => l === "viewer: first frame", 60_000, "the first frame");
  return { page, lines, errors, firstFrame: (Date.now() - t0) / 1000 };
}

async function waitFor(lines, test, ms, what) {
  const end = Date.now() + ms;
  for (;;) {
    const hit = lines.find(test);
    if (hit) return hit;
    if (Date.now() > end) throw new Error(`timed out after ${ms / 1000} s waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

// The newest logged rectangle of widget NAME, in CSS pixels (the page's scale is 1).
function widget(lines, name) {
  const re = new RegExp(`^viewer: widget ${name} at x=(\\d+) y=(\\d+) w=(\\d+) h=(\\d+) px$`);
  const hit = [...lines].reverse().map((l) => l.match(re)).find(Boolean);
  if (!hit) throw new Error(`the page logged no widget ${name}`);
  const [x, y, w, h] = hit.slice(1).map(Number);
  return { x, y, w, h, cx: x + w / 2, cy: y + h / 2 };
}

// Screenshots the page (or CLIP of it) to OUT/NAME.png and decodes it.
async function shot(page, name, clip) {
  const file = path.join(out, `${name}.png`);
  await page.screenshot({ path: file, clip });
  return PNG.sync.read(fs.readFileSync(file));
}

// The fraction of pixels that differ by more than 8 of 255 in some channel.
function changed(a, b) {
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    for (let c = 0; c < 3; c++) {
      if (Math.abs(a.data[i + c] - b.data[i + c]) > 8) {
        n++;
        break;
      }
    }
  }
  return n / (a.data.length / 4);
}

try {
  // Fracture mode: a pattern, then another one after dragging the branch-angle slider.
  const f = await open("fracture");
  console.log(`FIRST FRAME: ${f.firstFrame.toFixed(2)} s from load to the first drawn frame`);
  check(f.firstFrame <= 5, `the first frame within 5 s (${f.firstFrame.toFixed(2)} s)`);
  await waitFor(f.lines, (l) => l.startsWith("viewer: pattern "), 60_000, "a grown pattern");
  await new Promise((r) => setTimeout(r, 500));
  const before = await shot(f.page, "web-fracture");
  const slider = widget(f.lines, "branch-angle");
  const grown = f.lines.filter((l) => l.startsWith("viewer: pattern ")).length;
  // egui's slider: its track (egui's default 100 points) at the left, its label after. Drag
  // along the track from a fifth of it to nine tenths.
  await f.page.mouse.move(slider.x + 20, slider.cy);
  await f.page.mouse.down();
  await f.page.mouse.move(slider.x + 90, slider.cy, { steps: 8 });
  await f.page.mouse.up();
  await waitFor(
    f.lines,
    () => f.lines.filter((l) => l.startsWith("viewer: pattern ")).length > grown,
    60_000,
    "the pattern to regrow",
  );
  await new Promise((r) => setTimeout(r, 500));
  const after = await shot(f.page, "web-fracture-moved");
  const moved = changed(before, after);
  check(moved > 0.01, `moving the branch-angle slider changes the pattern (${(moved * 100).toFixed(1)} % of pixels)`);
  check(f.errors.length === 0, `Fracture mode: no console errors ${JSON.stringify(f.errors)}`);
  await f.page.close();

  // Blast mode: Simulate the default window; the same bytes as the native bake; it plays.
  const b = await open("blast");
  await new Promise((r) => setTimeout(r, 500));
  await shot(b.page, "web-blast-still");
  const simulate = widget(b.lines, "Simulate");
  const t0 = Date.now();
  await b.page.mouse.click(simulate.cx, simulate.cy);
  const done = await waitFor(b.lines, (l) => l.startsWith("viewer: simulated glb"), 120_000, "the simulation");
  const seconds = (Date.now() - t0) / 1000;
  const stepping = b.lines.find((l) => l.startsWith("viewer: simulated in ")) || "";
  console.log(`SIMULATE: the window in ${seconds.toFixed(1)} s in the browser (${stepping})`);
  // The aim is 10 s (README, measured on a quiet machine: 9 s). CI's machine is shared and
  // its load doubles the stepping at times (28 s measured), so this fails only where the
  // page would have stalled: above 90 s. The time is printed above either way.
  check(seconds <= 90, `the window simulates within 90 s (${seconds.toFixed(1)} s)`);
  const native = fs.readFileSync(nativeGlb);
  const want = `viewer: simulated glb ${native.length} bytes, fnv1a64 ${fnv1a64(native)}`;
  check(done === want, `the browser's .glb is the native bake's: "${done}" against "${want}"`);
  const view = widget(b.lines, "3D-view");
  const clip = { x: view.x, y: view.y, width: view.w, height: view.h };
  await new Promise((r) => setTimeout(r, 300));
  const early = await shot(b.page, "web-blast-playing", clip);
  await new Promise((r) => setTimeout(r, 2500));
  const later = await shot(b.page, "web-blast-later", clip);
  const played = changed(early, later);
  check(played > 0.01, `the timeline plays: ${(played * 100).toFixed(1)} % of the 3D view changes`);
  await shot(b.page, "web-blast");
  check(b.errors.length === 0, `Blast mode: no console errors ${JSON.stringify(b.errors)}`);
  await b.page.close();
} catch (e) {
  check(false, String(e));
} finally {
  await browser.close();
  server.close();
}
if (failures.length) {
  console.error(`browser test: ${failures.length} failed`);
  process.exit(1);
}
console.log("browser test: all checks passed");
