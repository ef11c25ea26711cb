// percept's live viewer (docs/viewer.md): the scene and state messages of the master's
// WebSocket drawn as a 3D view, a top view and tables. No build step: plain ES modules, three.js
// served by the master from web/node_modules (scripts/fetch-web.sh).
import * as THREE from '/vendor/three.module.js';
import { OrbitControls } from '/vendor/OrbitControls.js';

const FALLEN = 0xff2020;
const TRAIL = 90;  // floor positions kept per track (3 s at 30 Hz)

// Everything the page knows, readable by tests (window.perceptViewer).
const viewer = {
  connected: false, scene: null, state: null, messages: 0, states: 0,
  perf: { frames: 0, work: new Float64Array(600), update: new Float64Array(600), render: new Float64Array(600),
          stamps: new Float64Array(600) },
};
window.perceptViewer = viewer;

const $ = (id) => document.getElementById(id);
const palette = (id) => new THREE.Color().setHSL(((id * 137.508) % 360) / 360, 0.7, 0.58);
const fmt = (v, d = 1) => (v === null || v === undefined ? '–' : Number(v).toFixed(d));

// ---- 3D view
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);  // the world frame is z up, metres
const host = $('view3d');
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
host.prepend(renderer.domElement);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0x15181c);
const camera = new THREE.PerspectiveCamera(50, 1, 0.05, 200);
camera.position.set(-4, -6, 6);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(3, 2.5, 0.8);
scene3.add(new THREE.HemisphereLight(0xffffff, 0x333333, 2.0));
let grid = null;
const cameraGroup = new THREE.Group();
scene3.add(cameraGroup);
const labels = $('labels');

function resize() {
  const w = host.clientWidth, h = host.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

// Camera frustums: the image corners at 0.6 m, in the world (position + R p).
const camLabels = new Map();
function buildCameras(cams) {
  cameraGroup.clear();
  for (const el of camLabels.values()) el.remove();
  camLabels.clear();
  let lo = [0, 0], hi = [1, 1];
  for (const c of cams) {
    const t = c.position, R = c.rotation;
    const world = (p) => new THREE.Vector3(
      t[0] + R[0][0] * p[0] + R[0][1] * p[1] + R[0][2] * p[2],
      t[1] + R[1][0] * p[0] + R[1][1] * p[1] + R[1][2] * p[2],
      t[2] + R[2][0] * p[0] + R[2][1] * p[1] + R[2][2] * p[2]);
    const k = c.intrinsics || { width: 640, height: 480, fx: 525, fy: 525, cx: 320, cy: 240 };
    const d = 0.6;
    const corner = (u, v) => world([(u - k.cx) / k.fx * d, (v - k.cy) / k.fy * d, d]);
    const o = world([0, 0, 0]);
    const cs = [corner(0, 0), corner(k.width, 0), corner(k.width, k.height), corner(0, k.height)];
    const pts = [];
    for (let i = 0; i < 4; i++) pts.push(o, cs[i], cs[i], cs[(i + 1) % 4]);
    const geo = new THREE.BufferGeometry().setFromPoints(pts);
    cameraGroup.add(new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ color: 0x9fb3c8 })));
    const el = document.createElement('div');
    el.className = 'cam-label';
    el.textContent = c.id;
    labels.appendChild(el);
    camLabels.set(c.id, { el, at: o });
    lo = [Math.min(lo[0], t[0]), Math.min(lo[1], t[1])];
    hi = [Math.max(hi[0], t[0]), Math.max(hi[1], t[1])];
  }
  // The floor grid over the cameras' footprint, 1 m cells.
  if (grid) scene3.remove(grid);
  const size = Math.ceil(Math.max(hi[0] - lo[0], hi[1] - lo[1], 4)) + 2;
  grid = new THREE.GridHelper(size, size, 0x4a5360, 0x2a3038);
  grid.rotation.x = Math.PI / 2;
  grid.position.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0);
  scene3.add(grid);
  viewer.bounds = { lo, hi };
  controls.target.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.8);
  camera.position.set(lo[0] - 2, lo[1] - 3.5, Math.max(5, size * 0.8));
  controls.update();
}

