// The viewer in a real browser (headless Chromium, driven by playwright-core): percept demo
// --network --view on a short scenario with a fall; the page's own state is checked against
// the master's tracks.jsonl, a fallen person must turn red and a killed node go stale within
// 3 s; then percept view replays 12 people on 8 cameras and the page's work per frame is
// measured; last, the one-process demo --view is paused and sought forward. Writes the
// screenshots (--screenshots DIR; docs/images holds copies) and perf.json. Exit 77: skipped (no Chromium or playwright-core),
// 1: a check failed.
//
// node web/tests/viewer-test.mjs --percept build/bin/percept --out DIR [--screenshots DIR]
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const percept = arg('--percept');
const out = arg('--out');
const shots = arg('--screenshots', out);
if (!percept || !out) { console.error('usage: viewer-test.mjs --percept BIN --out DIR [--screenshots DIR]'); process.exit(2); }

const chromiumPath = [process.env.PERCEPT_CHROMIUM, '/usr/bin/chromium-headless-shell', '/usr/bin/chromium']
  .find((p) => p && fs.existsSync(p));
if (!chromiumPath) {
  console.log('SKIP: no Chromium (apt-get install chromium-headless-shell, or set PERCEPT_CHROMIUM)');
  process.exit(77);
}
let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch {
  console.log('SKIP: playwright-core is not in web/node_modules (run scripts/fetch-web.sh)');
  process.exit(77);
}

fs.rmSync(out, { recursive: true, force: true });
fs.mkdirSync(out, { recursive: true });
fs.mkdirSync(shots, { recursive: true });
const failures = [];
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures.push(what); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer();
    s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
  });
}
async function waitHttp(url, ms) {
  const until = Date.now() + ms;
  while (Date.now() < until) {
    try { const r = await fetch(url); if (r.ok) return true; } catch { /* not up yet */ }
    await sleep(200);
  }
  return false;
}
function start(args, log) {
  const p = spawn(percept, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  const f = fs.createWriteStream(log);
  p.stdout.pipe(f); p.stderr.pipe(f);
  p.exited = new Promise((r) => p.on('exit', (code, signal) => r({ code, signal })));
  return p;
}
async function stop(p, ms = 20000) {
  p.kill('SIGTERM');
  const r = await Promise.race([p.exited, sleep(ms).then(() => null)]);
  if (!r) p.kill('SIGKILL');
  return r;
}

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
const errors = [];
async function open(url) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 820 } });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(url);
  return page;
}
// A screenshot is not blank: its pixels take many values (drawn in the page from the PNG).
async function notBlank(page, file) {
  const png = await page.screenshot({ path: file });
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + b64;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4 * 97) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return seen.size;
  }, png.toString('base64'));
}

