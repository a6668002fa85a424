// The dashboard's behaviour: live status over Server-Sent Events, commands over the JSON API.
'use strict';

const $ = (id) => document.getElementById(id);
const JOINTS = ['pan', 'tilt', 'left', 'right'];
// Gaze as the keyboard lies (contract signs): pan + and tilt + are right and up; left + turns
// the left eye inward (gaze right); right + turns the right eye inward (gaze left).
const GAZE_SIGN = {
  pan: { back: -1, fwd: +1, labels: ['◀', '▶'], titles: ['gaze left', 'gaze right'] },
  tilt: { back: -1, fwd: +1, labels: ['▼', '▲'], titles: ['gaze down', 'gaze up'] },
  left: { back: -1, fwd: +1, labels: ['◀', '▶'], titles: ['gaze left', 'gaze right'] },
  right: { back: +1, fwd: -1, labels: ['◀', '▶'], titles: ['gaze left', 'gaze right'] },
};
const KEYS = {
  q: ['left', 'back'], w: ['left', 'fwd'],
  a: ['right', 'back'], s: ['right', 'fwd'],
  '4': ['pan', 'back'], '6': ['pan', 'fwd'],
  '8': ['tilt', 'fwd'], '2': ['tilt', 'back'],
};
const PLOT_WINDOW_S = 60;

// The access token (http.token): asked for once when the server answers 401, kept in this
// browser's localStorage, sent as a Bearer header on every request, and as ?token= on the
// stream, snapshot and event URLs when viewing is protected (an <img> sends no headers).
const TOKEN_KEY = 'vergence-token';
const PROTECTED_KEY = 'vergence-protect-viewing';
const auth = {
  token: localStorage.getItem(TOKEN_KEY) || '',
  viewingProtected: localStorage.getItem(PROTECTED_KEY) === '1',
  asking: null,  // the pending question, shared by every request that met a 401 meanwhile
};

const state = {
  config: null,
  status: null,
  sim: null,
  samples: [],
  lastSampleAt: 0,
  events: null,
  connected: false,
  everConnected: false,
  simDragging: false,
};

function authHeaders() {
  return auth.token ? { Authorization: `Bearer ${auth.token}` } : {};
}

// A stream, snapshot or event URL with the token, when viewing needs it.
function withToken(url) {
  if (!auth.viewingProtected || !auth.token) return url;
  return `${url}${url.includes('?') ? '&' : '?'}token=${encodeURIComponent(auth.token)}`;
}

function setViewingProtected(on) {
  if (auth.viewingProtected === on) return;
  auth.viewingProtected = on;
  localStorage.setItem(PROTECTED_KEY, on ? '1' : '0');
}

// Shows the token panel; resolves true once a token was entered, false when dismissed.
function askForToken(reason) {
  const text = reason === 'wrong'
    ? 'The server refused that token: it is wrong. Enter the right one.'
    : 'This head needs its access token for that. It is in the server\'s token file or configuration (a generated one was printed once in the server\'s log).';
  $('token-message').textContent = text;
  $('token-message').className = reason === 'wrong' ? 'token-message wrong' : 'token-message';
  say(reason === 'wrong' ? 'wrong token: the server refused it' : 'the server needs its access token');
  if (!auth.asking) {
    $('token-panel').classList.remove('hidden');
    $('token-input').value = '';
    $('token-input').focus();
    auth.asking = new Promise((resolve) => {
      const done = (ok) => {
        $('token-panel').classList.add('hidden');
        $('token-form').onsubmit = null;
        $('token-cancel').onclick = null;
        auth.asking = null;
        resolve(ok);
      };
      $('token-form').onsubmit = (ev) => {
        ev.preventDefault();
        const token = $('token-input').value.trim();
        if (!token) return;
        auth.token = token;
        localStorage.setItem(TOKEN_KEY, token);
        done(true);
      };
      $('token-cancel').onclick = () => done(false);
    });
  }
  return auth.asking;
}