// The occupancy map on the floor: occupied cells light, free cells faint, unknown ones clear.
let mapMesh = null, mapImage = null;
function buildMap(m) {
  if (mapMesh) { scene3.remove(mapMesh); mapMesh.geometry.dispose(); mapMesh.material.map.dispose(); mapMesh.material.dispose(); }
  mapMesh = null; mapImage = null; viewer.mapDrawn = false;
  if (!m || m.cells.length !== m.width * m.height) return;
  const rgba = new Uint8Array(m.width * m.height * 4);
  for (let i = 0; i < m.cells.length; i++) {
    const c = m.cells[i];
    const v = c === '#' ? [200, 208, 216, 230] : c === '.' ? [60, 70, 80, 90] : [0, 0, 0, 0];
    rgba.set(v, 4 * i);
  }
  const tex = new THREE.DataTexture(rgba, m.width, m.height, THREE.RGBAFormat);
  tex.magFilter = THREE.NearestFilter;
  tex.needsUpdate = true;
  const w = m.width * m.resolution, h = m.height * m.resolution;
  mapMesh = new THREE.Mesh(new THREE.PlaneGeometry(w, h),
                           new THREE.MeshBasicMaterial({ map: tex, transparent: true, depthWrite: false }));
  // The plane's centre, from the origin (cell (0, 0)'s outer corner) and the map's yaw.
  const [ox, oy, yaw] = m.origin, cy = Math.cos(yaw), sy = Math.sin(yaw);
  mapMesh.position.set(ox + cy * w / 2 - sy * h / 2, oy + sy * w / 2 + cy * h / 2, 0.001);
  mapMesh.rotation.z = yaw;
  scene3.add(mapMesh);
  // The same image for the top view (drawn rotated and scaled there).
  mapImage = document.createElement('canvas');
  mapImage.width = m.width; mapImage.height = m.height;
  const id = new ImageData(new Uint8ClampedArray(rgba.buffer), m.width, m.height);
  mapImage.getContext('2d').putImageData(id, 0, 0);
  viewer.mapDrawn = true;
}

// Every track's skeleton in three draw calls: all bones in one set of line segments, all joints
// in one set of points, all trails in one set of segments (vertex colours); a label per track.
const MAX_TRACKS = 64, NB = 17, NJ = 18;
function batch(kind, vertices, material) {
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(vertices * 3), 3));
  geo.setAttribute('color', new THREE.BufferAttribute(new Float32Array(vertices * 3), 3));
  geo.setDrawRange(0, 0);
  const obj = new kind(geo, material);
  obj.frustumCulled = false;
  scene3.add(obj);
  return obj;
}
const allBones = batch(THREE.LineSegments, MAX_TRACKS * NB * 2, new THREE.LineBasicMaterial({ vertexColors: true }));
const allJoints = batch(THREE.Points, MAX_TRACKS * NJ, new THREE.PointsMaterial({ vertexColors: true, size: 0.06 }));
const allTrails = batch(THREE.LineSegments, MAX_TRACKS * (TRAIL - 1) * 2,
                        new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.6 }));
const tracks3 = new Map();  // id -> { color, drawn (the colour used now), history, el, head }
function trackObject(id) {
  let o = tracks3.get(id);
  if (o) return o;
  const color = palette(id);
  const el = document.createElement('div');
  el.className = 'label';
  el.style.color = '#' + color.getHexString();
  labels.appendChild(el);
  o = { id, color, drawn: color, el, history: [], head: new THREE.Vector3(), fallen: false };
  tracks3.set(id, o);
  return o;
}
function dropTrack(o) {
  o.el.remove();
  tracks3.delete(o.id);
}
const red = new THREE.Color(FALLEN);