let demo = null, replay = null, live = null;
try {
  // ---- 1. the live demo over the network
  const port = await freePort();
  const demoOut = path.join(out, 'demo');
  demo = start(['demo', '--network', '--view', '--listen', `127.0.0.1:${port}`, '--scenario', 'fall-3cam', '--out', demoOut,
                '--quiet'], path.join(out, 'demo.log'));
  const url = `http://127.0.0.1:${port}/`;
  check(await waitHttp(url, 30000), `the master serves the page at ${url}`);
  const page = await open(url);
  await page.waitForFunction(() => window.perceptViewer.connected && window.perceptViewer.state &&
                                   window.perceptViewer.state.tracks.length >= 2, null, { timeout: 45000 });
  check(true, 'the page connected and shows the two people');
  const snaps = [];
  for (let i = 0; i < 8; i++) { snaps.push(await page.evaluate(() => window.perceptViewer.snapshot())); await sleep(400); }

  // A fallen person turns red.
  const fallen = await page.waitForFunction(() => {
    const s = window.perceptViewer.state;
    const t = s && s.tracks.find((x) => x.fallen);
    return t ? t.id : null;
  }, null, { timeout: 30000 }).then((h) => h.jsonValue()).catch(() => null);
  check(fallen !== null, 'a track is flagged fallen');
  if (fallen !== null) {
    await sleep(300);
    const look = await page.evaluate((id) => window.perceptViewer.trackLook(id), fallen);
    check(look && look.color === 'ff2020' && look.label_fallen, `the fallen track ${fallen} is drawn red (${JSON.stringify(look)})`);
    await notBlank(page, path.join(shots, 'viewer-fallen.png'));
  }

  // A killed node goes stale within 3 s.
  const pids = JSON.parse(fs.readFileSync(path.join(demoOut, 'pids.json'), 'utf8'));
  const victim = 'cam2', nodeName = `node-${victim}`;
  process.kill(pids.nodes[victim], 'SIGKILL');
  const killedAt = Date.now();
  const staleAfter = await page.waitForFunction((n) => {
    const v = window.perceptViewer;
    const row = v.state && v.state.nodes.find((x) => x.name === n);
    return row && row.stale && v.nodeRowStale(n) ? true : null;
  }, nodeName, { timeout: 10000, polling: 50 }).then(() => Date.now() - killedAt).catch(() => null);
  check(staleAfter !== null && staleAfter <= 3000, `node ${nodeName} killed: shown stale after ${staleAfter} ms (at most 3000)`);
  const colors = await notBlank(page, path.join(shots, 'viewer.png'));
  check(colors > 20, `the screenshot is not blank (${colors} colours sampled)`);
  await page.close();
  const demoExit = await stop(demo);
  check(demoExit !== null, 'the demo stops on SIGTERM (master and nodes with it)');
  demo = null;

  // The page's tracks are the master's: same stamp, same ids, positions within 1 cm.
  const lines = fs.readFileSync(path.join(demoOut, 'tracks.jsonl'), 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const byStamp = new Map(lines.map((l) => [l.stamp_ns, l]));
  let compared = 0, worst = 0, mismatch = null;
  for (const s of snaps) {
    const l = byStamp.get(s.stamp_ns);
    if (!l) { mismatch = `no tracks.jsonl line at stamp ${s.stamp_ns}`; break; }
    if (l.tracks.length !== s.tracks.length) { mismatch = `${s.tracks.length} tracks on the page, ${l.tracks.length} in tracks.jsonl at ${s.stamp_ns}`; break; }
    for (const t of s.tracks) {
      const m = l.tracks.find((x) => x.id === t.id);
      if (!m) { mismatch = `track ${t.id} is not in tracks.jsonl at ${s.stamp_ns}`; break; }
      worst = Math.max(worst, Math.hypot(m.position[0] - t.position[0], m.position[1] - t.position[1], m.position[2] - t.position[2]));
    }
    compared++;
  }
  check(!mismatch && compared === snaps.length && worst <= 0.01,
        mismatch ? mismatch : `${compared} page states match tracks.jsonl (largest difference ${(worst * 1000).toFixed(3)} mm)`);

  // ---- 2. a replay of 12 people on 8 cameras: the page's work per frame, and play / pause / seek
  const crowd = path.join(out, 'crowd.jsonl');
  fs.writeFileSync(crowd, syntheticCrowd(12, 20, 30));
  const port2 = await freePort();
  const map = writeMap(path.join(out, 'hall'));
  replay = start(['view', '--tracks', crowd, '--scenario', 'crowd-8cam', '--map', map, '--listen', `127.0.0.1:${port2}`,
                  '--duration', '120'],
                 path.join(out, 'view.log'));
  check(await waitHttp(`http://127.0.0.1:${port2}/`, 30000), 'percept view serves the replay');
  const rp = await open(`http://127.0.0.1:${port2}/`);
  await rp.waitForFunction(() => window.perceptViewer.scene && window.perceptViewer.scene.cameras.length === 8 &&
                                 window.perceptViewer.state && window.perceptViewer.state.tracks.length === 12, null, { timeout: 30000 });
  const mapShown = await rp.evaluate(() => window.perceptViewer.mapDrawn && window.perceptViewer.scene.map.width);
  check(mapShown === 240, `the occupancy map is drawn (${mapShown} cells wide, 240 in the file)`);
  await sleep(1000);
  const f0 = await rp.evaluate(() => window.perceptViewer.perf.frames);
  await sleep(5000);
  const perf = await rp.evaluate(() => window.perceptViewer.perfSummary(600));
  perf.frames_in_5s = (await rp.evaluate(() => window.perceptViewer.perf.frames)) - f0;
  perf.people = 12; perf.cameras = 8; perf.chromium = chromiumPath; perf.renderer = 'SwiftShader (software WebGL)';
  fs.writeFileSync(path.join(out, 'perf.json'), JSON.stringify(perf, null, 2) + '\n');
  console.log(`page work per animation frame, 12 people and 8 cameras: mean ${perf.work_mean_ms.toFixed(2)} ms, ` +
              `p95 ${perf.work_p95_ms.toFixed(2)} ms, max ${perf.work_max_ms.toFixed(2)} ms (of which the page's own update ` +
              `mean ${perf.update_mean_ms.toFixed(2)} / p95 ${perf.update_p95_ms.toFixed(2)} ms, three.js's render call ` +
              `mean ${perf.render_mean_ms.toFixed(2)} / p95 ${perf.render_p95_ms.toFixed(2)} ms); ${perf.fps.toFixed(1)} frames/s`);
  check(perf.work_mean_ms < 5, `the page's mean work per frame is under 5 ms (${perf.work_mean_ms.toFixed(2)} ms)`);
  await notBlank(rp, path.join(shots, 'viewer-replay.png'));
  // Pause holds the position, seek moves it, play goes on.
  await rp.evaluate(() => window.perceptViewer.send('pause'));
  await sleep(400);
  const tA = await rp.evaluate(() => window.perceptViewer.state.t);
  await sleep(1000);
  const tB = await rp.evaluate(() => window.perceptViewer.state.t);
  check(Math.abs(tB - tA) < 0.05, `pause holds the replay (t ${tA.toFixed(2)} then ${tB.toFixed(2)} s)`);
  await rp.evaluate(() => window.perceptViewer.send('seek', 12));
  await sleep(400);
  const tC = await rp.evaluate(() => window.perceptViewer.state.t);
  check(Math.abs(tC - 12) < 0.1, `seek moves it (t ${tC.toFixed(2)} s, asked 12)`);
  await rp.evaluate(() => window.perceptViewer.send('play'));
  await sleep(1000);
  const tD = await rp.evaluate(() => window.perceptViewer.state.t);
  check(tD > tC + 0.5, `play goes on (t ${tD.toFixed(2)} s)`);
  await rp.close();
  await stop(replay);
  replay = null;

  // ---- 3. the one-process demo watched live: pause holds the run, seek forward skips ahead
  const port3 = await freePort();
  live = start(['demo', '--view', '--listen', `127.0.0.1:${port3}`, '--view-hold', '0', '--scenario', 'fall-3cam',
                '--out', path.join(out, 'one'), '--snapshots', '0', '--quiet'], path.join(out, 'one.log'));
  check(await waitHttp(`http://127.0.0.1:${port3}/`, 30000), 'percept demo --view serves the page');
  const lp = await open(`http://127.0.0.1:${port3}/`);
  await lp.waitForFunction(() => window.perceptViewer.scene && window.perceptViewer.scene.replay &&
                                 window.perceptViewer.state && window.perceptViewer.state.t > 1, null, { timeout: 30000 });
  await lp.evaluate(() => window.perceptViewer.send('pause'));
  await sleep(500);
  const lA = await lp.evaluate(() => window.perceptViewer.state.t);
  await sleep(1500);
  const lB = await lp.evaluate(() => window.perceptViewer.state.t);
  check(lB - lA < 0.2, `pause holds the live run (t ${lA.toFixed(2)} then ${lB.toFixed(2)} s)`);
  await lp.evaluate(() => window.perceptViewer.send('play'));
  await lp.evaluate(() => window.perceptViewer.send('seek', 9));
  const jumped = await lp.waitForFunction(() => window.perceptViewer.state.t >= 8.5, null, { timeout: 8000 })
    .then(() => true).catch(() => false);
  const lC = await lp.evaluate(() => window.perceptViewer.state.t);
  check(jumped, `seek forward skips ahead in the live run (t ${lC.toFixed(2)} s, asked 9)`);
  await lp.close();
  await stop(live);
  live = null;
  check(errors.length === 0, `no error in the pages${errors.length ? ': ' + errors.slice(0, 3).join(' | ') : ''}`);
} catch (e) {
  check(false, `unexpected: ${e && e.stack ? e.stack : e}`);
} finally {
  if (demo) await stop(demo);
  if (replay) await stop(replay);
  if (live) await stop(live);
  await browser.close();
}
if (failures.length) { console.log(`${failures.length} check(s) failed; logs in ${out}`); process.exit(1); }
console.log('all viewer checks passed');

// A 12 x 10 m hall as a map_server map (5 cm cells): walls around, two pillars, unknown outside.
function writeMap(base) {
  const w = 240, h = 200, px = Buffer.alloc(w * h, 254);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    const wall = x < 2 || y < 2 || x >= w - 2 || y >= h - 2;
    const pillar = (Math.abs(x - 80) < 4 || Math.abs(x - 160) < 4) && Math.abs(y - 100) < 4;
    if (wall || pillar) px[(h - 1 - y) * w + x] = 0;  // PGM rows from the top
  }
  fs.writeFileSync(base + '.pgm', Buffer.concat([Buffer.from(`P5\n${w} ${h}\n255\n`), px]));
  fs.writeFileSync(base + '.yaml', `image: ${path.basename(base)}.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n` +
                                   'negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n');
  return base + '.yaml';
}