async function api(method, path, body) {
  // Until the request passes or the user gives up: a 401 asks for the token, a 403 "wrong
  // token" says so and asks again (bounded, so a server that refuses everything ends it).
  for (let attempt = 0; ; ++attempt) {
    const init = { method, headers: authHeaders() };
    if (body !== undefined) {
      init.headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(body);
    }
    const res = await fetch(path, init);
    const text = await res.text();
    let data = null;
    try { data = text ? JSON.parse(text) : null; } catch (e) { data = null; }
    const tokenProblem = res.status === 401 || (res.status === 403 && data && data.error === 'wrong token');
    if (tokenProblem && method === 'GET') setViewingProtected(true);
    if (tokenProblem && attempt < 5) {
      if (res.status === 403) {
        auth.token = '';
        localStorage.removeItem(TOKEN_KEY);
      }
      if (await askForToken(res.status === 403 ? 'wrong' : 'needed')) {
        if (auth.viewingProtected) { connectEvents(); loadViews(); }
        continue;
      }
    }
    if (!res.ok) {
      let message = data && data.detail ? data.detail : `${method} ${path}: ${res.status}`;
      if (tokenProblem) message = res.status === 403 ? 'wrong token: the server refused it' : 'no access token given';
      const err = new Error(message);
      err.status = res.status;
      throw err;
    }
    return data;
  }
}

function say(text) {
  $('message').textContent = text || '';
  if (text) {
    clearTimeout(say.timer);
    say.timer = setTimeout(() => { $('message').textContent = ''; }, 4000);
  }
}

function jointConfig(name) {
  return state.config && state.config.servos.joints[name];
}

function stepQus() {
  const v = Number($('step-qus').value);
  return Number.isFinite(v) && v > 0 ? v : 16;
}

// ---- commands ----

async function run(promise) {
  try {
    const status = await promise;
    if (status && status.mode) applyStatus(status);
  } catch (e) {
    say(e.status === 409 ? `${e.message} — switch to manual to move by hand` : e.message);
  }
}

function jog(joint, direction) {
  const cfg = jointConfig(joint);
  const qpd = cfg ? cfg.qus_per_degree : 44.8;
  const delta = GAZE_SIGN[joint][direction] * stepQus() / qpd;
  run(api('POST', '/api/jog', { joint, delta_deg: delta }));
}

function jogToLimit(joint, direction) {
  const cfg = jointConfig(joint);
  const range = cfg ? (cfg.max_qus - cfg.min_qus) / cfg.qus_per_degree : 90;
  run(api('POST', '/api/jog', { joint, delta_deg: GAZE_SIGN[joint][direction] * range }));
}

function setMode(mode) { run(api('PUT', '/api/mode', { mode })); }
function recenter() { run(api('POST', '/api/recenter')); }
function fixate() { run(api('POST', '/api/fixate')); }

function lookAtClick(eye, event) {
  const img = event.currentTarget;
  const rect = img.getBoundingClientRect();
  const w = state.config ? state.config.cameras.width : img.naturalWidth;
  const h = state.config ? state.config.cameras.height : img.naturalHeight;
  // object-fit: contain leaves bars; map the click into the drawn image only.
  const scale = Math.min(rect.width / w, rect.height / h);
  const ox = (rect.width - w * scale) / 2;
  const oy = (rect.height - h * scale) / 2;
  const x = (event.clientX - rect.left - ox) / scale;
  const y = (event.clientY - rect.top - oy) / scale;
  if (x < 0 || y < 0 || x > w || y > h) return;
  run(api('POST', '/api/look', { eye, pixel: { x, y } }));
}

// ---- building the page ----

// What each mode does, on its button's tooltip (the server may offer more modes than these).
const MODE_HINTS = {
  geometric: 'triangulate the face and turn every joint onto it at once (the seed\'s Algorithm 2)',
  gradual: 'small steps from the face\'s pixel offset in each eye (the seed\'s equation 3.2)',
  fuzzy: 'vergence from the ZNCC of the eyes\' central windows (Kyriakoulis and Gasteratos); ' +
    'pan and tilt follow a face when one is seen',
  pursuit: 'follow a moving face: a filtered 3D track, commands aimed where it will be, the neck ' +
    'carrying the conjugate part and the eyes the vergence (a still face is fixated as geometric)',
  manual: 'the head moves only when told: jog keys, a click on a view',
};

function buildModes(modes) {
  const box = $('modes');
  if (box.dataset.modes === modes.join(',')) return;
  box.dataset.modes = modes.join(',');
  box.innerHTML = '';
  for (const mode of modes) {
    const b = document.createElement('button');
    b.textContent = mode;
    b.dataset.mode = mode;
    if (MODE_HINTS[mode]) b.title = MODE_HINTS[mode];
    b.addEventListener('click', () => setMode(mode));
    box.appendChild(b);
  }
}