// Applies a state to the 3D objects (called once per new state, from the animation frame).
let applied = null;
function applyState(st) {
  const bones = viewer.scene.bones;
  const bp = allBones.geometry.attributes.position.array, bc = allBones.geometry.attributes.color.array;
  const jp = allJoints.geometry.attributes.position.array, jc = allJoints.geometry.attributes.color.array;
  const tp = allTrails.geometry.attributes.position.array, tc = allTrails.geometry.attributes.color.array;
  let nb = 0, nj = 0, nt = 0;
  const put = (arr, i, p, z) => { arr[3 * i] = p[0]; arr[3 * i + 1] = p[1]; arr[3 * i + 2] = z === undefined ? p[2] : z; };
  const paint = (arr, i, c) => { arr[3 * i] = c.r; arr[3 * i + 1] = c.g; arr[3 * i + 2] = c.b; };
  const seen = new Set();
  for (const t of st.tracks.slice(0, MAX_TRACKS)) {
    const o = trackObject(t.id);
    seen.add(t.id);
    const c = t.fallen ? red : o.color;
    o.drawn = c;
    const J = t.joints;
    let top = null;
    for (let i = 0; i < J.length && i < NJ; i++) {
      if (!J[i]) continue;
      put(jp, nj, J[i]); paint(jc, nj, c); nj++;
      if (!top || J[i][2] > top[2]) top = J[i];
    }
    for (const [a, b] of bones) {
      if (!J[a] || !J[b]) continue;
      put(bp, nb, J[a]); paint(bc, nb, c); nb++;
      put(bp, nb, J[b]); paint(bc, nb, c); nb++;
    }
    // The trail: floor positions, newest last.
    o.history.push(t.position[0], t.position[1]);
    if (o.history.length > 2 * TRAIL) o.history.splice(0, o.history.length - 2 * TRAIL);
    for (let i = 2; i < o.history.length; i += 2) {
      put(tp, nt, [o.history[i - 2], o.history[i - 1]], 0.02); paint(tc, nt, c); nt++;
      put(tp, nt, [o.history[i], o.history[i + 1]], 0.02); paint(tc, nt, c); nt++;
    }
    if (t.fallen !== o.fallen) {
      o.fallen = t.fallen;
      o.el.classList.toggle('fallen', t.fallen);
    }
    const name = t.name ? ` ${t.name}` : (t.stable_id >= 0 ? ` #${t.stable_id}` : '');
    const text = `${t.id}${name}${t.fallen ? ' FALLEN' : ''}`;
    if (o.el.textContent !== text) o.el.textContent = text;
    o.head.set(top ? top[0] : t.position[0], top ? top[1] : t.position[1], (top ? top[2] : 1.7) + 0.15);
  }
  for (const [obj, n] of [[allBones, nb], [allJoints, nj], [allTrails, nt]]) {
    obj.geometry.attributes.position.needsUpdate = true;
    obj.geometry.attributes.color.needsUpdate = true;
    obj.geometry.setDrawRange(0, n);
  }
  for (const o of [...tracks3.values()]) if (!seen.has(o.id)) dropTrack(o);
  applied = st;
}

// Labels follow their 3D anchors.
const v = new THREE.Vector3();
function placeLabel(el, at, w, h) {
  v.copy(at).project(camera);
  const visible = v.z < 1 && v.x > -1.2 && v.x < 1.2 && v.y > -1.2 && v.y < 1.2;
  el.style.display = visible ? '' : 'none';
  if (visible) el.style.transform = `translate(${((v.x + 1) / 2) * w}px, ${((1 - v.y) / 2) * h}px) translate(-50%, -100%)`;
}

// ---- top view (2D canvas): cameras, people tracker, tracks with trails
const top = $('topview');
const g = top.getContext('2d');
function drawTop(st) {
  const W = top.width, H = top.height;
  g.fillStyle = '#111418'; g.fillRect(0, 0, W, H);
  if (!viewer.bounds) return;
  const { lo, hi } = viewer.bounds;
  const pad = 0.6, sx = (W - 20) / (hi[0] - lo[0] + 2 * pad), sy = (H - 20) / (hi[1] - lo[1] + 2 * pad);
  const s = Math.min(sx, sy);
  const X = (x) => 10 + (x - lo[0] + pad) * s, Y = (y) => H - 10 - (y - lo[1] + pad) * s;
  g.strokeStyle = '#2a3038'; g.lineWidth = 1;
  g.beginPath();  // the 1 m grid, one path
  for (let x = Math.floor(lo[0] - pad); x <= hi[0] + pad; x++) { g.moveTo(X(x), Y(lo[1] - pad)); g.lineTo(X(x), Y(hi[1] + pad)); }
  for (let y = Math.floor(lo[1] - pad); y <= hi[1] + pad; y++) { g.moveTo(X(lo[0] - pad), Y(y)); g.lineTo(X(hi[0] + pad), Y(y)); }
  g.stroke();
  if (mapImage && viewer.scene.map) {
    // Map rows go up in y from the origin; the canvas's rows go down: flip while drawing.
    const m = viewer.scene.map, [ox, oy, yaw] = m.origin;
    g.save();
    g.translate(X(ox), Y(oy));
    g.rotate(-yaw);
    g.scale(m.resolution * s, -m.resolution * s);
    g.imageSmoothingEnabled = false;
    g.drawImage(mapImage, 0, 0);
    g.restore();
  }
  const staleCams = new Set();
  for (const n of (st ? st.nodes : [])) if (n.stale) for (const c of n.cameras) staleCams.add(c);
  g.font = '11px system-ui';
  for (const c of viewer.scene.cameras) {
    const t = c.position, R = c.rotation;
    const fwd = [R[0][2], R[1][2]];
    const len = Math.hypot(fwd[0], fwd[1]) || 1;
    g.fillStyle = staleCams.has(c.id) ? '#ff6b6b' : '#9fb3c8';
    g.beginPath(); g.arc(X(t[0]), Y(t[1]), 4, 0, 2 * Math.PI); g.fill();
    g.strokeStyle = g.fillStyle;
    g.beginPath(); g.moveTo(X(t[0]), Y(t[1])); g.lineTo(X(t[0] + 0.5 * fwd[0] / len), Y(t[1] + 0.5 * fwd[1] / len)); g.stroke();
    g.fillText(c.id, X(t[0]) + 6, Y(t[1]) - 4);
  }
  if (!st) return;
  for (const p of st.people) {
    g.strokeStyle = '#8b95a1';
    g.beginPath(); g.arc(X(p.x), Y(p.y), 0.25 * s, 0, 2 * Math.PI); g.stroke();
  }
  for (const t of st.tracks) {
    const o = tracks3.get(t.id);
    const col = t.fallen ? '#ff2020' : '#' + (o ? o.color.getHexString() : 'ffffff');
    if (o && o.history.length >= 4) {
      g.strokeStyle = col; g.globalAlpha = 0.5; g.beginPath();
      for (let i = 0; i < o.history.length; i += 2) (i ? g.lineTo : g.moveTo).call(g, X(o.history[i]), Y(o.history[i + 1]));
      g.stroke(); g.globalAlpha = 1;
    }
    g.fillStyle = col;
    g.beginPath(); g.arc(X(t.position[0]), Y(t.position[1]), t.fallen ? 7 : 5, 0, 2 * Math.PI); g.fill();
    g.fillText(String(t.id) + (t.name ? ' ' + t.name : ''), X(t.position[0]) + 8, Y(t.position[1]) + 4);
  }
}

