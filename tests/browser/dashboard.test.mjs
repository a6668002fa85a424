// End-to-end: the real server on a free loopback port, the dashboard in Debian's chromium
// (headless, driven by playwright-core). Checks the views update, the mode switch, a jog, the
// depth, a short experiment from the Experiments card, the record button, and writes a
// screenshot under the build folder.
// Args: <server binary> <build dir>
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

const [serverBinary, buildDir] = process.argv.slice(2);
if (!serverBinary || !buildDir) {
  console.error('usage: dashboard.test.mjs <server binary> <build dir>');
  process.exit(2);
}
const work = path.join(buildDir, 'test-output', 'browser_dashboard');
mkdirSync(work, { recursive: true });
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Polls `fn` until it returns a truthy value; bounded by attempts, not by a timing claim.
async function eventually(what, fn, attempts = 150, everyMs = 100) {
  let last;
  for (let i = 0; i < attempts; ++i) {
    try { last = await fn(); if (last) return last; } catch (e) { last = e; }
    await sleep(everyMs);
  }
  throw new Error(`never happened: ${what} (last: ${last instanceof Error ? last.message : JSON.stringify(last)})`);
}

function startServer(fixedPort = 0, http = {}, name = 'config.json') {
  const config = path.join(work, name);
  writeFileSync(config, JSON.stringify({
    http: { bind: '127.0.0.1', port: 0, ...http },
    cameras: { left: 'sim', right: 'sim', width: 640, height: 480, fps: 30, hfov_deg: 75.0 },
    servos: { device: 'sim', on_exit: 'neutral' },
    control: { mode: 'geometric' },
    sim: { realtime: true, target: { motion: 'fixed', position_mm: [0, 0, 700] } },
    state: { dir: path.join(work, 'state') },
  }, null, 2));
  const child = spawn(serverBinary, ['--config', config, '--port', String(fixedPort)], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  child.stderr.on('data', (d) => process.stderr.write(d));
  const port = new Promise((resolve, reject) => {
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on http:\/\/127\.0\.0\.1:(\d+)/);
      if (m) resolve(Number(m[1]));
    });
    child.on('exit', (code) => reject(new Error(`server exited with ${code}`)));
  });
  return { child, port };
}

async function stopServer(server) {
  if (server.child.exitCode !== null) return;
  const exited = new Promise((resolve) => server.child.on('exit', resolve));
  server.child.kill('SIGTERM');
  await exited;
}

const TOKEN = 'br0wser-test-token';
const panelShown = (page) => page.$eval('#token-panel', (el) => !el.classList.contains('hidden'));

// A server with a token: viewing is open, the first change makes the page ask for the token,
// a wrong one is said to be wrong, the right one is kept for the next visit.
async function tokenPrompt(context) {
  const server = startServer(0, { token: TOKEN }, 'token.json');
  try {
    const base = `http://127.0.0.1:${await server.port}`;
    const status = async () => (await (await fetch(base + '/api/status')).json());
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(base + '/');
    await eventually('connected to the token server', async () => (await page.textContent('#connection')) === 'connected');
    assert.equal(await panelShown(page), false, 'no question before a change');
    await page.waitForFunction(() => document.querySelectorAll('#modes button').length >= 3);
    await page.click('#modes button[data-mode="manual"]');
    await eventually('the page asks for the token', () => panelShown(page));
    assert.notEqual((await status()).mode, 'manual', 'nothing changed without the token');
    await page.fill('#token-input', 'not-the-token');
    await page.click('#token-save');
    await eventually('the page says the token is wrong', async () =>
      (await panelShown(page)) && /wrong/.test(await page.textContent('#token-message')));
    await page.fill('#token-input', TOKEN);
    await page.click('#token-save');
    await eventually('the change went through with the token', async () => (await status()).mode === 'manual');
    await eventually('the question is gone', async () => !(await panelShown(page)));
    // Kept in the browser: after a reload a jog goes through without a question.
    await page.reload();
    await eventually('connected again', async () => (await page.textContent('#connection')) === 'connected');
    await eventually('the jog buttons are enabled', () => page.$eval('#joint-pan button[data-dir="fwd"]', (b) => !b.disabled));
    await page.keyboard.press('r');  // recenter: nothing from the automatic mode still under way
    await eventually('recentred with the kept token', async () => (await status()).servos.pan.position_qus === 5984, 300);
    const before = (await status()).servos.pan.position_qus;
    await page.click('#joint-pan button[data-dir="fwd"]');
    await eventually('the jog moved pan', async () => (await status()).servos.pan.position_qus === before + 16);
    assert.equal(await panelShown(page), false, 'the kept token was used, no second question');
    assert.deepEqual(errors, [], 'no JavaScript errors on the token page');
    await page.close();
  } finally {
    await stopServer(server);
  }
}