function buildJoints() {
  const box = $('joints');
  box.innerHTML = '';
  for (const joint of JOINTS) {
    const g = GAZE_SIGN[joint];
    const row = document.createElement('div');
    row.className = 'joint';
    row.id = `joint-${joint}`;
    row.innerHTML = `
      <span class="name">${joint}</span>
      <button class="jog" data-joint="${joint}" data-dir="back" title="${g.titles[0]}">${g.labels[0]}</button>
      <div class="reading"><span class="angle" id="angle-${joint}">–</span>
        <span class="qus" id="qus-${joint}"></span><div class="bar"><b></b><i id="bar-${joint}"></i></div></div>
      <button class="jog" data-joint="${joint}" data-dir="fwd" title="${g.titles[1]}">${g.labels[1]}</button>`;
    box.appendChild(row);
  }
  box.querySelectorAll('.jog').forEach((b) =>
    b.addEventListener('click', () => jog(b.dataset.joint, b.dataset.dir)));
}

function updateStepLabel() {
  const cfg = jointConfig('pan');
  const qpd = cfg ? cfg.qus_per_degree : 44.8;
  $('step-deg').textContent = `≈ ${(stepQus() / qpd).toFixed(2)}°`;
}

// ---- status ----

function fmt(v, digits = 0) {
  return v === null || v === undefined || !Number.isFinite(v) ? '–' : v.toFixed(digits);
}

function faceText(face) {
  return face ? `face ${Math.round(face.w)}×${Math.round(face.h)} @ ${Math.round(face.cx ?? face.x)},${Math.round(face.cy ?? face.y)}` : 'no face';
}

function applyStatus(s) {
  state.status = s;
  buildModes(s.modes || [s.mode]);
  document.querySelectorAll('#modes button').forEach((b) => b.classList.toggle('active', b.dataset.mode === s.mode));
  const manual = s.mode === 'manual';
  document.querySelectorAll('.jog').forEach((b) => {
    b.disabled = !manual;
    b.title = manual ? GAZE_SIGN[b.dataset.joint].titles[b.dataset.dir === 'back' ? 0 : 1] : 'manual mode only';
  });
  $('loop-hz').textContent = fmt(s.loop_hz, 1);
  $('frame').textContent = s.frame;
  const conv = $('converged');
  conv.textContent = s.converged ? 'converged' : (s.settling ? 'settling' : 'not converged');
  conv.className = 'pill ' + (s.converged ? 'good' : 'warn');
  const tgt = $('target-state');
  tgt.textContent = s.target || '–';
  tgt.className = 'pill ' + (s.target === 'tracking' ? 'good' : s.target === 'lost' ? 'bad' : '');

  $('depth-value').textContent = fmt(s.depth_mm);
  $('depth-sigma').textContent = fmt(s.depth_sigma_mm, 1);
  $('depth-seed').textContent = s.seed_depth_mm != null ? `seed ${fmt(s.seed_depth_mm)} mm` : '';
  const f = s.fixation_mm;
  $('fixation').textContent = f ? `fixation x ${fmt(f.x)}  y ${fmt(f.y)}  z ${fmt(f.z)} mm` : 'fixation –';

  for (const eye of ['left', 'right']) {
    const el = $(`${eye}-face`);
    const face = s.faces ? s.faces[eye] : null;
    el.textContent = faceText(face);
    el.classList.toggle('found', !!face);
  }
  for (const joint of JOINTS) {
    const j = s.servos[joint];
    $(`angle-${joint}`).textContent = `${j.angle_deg >= 0 ? '+' : ''}${j.angle_deg.toFixed(2)}°`;
    $(`qus-${joint}`).textContent = ` ${j.position_qus} qus`;
    $(`joint-${joint}`).classList.toggle('limit', !!j.at_limit);
    const cfg = jointConfig(joint);
    if (cfg) {
      const p = (j.position_qus - cfg.min_qus) / (cfg.max_qus - cfg.min_qus);
      $(`bar-${joint}`).style.left = `calc(${Math.max(0, Math.min(1, p)) * 100}% - 1px)`;
    }
  }
  updateSystem(s);
  addSample(s);
  updateSimCompare();
}