// ---- tables: rows kept and only their changed cells rewritten (no innerHTML per update)
function syncRows(tbody, items, key, cells, rowClass) {
  const keep = new Set();
  const rows = tbody._rows || (tbody._rows = new Map());
  items.forEach((item, n) => {
    const k = key(item);
    keep.add(k);
    let r = rows.get(k);
    const values = cells(item);
    if (!r) {
      r = document.createElement('tr');
      r.dataset.key = String(k);
      for (let i = 0; i < values.length; i++) r.appendChild(document.createElement('td'));
      rows.set(k, r);
    }
    if (tbody.children[n] !== r) tbody.insertBefore(r, tbody.children[n] || null);
    values.forEach((v, i) => { const td = r.children[i]; if (td._v !== v) { td._v = v; td.textContent = v; } });
    const cls = rowClass(item);
    if (r.className !== cls) r.className = cls;
  });
  for (const [k, r] of rows) if (!keep.has(k)) { r.remove(); rows.delete(k); }
}
function renderTables(st) {
  syncRows($('nodes').tBodies[0], st.nodes, (n) => n.name, (n) => [
    n.name, n.cameras.join(', '), `${fmt(n.rate_hz)} Hz`, String(n.frames), String(n.dropped), `${fmt(n.latency_ms)} ms`,
    n.clock_offset_ms === null ? '–' : `${fmt(n.clock_offset_ms, 2)} ± ${fmt(n.clock_sigma_ms, 2)} ms`,
    n.stale ? 'STALE' : (n.message || 'ok')], (n) => (n.stale ? 'stale' : ''));
  syncRows($('tracks').tBodies[0], st.tracks, (t) => t.id, (t) => [
    `■ ${t.id}`, t.name || '', `${fmt(t.position[0], 2)}, ${fmt(t.position[1], 2)}`,
    String(t.joints.reduce((a, p) => a + (p ? 1 : 0), 0)), t.fallen ? 'FALLEN' : ''], (t) => (t.fallen ? 'fallen' : ''));
  for (const r of $('tracks').tBodies[0].children) {
    const o = tracks3.get(Number(r.dataset.key));
    const c = r.classList.contains('fallen') ? '#ff2020' : o ? '#' + o.color.getHexString() : '#fff';
    if (r.children[0].style.color !== c) r.children[0].style.color = c;
  }
  $('counts').textContent = `${st.tracks.length} track(s), ${st.people.length} person(s), ${st.nodes.filter((n) => n.stale).length} stale node(s)`;
  $('clock').textContent = `t = ${fmt(st.t, 2)} s`;
  if (viewer.scene && viewer.scene.replay && !seeking) {
    $('seek').value = String(st.t);
    $('position').textContent = `${fmt(st.t)} / ${fmt(viewer.scene.duration_s)} s`;
    $('play').textContent = st.playing ? 'pause' : 'play';
  }
  const stale = new Set();
  for (const n of st.nodes) if (n.stale) for (const c of n.cameras) stale.add(c);
  for (const [id, l] of camLabels) l.el.classList.toggle('stale', stale.has(id));
}
function esc(s) { return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]); }