// n people walking circles for s seconds at r lines per second, in tracks.jsonl's layout.
function syntheticCrowd(n, s, r) {
  const names = ['nose', 'left_eye', 'right_eye', 'left_ear', 'right_ear', 'left_shoulder', 'right_shoulder', 'left_elbow',
                 'right_elbow', 'left_wrist', 'right_wrist', 'left_hip', 'right_hip', 'left_knee', 'right_knee', 'left_ankle',
                 'right_ankle', 'chest'];
  // Body-frame offsets (lateral, height) of a standing person.
  const body = [[0, 1.6], [-0.03, 1.64], [0.03, 1.64], [-0.07, 1.61], [0.07, 1.61], [-0.2, 1.42], [0.2, 1.42], [-0.25, 1.12],
                [0.25, 1.12], [-0.27, 0.86], [0.27, 0.86], [-0.1, 0.95], [0.1, 0.95], [-0.1, 0.5], [0.1, 0.5], [-0.1, 0.08],
                [0.1, 0.08], [0, 1.42]];
  const out = [];
  for (let k = 0; k < s * r; k++) {
    const t = k / r;
    const tracks = [];
    for (let i = 0; i < n; i++) {
      const cx = 2 + (i % 4) * 2.5, cy = 2 + Math.floor(i / 4) * 2.5, a = t * 0.6 + i;
      const x = cx + 0.8 * Math.cos(a), y = cy + 0.8 * Math.sin(a);
      const hx = -Math.sin(a), hy = Math.cos(a);  // heading; lateral is (hy, -hx)
      const joints = {};
      body.forEach(([lat, z], j) => { joints[names[j]] = [x + lat * hy, y - lat * hx, z]; });
      tracks.push({ id: i + 1, confidence: 1, position: [x, y, 0], velocity: [0.48 * hx, 0.48 * hy, 0], joints });
    }
    out.push(JSON.stringify({ stamp_ns: 1e12 + Math.round(t * 1e9), camera: 'cam0', tracks, people: [] }));
  }
  return out.join('\n') + '\n';
}