// One camera's latency and where its timestamps come from, e.g. "100 ms arrival".
function cameraTiming(camera) {
  // A source that stamps the exposure itself (the simulated rig by default) needs no latency:
  // "exact", not a "?" that reads as something missing.
  const exact = camera.latency_ms == null && camera.timing_uncertainty_ms === 0;
  const latency = exact ? 'exact' : camera.latency_ms == null ? '? ms' : `${fmt(camera.latency_ms, 0)} ms`;
  return `${latency} ${String(camera.timestamp_source).replace('_', ' ')}`;
}

// What the loop's latency learning rests on, for the timing's tooltip.
function learntFrom(learning) {
  if (!learning) return '';
  // A configured value the moves contradicted: what was configured, and what replaced it.
  const replaced = learning.replaced_configured_ms != null
    ? `, replaces the configured ${fmt(learning.replaced_configured_ms, 0)} ms` : '';
  if (learning.checking) {
    if (learning.contradicted) return ', contradicted by the moves';
    return learning.confirmed ? ', borne out by the moves' : ', doubted until the moves bear it out';
  }
  if (!learning.learning) return replaced;
  if (learning.high_ms == null) return `, learning (${learning.moves} moves so far)`;
  return `, learnt from ${learning.agreeing} of ${learning.moves} moves: ` +
    `${fmt(learning.low_ms, 0)}-${fmt(learning.high_ms, 0)} ms${replaced}`;
}

function updateSystem(s) {
  $('sys-loop').textContent = `${fmt(s.loop_hz, 1)} Hz`;
  $('sys-detect').textContent = `${fmt(s.detect_ms, 1)} ms`;
  // Exposure to command, and the server's part of it (the later eye's arrival to the command).
  $('sys-latency').textContent = `${fmt(s.latency_ms, 1)} ms (server ${fmt(s.command_latency_ms, 1)})`;
  $('sys-latency').title = 'exposure to command; in brackets the later eye\'s arrival to the command';
  const c = s.cameras || {};
  $('sys-cameras').textContent = c.left ? `${fmt(c.left.fps, 0)} / ${fmt(c.right.fps, 0)} fps` : '–';
  $('sys-timing').textContent = c.left ? `${cameraTiming(c.left)} / ${cameraTiming(c.right)}` : '–';
  $('sys-timing').title = c.left
    ? ['left', 'right'].map((eye) => `${eye}: ${c[eye].timestamp_source} (${c[eye].timestamp_detail}), ` +
        `latency ${c[eye].latency_origin}, ±${fmt(c[eye].timing_uncertainty_ms, 0)} ms` +
        learntFrom(c[eye].latency_learning)).join('\n')
    : '';
  $('sys-dropped').textContent = `${s.frames_dropped ?? '–'}`;
  const sc = s.servo_controller || {};
  $('sys-servos').textContent = sc.device ? `${sc.device} ${sc.connected ? '✓' : '✗'}` : '–';
  $('sys-servos').title = sc.error || '';
  $('sys-commands').textContent = `${sc.commands_sent ?? '–'}`;
  $('sys-fixations').textContent = `${s.fixations ?? '–'}`;
}

async function pollHealth() {
  try {
    const res = await fetch('/api/health');
    const h = await res.json();
    const el = $('health');
    el.textContent = h.state;
    el.className = 'pill ' + (h.state === 'ok' ? 'good' : h.state === 'degraded' ? 'warn' : 'bad');
    $('health-reasons').textContent = (h.reasons || []).join(' · ');
  } catch (e) {
    $('health').textContent = 'health –';
    $('health').className = 'pill';
  }
  setTimeout(pollHealth, 2000);
}

function addSample(s) {
  const now = performance.now() / 1000;
  if (now - state.lastSampleAt < 0.1) return;
  state.lastSampleAt = now;
  state.samples.push({
    t: now, depth: s.depth_mm, sigma: s.depth_sigma_mm, seed: s.seed_depth_mm,
    truth: state.sim ? state.sim.true_depth_mm : null,
  });
  while (state.samples.length && state.samples[0].t < now - PLOT_WINDOW_S) state.samples.shift();
  schedulePlot();
}

// ---- depth plot ----

function schedulePlot() {
  if (schedulePlot.pending) return;
  schedulePlot.pending = true;
  requestAnimationFrame(() => { schedulePlot.pending = false; drawPlot(); });
}