// ---- replay controls (only when the server replays a finished run)
let ws = null, seeking = false;
const send = (cmd, value) => { if (ws && ws.readyState === 1) ws.send(JSON.stringify(value === undefined ? { cmd } : { cmd, value })); };
$('play').addEventListener('click', () => send(viewer.state && viewer.state.playing ? 'pause' : 'play'));
$('seek').addEventListener('input', () => { seeking = true; });
$('seek').addEventListener('change', () => { seeking = false; send('seek', Number($('seek').value)); });
$('speed').addEventListener('change', () => send('speed', Number($('speed').value)));
viewer.send = send;

// ---- the connection
function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onopen = () => { viewer.connected = true; $('connection').textContent = 'connected'; $('connection').className = 'ok'; };
  ws.onclose = () => {
    viewer.connected = false;
    $('connection').textContent = 'disconnected – retrying'; $('connection').className = 'bad';
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    let m;
    try { m = JSON.parse(ev.data); } catch { return; }
    viewer.messages++;
    if (m.type === 'scene') {
      viewer.scene = m;
      for (const o of [...tracks3.values()]) dropTrack(o);
      applied = null;
      $('title').textContent = m.title || '';
      buildCameras(m.cameras);
      buildMap(m.map);
      $('replay').hidden = !m.replay;
      $('seek').max = String(m.duration_s || 1);
      resize();
    } else if (m.type === 'state' && viewer.scene) {
      viewer.state = m;
      viewer.states++;
    }
  };
}
connect();

// ---- the animation frame: the newest state applied once, the view drawn; its cost measured
let tablesAt = 0;
function frame(now) {
  requestAnimationFrame(frame);
  const t0 = performance.now();
  const st = viewer.state;
  if (st && st !== applied && viewer.scene) {
    applyState(st);
    drawTop(st);
    if (now - tablesAt > 200) { renderTables(st); tablesAt = now; }
  }
  controls.update();
  const w = host.clientWidth, h = host.clientHeight;
  for (const o of tracks3.values()) placeLabel(o.el, o.head, w, h);
  for (const l of camLabels.values()) placeLabel(l.el, l.at, w, h);
  const t1 = performance.now();
  renderer.render(scene3, camera);
  const t2 = performance.now();
  const p = viewer.perf, i = p.frames % p.work.length;
  p.work[i] = t2 - t0;
  p.update[i] = t1 - t0;
  p.render[i] = t2 - t1;
  p.stamps[i] = now;
  p.frames++;
}
requestAnimationFrame(frame);

// ---- what tests read
viewer.snapshot = () => viewer.state && {
  stamp_ns: viewer.state.stamp_ns,
  tracks: viewer.state.tracks.map((t) => ({ id: t.id, position: t.position, fallen: t.fallen })),
  nodes: viewer.state.nodes.map((n) => ({ name: n.name, stale: n.stale })),
};
// The colour a track's skeleton is drawn in now (hex), and whether its label is marked fallen.
viewer.trackLook = (id) => {
  const o = tracks3.get(id);
  return o && { color: o.drawn.getHexString(), label_fallen: o.el.classList.contains('fallen') };
};
viewer.nodeRowStale = (name) => {
  const r = document.querySelector(`#nodes tr[data-key="${CSS.escape(name)}"]`);
  return r ? r.classList.contains('stale') : null;
};
// Work per animation frame (ms) and frames per second over the last n frames.
viewer.perfSummary = (n = 300) => {
  const p = viewer.perf, m = Math.min(n, p.frames, p.work.length);
  if (m < 2) return null;
  const idx = [...Array(m).keys()].map((k) => (p.frames - 1 - k) % p.work.length);
  const stats = (a) => {
    const v = idx.map((k) => a[k]).sort((x, y) => x - y);
    return { mean: v.reduce((x, y) => x + y, 0) / m, p95: v[Math.floor(0.95 * (m - 1))], max: v[m - 1] };
  };
  const span = p.stamps[idx[0]] - p.stamps[idx[m - 1]];
  const work = stats(p.work), update = stats(p.update), render = stats(p.render);
  return { frames: m, fps: (m - 1) / (span / 1000), work_mean_ms: work.mean, work_p95_ms: work.p95, work_max_ms: work.max,
           update_mean_ms: update.mean, update_p95_ms: update.p95, render_mean_ms: render.mean, render_p95_ms: render.p95 };
};