// With protect_viewing the dashboard itself needs the token: the server's token page asks for
// it, says when it is wrong, and the dashboard then streams with ?token= on its URLs.
async function protectedViewing(context) {
  const server = startServer(0, { token: TOKEN, protect_viewing: true }, 'protected.json');
  try {
    const base = `http://127.0.0.1:${await server.port}`;
    assert.equal((await fetch(base + '/api/status')).status, 401);
    const page = await context.newPage();
    const response = await page.goto(base + '/');
    assert.equal(response.status(), 401, 'the dashboard is not served without the token');
    await page.fill('#token-input', 'still-not-it');
    await Promise.all([page.waitForNavigation(), page.click('#token-save')]);
    await eventually('the token page says the token is wrong', async () => /wrong/.test(await page.textContent('#token-why')));
    await page.fill('#token-input', TOKEN);
    await Promise.all([page.waitForNavigation(), page.click('#token-save')]);
    await eventually('the dashboard connects', async () => (await page.textContent('#connection').catch(() => '')) === 'connected');
    assert.ok(!page.url().includes('token='), `the token is taken out of the address (${page.url()})`);
    for (const eye of ['left', 'right']) {
      await eventually(`the protected ${eye} view has a frame`, () =>
        page.$eval(`#view-${eye}`, (img) => img.complete && img.naturalWidth === 640));
    }
    await eventually('the status shows', async () => Number(await page.textContent('#frame')) > 0);
    await page.close();
  } finally {
    await stopServer(server);
  }
}