function drawPlot() {
  const canvas = $('depth-plot');
  const dpr = window.devicePixelRatio || 1;
  const width = canvas.clientWidth, height = canvas.clientHeight;
  if (canvas.width !== Math.round(width * dpr)) { canvas.width = Math.round(width * dpr); canvas.height = Math.round(height * dpr); }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, width, height);
  const pad = { l: 52, r: 10, t: 8, b: 22 };
  const now = performance.now() / 1000;
  const values = [];
  for (const s of state.samples) {
    for (const v of [s.depth != null && s.sigma != null ? s.depth + s.sigma : s.depth,
      s.depth != null && s.sigma != null ? s.depth - s.sigma : null, s.seed, s.truth]) {
      if (v != null && Number.isFinite(v)) values.push(v);
    }
  }
  let lo = values.length ? Math.min(...values) : 0, hi = values.length ? Math.max(...values) : 1000;
  if (hi - lo < 50) { const mid = (hi + lo) / 2; lo = mid - 25; hi = mid + 25; }
  const margin = (hi - lo) * 0.08; lo -= margin; hi += margin;
  const X = (t) => pad.l + (1 - (now - t) / PLOT_WINDOW_S) * (width - pad.l - pad.r);
  const Y = (v) => pad.t + (1 - (v - lo) / (hi - lo)) * (height - pad.t - pad.b);

  ctx.strokeStyle = '#2a313b'; ctx.fillStyle = '#8b95a3'; ctx.lineWidth = 1;
  ctx.font = '11px "DejaVu Sans", sans-serif'; ctx.textAlign = 'right'; ctx.textBaseline = 'middle';
  const step = niceStep((hi - lo) / 4);
  for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
    ctx.beginPath(); ctx.moveTo(pad.l, Y(v)); ctx.lineTo(width - pad.r, Y(v)); ctx.stroke();
    ctx.fillText(`${Math.round(v)}`, pad.l - 6, Y(v));
  }
  ctx.textAlign = 'center'; ctx.textBaseline = 'top';
  for (let s = 0; s <= PLOT_WINDOW_S; s += 10) ctx.fillText(s ? `-${s}s` : 'now', X(now - s), height - pad.b + 6);

  const band = state.samples.filter((s) => s.depth != null && s.sigma != null);
  if (band.length > 1) {
    ctx.fillStyle = 'rgba(79,179,255,0.18)'; ctx.beginPath();
    band.forEach((s, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(s.t), Y(s.depth + s.sigma)));
    for (let i = band.length - 1; i >= 0; --i) ctx.lineTo(X(band[i].t), Y(band[i].depth - band[i].sigma));
    ctx.closePath(); ctx.fill();
  }
  line(ctx, 'truth', '#c58cff', X, Y, [5, 4]);
  line(ctx, 'seed', '#f2b233', X, Y, [2, 3]);
  line(ctx, 'depth', '#4fb3ff', X, Y, []);
}

function line(ctx, key, colour, X, Y, dash) {
  ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.setLineDash(dash); ctx.beginPath();
  let drawing = false;
  for (const s of state.samples) {
    const v = s[key];
    if (v == null || !Number.isFinite(v)) { drawing = false; continue; }
    if (drawing) ctx.lineTo(X(s.t), Y(v)); else ctx.moveTo(X(s.t), Y(v));
    drawing = true;
  }
  ctx.stroke(); ctx.setLineDash([]);
}

