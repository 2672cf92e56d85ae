// Screenshots of a baked .glb in three.js, in headless Chromium (playwright-core, the system's
// chromium): the page index.html at 960×540, posed at each time given.
// Usage: node shoot.mjs FILE.glb OUT_PREFIX [t=name ...] [--eye x,y,z] [--at x,y,z] [--fov deg]
//   e.g. node shoot.mjs out/window.glb ../glass-threejs 0=whole 0.1=flying
// writes ../glass-threejs-whole.png and ../glass-threejs-flying.png. Nothing is fetched from a
// network: this directory (three in node_modules) and the .glb are served from here.
import fs from 'fs';
import http from 'http';
import path from 'path';
import { fileURLToPath } from 'url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const option = (name) => {
  const i = args.indexOf(name);
  return i < 0 ? null : args.splice(i, 2)[1];
};
const view = new URLSearchParams();
for (const name of ['eye', 'at', 'fov']) {
  const v = option(`--${name}`);
  if (v) view.set(name, v);
}
const [glb, prefix, ...shots] = args;
if (!glb || !prefix || shots.length === 0) {
  console.error('usage: node shoot.mjs FILE.glb OUT_PREFIX t=name ... [--eye x,y,z] [--at x,y,z] [--fov deg]');
  process.exit(2);
}

const types = { '.html': 'text/html', '.js': 'text/javascript', '.glb': 'model/gltf-binary' };
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  if (url === '/favicon.ico') {
    res.writeHead(204).end();
    return;
  }
  const file = url === '/scene.glb' ? path.resolve(glb) : path.join(here, path.normalize(url));
  if (url !== '/scene.glb' && !file.startsWith(here)) {
    res.writeHead(403).end();
    return;
  }
  fs.readFile(file, (err, data) => {
    if (err) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, { 'content-type': types[path.extname(file)] || 'application/octet-stream' });
    res.end(data);
  });
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const port = server.address().port;

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--disable-quic', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = await browser.newPage({ viewport: { width: 960, height: 540 } });
  page.on('console', (m) => console.log(`page: ${m.text()}`));
  page.on('pageerror', (e) => { console.error(`page error: ${e}`); process.exitCode = 1; });
  await page.goto(`http://127.0.0.1:${port}/index.html?${view}`);
  await page.waitForFunction(() => window.ready === true, null, { timeout: 120000 });
  console.log('glass materials:', JSON.stringify(await page.evaluate(() => window.glass)));
  for (const shot of shots) {
    const [t, name] = shot.split('=');
    const shown = await page.evaluate((t) => window.show(t), Number(t));
    const out = `${prefix}-${name}.png`;
    await page.locator('canvas').screenshot({ path: out });
    console.log(`t = ${t} s: ${shown.whole} whole pane(s), ${shown.shards} shards shown -> ${out}`);
  }
} finally {
  await browser.close();
  server.close();
}