async function main() {
  let server = startServer();
  const port = await server.port;
  const base = `http://127.0.0.1:${port}`;
  const api = async (method, p, body) => {
    const res = await fetch(base + p, {
      method, headers: body ? { 'Content-Type': 'application/json' } : {}, body: body ? JSON.stringify(body) : undefined,
    });
    return { status: res.status, body: await res.json() };
  };
  const profile = mkdtempSync(path.join(tmpdir(), 'vergence-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
    viewport: { width: 1440, height: 960 },
  });
  try {
    const page = context.pages()[0] || await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(base + '/');
    await eventually('the connection shows connected', async () => (await page.textContent('#connection')) === 'connected');

    // Both live views show frames of the camera size.
    for (const eye of ['left', 'right']) {
      await eventually(`the ${eye} view has a frame`, () =>
        page.$eval(`#view-${eye}`, (img) => img.complete && img.naturalWidth === 640 && img.naturalHeight === 480));
    }
    // ...and keep updating: with the target circling, two element screenshots differ.
    await api('PUT', '/api/sim/target', { motion: 'circle', width_mm: 300, speed_mm_s: 200 });
    for (const eye of ['left', 'right']) {
      const first = await page.locator(`#view-${eye}`).screenshot();
      await eventually(`the ${eye} view updates`, async () =>
        !(await page.locator(`#view-${eye}`).screenshot()).equals(first));
    }
    await api('PUT', '/api/sim/target', { position_mm: { x: 0, y: 0, z: 700 } });

    // The depth shows, as a number in millimetres.
    const depth = await eventually('a depth reading', async () => {
      const text = await page.textContent('#depth-value');
      return /^\d+$/.test(text) ? Number(text) : null;
    }, 300);
    assert.ok(depth > 100 && depth < 5000, `depth ${depth} mm is plausible`);
    // The simulated cameras stamp their exposure: the timing says so rather than "? ms".
    assert.match(await page.textContent('#sys-timing'), /^exact simulated \/ exact simulated$/);
    await page.waitForFunction(() => document.querySelectorAll('#modes button').length >= 3);

    // The mode switch changes the server's mode.
    await page.click('#modes button[data-mode="manual"]');
    await eventually('the server is in manual mode', async () => (await api('GET', '/api/status')).body.mode === 'manual');
    await eventually('the manual button is active', () => page.$eval('#modes button[data-mode="manual"]', (b) => b.classList.contains('active')));

    // A jog in manual mode changes the servo reading: the button, then the keyboard.
    // First the r key: recenter, so no command from the automatic mode is still on its way.
    await page.keyboard.press('r');
    const neutral = 5984;
    await eventually('r recentred every joint', async () => {
      const servos = (await api('GET', '/api/status')).body.servos;
      return ['pan', 'tilt', 'left', 'right'].every((j) => servos[j].position_qus === neutral);
    }, 300);
    await eventually('the page shows pan at neutral', async () => (await page.textContent('#angle-pan')) === '+0.00°');
    const shownBefore = await page.textContent('#angle-pan');
    await page.click('#joint-pan button[data-dir="fwd"]');
    // One step of the default 16 qus, to the head's right (positive pan).
    await eventually('the pan servo moved one step', async () => (await api('GET', '/api/status')).body.servos.pan.position_qus === neutral + 16, 300);
    await eventually('the pan reading changed', async () => (await page.textContent('#angle-pan')) !== shownBefore);
    const tiltBefore = (await api('GET', '/api/status')).body.servos.tilt.angle_deg;
    await page.keyboard.press('8');  // tilt up: positive
    await eventually('the 8 key tilted up', async () => (await api('GET', '/api/status')).body.servos.tilt.angle_deg > tiltBefore);
    const leftBefore = (await api('GET', '/api/status')).body.servos.left.angle_deg;
    await page.keyboard.press('q');  // left eye, gaze to the head's left: outward, negative
    await eventually('the q key turned the left eye outward', async () => (await api('GET', '/api/status')).body.servos.left.angle_deg < leftBefore);

    // The simulation panel shows the true distance beside the measured one.
    await eventually('the sim panel is shown', () => page.$eval('#sim-panel', (el) => !el.classList.contains('hidden')));
    await eventually('the true distance shows', async () => /^\d+$/.test(await page.textContent('#sim-true')));

    await page.click('#modes button[data-mode="geometric"]');
    await eventually('back in geometric mode', async () => (await api('GET', '/api/status')).body.mode === 'geometric');
    await eventually('a depth reading again', async () => /^\d+$/.test(await page.textContent('#depth-value')), 300);
    // The Experiments card: a short depth experiment started with options, its progress, the
    // live table and the plot; the server runs it beside the loop and gives the mode back.
    await page.fill('#exp-samples', '1');
    await page.fill('#exp-distances', '60');
    await page.selectOption('#exp-mode', 'geometric');
    await page.click('#exp-start');
    await eventually('the experiment runs', async () => (await api('GET', '/api/experiments')).body.running !== null);
    await eventually('the card shows it done', async () => /· done$/.test(await page.textContent('#exp-state')), 1800);
    const rows = await page.$$eval('#exp-table tr', (trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent)));
    assert.equal(rows.length, 2, `a header and the distance: ${JSON.stringify(rows)}`);
    assert.deepEqual(rows.slice(1).map((r) => r[0]), ['60']);
    for (const r of rows.slice(1)) assert.ok(Math.abs(Number(r[1]) - Number(r[0])) < 0.03 * Number(r[0]), `reading ${r}`);
    assert.equal(await page.$eval('#exp-bar', (el) => el.style.width), '100%');
    await eventually('the plot is shown', () => page.$eval('#exp-plot', (img) => img.complete && img.naturalWidth > 0));
    assert.match(await page.textContent('#exp-summary'), /eq\. 5\.1 \d+\.\d+ cm \(seed \d+\.\d+ cm\)/);
    assert.equal((await api('GET', '/api/status')).body.mode, 'geometric');
    // The record button records: the card shows the running time and size, then the list has it.
    rmSync(path.join(work, 'state', 'recordings'), { recursive: true, force: true });
    await page.click('#rec-toggle');
    await eventually('the card says recording', async () => (await page.textContent('#rec-state')) === 'recording');
    const current = await eventually('the server records', async () => (await api('GET', '/api/recordings')).body.current);
    await eventually('the size grows on the card', async () => /MiB|KiB/.test(await page.textContent('#rec-size')) &&
      (await page.textContent('#rec-size')) !== '0 KiB');
    await eventually('the elapsed time runs', async () => (await page.textContent('#rec-elapsed')) !== '0:00', 300);
    assert.equal(await page.textContent('#rec-toggle'), 'Stop');
    await page.click('#rec-toggle');
    await eventually('the card says idle', async () => (await page.textContent('#rec-state')) === 'idle');
    const listed = (await api('GET', '/api/recordings')).body.recordings;
    assert.equal(listed.length, 1);
    assert.equal(listed[0].id, current.id);
    assert.ok(listed[0].frames > 0);
    await eventually('the list shows it', async () =>
      (await page.$$eval('#rec-list li', (items) => items.map((li) => li.dataset.id))).join() === current.id);
    assert.match(await page.textContent('#rec-message'), new RegExp(`saved ${current.id}`));

    // The Calibration card shows what the server has: a chessboard job from OpenCV's sample
    // photos, each eye's fx on the card (the card loads its state by itself at page load).
    const photos = new URL('../data/stereo-chessboard', import.meta.url).pathname;
    assert.equal((await api('POST', '/api/calibration/procedures/chessboard', { folder: photos })).status, 202);
    await eventually('the chessboard job ends', async () => (await api('GET', '/api/calibration')).body.job.state === 'done', 300);
    await page.reload();
    await eventually('the card shows the chessboard result', async () =>
      /left: fx 5\d\d\.\d .*right: fx 5\d\d\.\d/.test(await page.textContent('#cal-job-result')), 300);
    assert.match(await page.textContent('#cal-job'), /chessboard: done/);
    assert.equal(await page.$eval('#cal-proc-chessboard', (b) => b.disabled), false);
    // Those photos came from other cameras (fx 535 px, the simulated eyes 417): forget them.
    assert.equal((await api('DELETE', '/api/calibration')).status, 200);
    await eventually('the connection shows connected again', async () => (await page.textContent('#connection')) === 'connected');

    await sleep(1500);  // let the plot gather a little history for the picture
    const shot = path.join(work, 'dashboard.png');
    await page.screenshot({ path: shot });
    console.log(`screenshot: ${shot}`);
    assert.deepEqual(errors, [], 'no JavaScript errors on the page');

    // The server restarts on the same port: the page says so, then recovers by itself.
    await stopServer(server);
    await eventually('the page notices the server is gone', async () => (await page.textContent('#connection')) !== 'connected');
    server = startServer(port);
    await server.port;
    await eventually('the page reconnects', async () => (await page.textContent('#connection')) === 'connected', 300);
    const frameAfter = await eventually('status flows again', async () => Number(await page.textContent('#frame')) > 0 && Number(await page.textContent('#frame')));
    await api('PUT', '/api/sim/target', { motion: 'circle', width_mm: 300, speed_mm_s: 200 });
    const leftShot = await page.locator('#view-left').screenshot();
    await eventually('the left view streams again', async () =>
      (await page.$eval('#view-left', (img) => img.naturalWidth === 640)) &&
      !(await page.locator('#view-left').screenshot()).equals(leftShot));
    assert.ok(frameAfter > 0);
    await stopServer(server);
    await tokenPrompt(context);
    await protectedViewing(context);
    console.log('ok: dashboard loads, views update, mode switch, jog, depth, sim panel, experiments, recording, token prompt, protected viewing');
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
    await stopServer(server);
  }
}

main().catch((e) => {
  console.error(`FAIL: ${e.stack || e}`);
  process.exit(1);
});