function niceStep(raw) {
  const p = Math.pow(10, Math.floor(Math.log10(Math.max(raw, 1e-6))));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

// ---- simulation panel ----

async function pollSim() {
  try {
    state.sim = await api('GET', '/api/sim');
    $('sim-panel').classList.remove('hidden');
    $('sim-compare').classList.remove('hidden');
    $('sim-motion').textContent = state.sim.motion;
    if (!state.simDragging) {
      for (const axis of ['x', 'y', 'z']) {
        $(`sim-${axis}`).value = Math.round(state.sim.target_mm[axis]);
        $(`sim-${axis}-out`).textContent = `${Math.round(state.sim.target_mm[axis])} mm`;
      }
    }
    updateSimCompare();
    setTimeout(pollSim, 250);
  } catch (e) {
    // 404: real hardware, no panel. Anything else: the server is away; try again later.
    if (e.status === 404) { $('sim-panel').classList.add('hidden'); $('sim-compare').classList.add('hidden'); return; }
    setTimeout(pollSim, 2000);
  }
}

function updateSimCompare() {
  if (!state.sim) return;
  $('sim-true').textContent = fmt(state.sim.true_depth_mm);
  const d = state.status ? state.status.depth_mm : null;
  $('sim-error').textContent = d != null ? `${d - state.sim.true_depth_mm >= 0 ? '+' : ''}${fmt(d - state.sim.true_depth_mm, 1)}` : '–';
}

function placeTarget() {
  const position_mm = { x: Number($('sim-x').value), y: Number($('sim-y').value), z: Number($('sim-z').value) };
  for (const axis of ['x', 'y', 'z']) $(`sim-${axis}-out`).textContent = `${position_mm[axis]} mm`;
  clearTimeout(placeTarget.timer);
  placeTarget.timer = setTimeout(() => api('PUT', '/api/sim/target', { position_mm }).catch((e) => say(e.message)), 60);
}

// ---- connection: SSE with reconnect, streams reloaded when the server comes back ----

function setConnected(up) {
  state.connected = up;
  const el = $('connection');
  el.textContent = up ? 'connected' : 'reconnecting…';
  el.className = 'pill conn ' + (up ? 'up' : 'down');
}

function loadViews() {
  const bust = Date.now();
  for (const eye of ['left', 'right']) {
    $(`view-${eye}`).src = withToken(`/stream/${eye}.mjpg?overlay=1&quality=75&t=${bust}`);
  }
}

async function loadConfig() {
  state.config = await api('GET', '/api/config');
  setViewingProtected(!!(state.config.http && state.config.http.protect_viewing));
  updateStepLabel();
}

function connectEvents() {
  if (state.events) state.events.close();
  const es = new EventSource(withToken('/api/events'));
  state.events = es;
  es.addEventListener('open', async () => {
    const wasDown = !state.connected;
    setConnected(true);
    if (wasDown) {
      // A restarted server may have a new configuration; the old streams died with it.
      try { await loadConfig(); } catch (e) { /* next status will do */ }
      loadViews();
      if (!state.sim) pollSim();
    }
    state.everConnected = true;
  });
  es.addEventListener('status', (ev) => applyStatus(JSON.parse(ev.data)));
  es.addEventListener('error', () => {
    setConnected(false);
    // CLOSED means the browser gave up (a 503, or a 401 when viewing needs the token): find out
    // which with a plain request (it asks for the token when that is it), then start afresh.
    if (es.readyState === EventSource.CLOSED && state.events === es) {
      setTimeout(async () => {
        if (state.events !== es) return;
        try { await loadConfig(); } catch (e) { /* the server is away; try again */ }
        if (state.events === es) connectEvents();
      }, 2000);
    }
  });
}

function onKey(ev) {
  if (ev.target instanceof HTMLInputElement || ev.target instanceof HTMLSelectElement) return;
  if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
  const key = ev.key;
  if (KEYS[key]) { jog(...KEYS[key]); }
  else if (key === ',') { jogToLimit('left', 'back'); }
  else if (key === '.') { jogToLimit('left', 'fwd'); }
  else if (key === 'r') { recenter(); }
  else if (key === ' ') { fixate(); }
  else return;
  ev.preventDefault();
}

async function loadHistory() {
  try {
    const h = await api('GET', '/api/depth');
    const samples = h.samples || [];
    if (!samples.length) return;
    const now = performance.now() / 1000, last = samples[samples.length - 1].time_s;
    state.samples = samples.filter((s) => last - s.time_s <= PLOT_WINDOW_S).map((s) => ({
      t: now - (last - s.time_s), depth: s.depth_mm, sigma: s.sigma_mm, seed: s.seed_depth_mm, truth: null,
    }));
    schedulePlot();
  } catch (e) { /* the live samples fill the plot anyway */ }
}

// ---- recordings ----

const rec = { current: null, fetchedAt: 0, timer: null, wasRecording: false };

function fmtBytes(n) {
  if (!Number.isFinite(n)) return '–';
  if (n < 1024 * 1024) return `${(n / 1024).toFixed(0)} KiB`;
  if (n < 1024 * 1024 * 1024) return `${(n / 1024 / 1024).toFixed(1)} MiB`;
  return `${(n / 1024 / 1024 / 1024).toFixed(2)} GiB`;
}

function fmtDuration(s) {
  if (!Number.isFinite(s)) return '–';
  const whole = Math.floor(s);
  return `${Math.floor(whole / 60)}:${String(whole % 60).padStart(2, '0')}`;
}

function showRecordingLive() {
  const c = rec.current;
  if (!c) return;
  const elapsed = c.elapsed_s + (performance.now() - rec.fetchedAt) / 1000;
  $('rec-elapsed').textContent = fmtDuration(elapsed);
}

function applyRecordings(data) {
  const c = data.current;
  rec.current = c;
  rec.fetchedAt = performance.now();
  $('rec-toggle').textContent = c ? 'Stop' : 'Record';
  $('rec-toggle').classList.toggle('recording', !!c);
  $('rec-state').textContent = c ? 'recording' : 'idle';
  $('rec-state').classList.toggle('recording', !!c);
  if (c) {
    showRecordingLive();
    $('rec-size').textContent = fmtBytes(c.bytes);
    $('rec-frames').textContent = `${c.frames} frames`;
    $('rec-dropped').textContent = c.dropped ? `${c.dropped} dropped (disk too slow)` : '';
  } else {
    $('rec-elapsed').textContent = '–';
    $('rec-size').textContent = fmtBytes(data.total_bytes) + ' in all';
    $('rec-frames').textContent = '';
    $('rec-dropped').textContent = '';
    if (rec.wasRecording && data.last_finished) {
      const f = data.last_finished;
      $('rec-message').textContent = `saved ${f.id}: ${f.seconds.toFixed(1)} s, ${fmtBytes(f.bytes)}` +
        (f.stopped_because && f.stopped_because !== 'stopped' ? ` (stopped: ${f.stopped_because})` : '');
    }
  }
  rec.wasRecording = !!c;
  const list = $('rec-list');
  list.replaceChildren();
  for (const r of data.recordings.slice().reverse()) {
    const li = document.createElement('li');
    li.dataset.id = r.id;
    li.title = `${r.folder}${r.error ? ` — ${r.error}` : ''}${r.stopped_because ? ` — ${r.stopped_because}` : ''}`;
    const id = document.createElement('span');
    id.className = 'id';
    id.textContent = r.recording ? `● ${r.id}` : r.id;
    const length = document.createElement('span');
    length.className = 'n';
    length.textContent = `${r.seconds.toFixed(1)} s · ${r.frames} fr`;
    const size = document.createElement('span');
    size.className = 'n';
    size.textContent = fmtBytes(r.bytes);
    li.append(id, length, size);
    list.append(li);
  }
  clearTimeout(rec.timer);
  rec.timer = setTimeout(loadRecordings, c ? 1000 : 5000);
}

async function loadRecordings() {
  try {
    applyRecordings(await api('GET', '/api/recordings'));
  } catch (e) {
    clearTimeout(rec.timer);
    rec.timer = setTimeout(loadRecordings, 5000);
  }
}

async function toggleRecording() {
  $('rec-message').textContent = '';
  try {
    if (rec.current) await api('DELETE', '/api/recordings/current');
    else await api('POST', '/api/recordings');
  } catch (e) {
    $('rec-message').textContent = e.message;
  }
  loadRecordings();
}

function main() {
  buildJoints();
  $('rec-toggle').addEventListener('click', toggleRecording);
  $('recenter').addEventListener('click', recenter);
  $('fixate').addEventListener('click', fixate);
  $('step-qus').addEventListener('input', updateStepLabel);
  for (const eye of ['left', 'right']) {
    const img = $(`view-${eye}`);
    img.addEventListener('click', (ev) => lookAtClick(eye, ev));
    img.addEventListener('error', () => setTimeout(() => { if (state.connected) loadViews(); }, 1000));
  }
  for (const axis of ['x', 'y', 'z']) {
    const input = $(`sim-${axis}`);
    input.addEventListener('input', () => { state.simDragging = true; placeTarget(); });
    input.addEventListener('change', () => { state.simDragging = false; });
  }
  $('sim-apply').addEventListener('click', () =>
    api('PUT', '/api/sim/target', { motion: $('sim-motion-select').value }).catch((e) => say(e.message)));
  document.addEventListener('keydown', onKey);
  window.addEventListener('resize', schedulePlot);
  updateStepLabel();
  setConnected(false);
  loadHistory();
  connectEvents();
  pollHealth();
  setInterval(schedulePlot, 500);  // the time axis moves even when nothing new comes
  loadRecordings();
  setInterval(showRecordingLive, 250);  // the elapsed time runs between polls
}

main();
