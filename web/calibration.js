// The dashboard's Calibration card: samples of the face at known distances, the fit with each
// parameter's uncertainty and each sample's residual, and back to nominal. Uses app.js's api().
'use strict';

const calibration = {
  busy: false,
  last: null,
};

function calEl(id) { return document.getElementById(id); }

function calSay(text, warn = false) {
  const m = calEl('cal-message');
  m.textContent = text || '';
  m.classList.toggle('warn', warn);
}

function calFmt(v, digits) {
  return Number.isFinite(v) ? v.toFixed(digits) : '–';
}

// Parameters the fit reports, in the order and units people read them.
const CAL_PARAMETERS = [
  ['left.offset_deg', 'left eye offset', '°', 3],
  ['left.scale', 'left eye scale', '', 4],
  ['right.offset_deg', 'right eye offset', '°', 3],
  ['right.scale', 'right eye scale', '', 4],
  ['tilt.offset_deg', 'tilt offset', '°', 3],
  ['pan.offset_deg', 'pan offset', '°', 3],
  ['pan.scale', 'pan scale', '', 4],
  ['eyes.vertical_skew_px', 'eyes vertical skew', 'px', 2],
  ['optical_centre_ahead_mm', 'optical centre ahead', 'mm', 1],
];

function renderCalibration(c) {
  calibration.last = c;
  const pill = calEl('cal-state');
  pill.textContent = c.state === 'fitted' ? `fitted ${c.fitted_at}` : 'nominal';
  pill.classList.toggle('ok', c.state === 'fitted');
  calEl('cal-refused').textContent = c.refused || '';
  calEl('cal-refused').classList.toggle('hidden', !c.refused);

  const samples = calEl('cal-samples');
  samples.innerHTML = '';
  const residuals = (c.fit && c.fit.residuals) || [];
  c.samples.forEach((s, i) => {
    const r = residuals[i];
    const tr = document.createElement('tr');
    const where = s.distance_mm !== undefined
      ? `${calFmt(s.distance_mm / 10, 1)} cm ahead`
      : `(${calFmt(s.point_mm.x, 0)}, ${calFmt(s.point_mm.y, 0)}, ${calFmt(s.point_mm.z, 0)}) mm`;
    const res = r && r.depth_mm !== null ? `${calFmt(r.depth_mm, 2)} mm` : '–';
    tr.innerHTML = `<td>${i + 1}</td><td>${where}</td><td class="num">${res}${r && r.dropped ? ' (dropped)' : ''}</td>`;
    samples.appendChild(tr);
  });
  calEl('cal-samples-empty').classList.toggle('hidden', c.samples.length > 0);

  const params = calEl('cal-parameters');
  params.innerHTML = '';
  const fitted = (c.fit && c.fit.parameters) || {};
  for (const [key, label, unit, digits] of CAL_PARAMETERS) {
    const p = fitted[key];
    const tr = document.createElement('tr');
    const value = p ? `${calFmt(p.value, digits)}${unit}` : '–';
    const sigma = p && p.fitted ? `± ${calFmt(p.sigma, digits)}${unit}` : (p ? 'nominal' : '');
    tr.innerHTML = `<td>${label}</td><td class="num">${value}</td><td class="num muted">${sigma}</td>`;
    params.appendChild(tr);
  }
  calEl('cal-rms').textContent = c.fit ? `rms ${calFmt(c.fit.rms_px, 3)} px over ${c.fit.distances} distances` : '';
  calEl('cal-solve').disabled = calibration.busy || (c.distances || 0) < 2;
  renderJob(c);
}

// What a finished procedure found, in a line per eye or fault.
function procedureSummary(name, r) {
  if (!r) return '';
  if (name === 'chessboard') {
    return ['left', 'right'].map((eye) => {
      const e = r[eye] || {};
      if (e.error) return `${eye}: ${e.error}`;
      return `${eye}: fx ${calFmt(e.fx, 1)} ± ${calFmt(e.sigma && e.sigma.fx, 1)} px, `
        + `centre (${calFmt(e.cx, 1)}, ${calFmt(e.cy, 1)}), k1 ${calFmt(e.k1, 3)}, `
        + `${e.boards_used} boards, rms ${calFmt(e.rms_px, 2)} px`;
    }).join(' · ');
  }
  if (name === 'rotation') {
    return r.faults && r.faults.length ? `faults: ${r.faults.join('; ')}` : 'no wiring fault found';
  }
  if (name === 'timing') {
    // Measured (middle of what the trials allow, +- half their spread) and what was applied
    // (the safe side: the upper end unless the trials agree to 10 ms).
    return ['left', 'right'].map((eye) => {
      const e = r[eye] || {};
      const applied = typeof e.applied_ms === 'number'
        ? `, applied ${calFmt(e.applied_ms, 0)} ms`
        : ` (not applied${e.why_not ? ': ' + e.why_not : ''})`;
      return `${eye}: latency ${calFmt(e.latency_ms, 0)} ± ${calFmt(e.uncertainty_ms, 0)} ms${applied}`;
    }).join(' · ');
  }
  return '';
}

function renderJob(c) {
  const job = c.job || {};
  const running = job.state === 'running';
  calEl('cal-job-bar').style.width = `${Math.round(100 * (running ? job.progress : job.state === 'idle' ? 0 : 1))}%`;
  calEl('cal-job').textContent = job.state && job.state !== 'idle'
    ? `${job.procedure}: ${job.state}${job.message ? ' – ' + job.message : ''}` : '';
  const done = job.state === 'done' && c.procedures && c.procedures[job.procedure];
  calEl('cal-job-result').textContent = done ? procedureSummary(job.procedure, c.procedures[job.procedure]) : '';
  for (const name of ['rotation', 'timing', 'chessboard']) {
    calEl(`cal-proc-${name}`).disabled = running || calibration.busy;
  }
  // Follow a running job until it ends.
  clearTimeout(calibration.jobTimer);
  if (running) calibration.jobTimer = setTimeout(refreshCalibration, 1000);
}

function startProcedure(name) {
  if (name === 'chessboard' && !state.sim
      && !window.confirm('Hold a 9x6 chessboard (25 mm squares) in view of both cameras; keep it still a moment at each of fifteen places and tilts. Start?')) return;
  calRun(`starting ${name}…`, async () => {
    await api('POST', `/api/calibration/procedures/${name}`, {});
    calSay('');
  });
}

async function refreshCalibration() {
  try {
    renderCalibration(await api('GET', '/api/calibration'));
  } catch (e) {
    calSay(e.message, true);
  }
}

function calPrompt() {
  const cm = Number(calEl('cal-distance').value);
  calEl('cal-prompt').textContent = state.sim
    ? `The simulated face goes ${cm} cm straight ahead when you press Record.`
    : `Put the face ${cm} cm straight ahead, then press Record.`;
}

async function calRun(label, work) {
  if (calibration.busy) return;
  calibration.busy = true;
  calEl('cal-record').disabled = calEl('cal-solve').disabled = calEl('cal-reset').disabled = true;
  calSay(label);
  try {
    await work();
  } catch (e) {
    calSay(e.message, true);
  } finally {
    calibration.busy = false;
    calEl('cal-record').disabled = calEl('cal-reset').disabled = false;
    await refreshCalibration();
  }
}

function recordCalibrationSample() {
  const cm = Number(calEl('cal-distance').value);
  if (!(cm > 0)) { calSay('the distance must be a positive number of centimetres', true); return; }
  calRun(`fixating on the face at ${cm} cm (at most 20 s)…`, async () => {
    if (state.sim) await api('PUT', '/api/sim/target', { x: 0, y: 0, z: cm * 10, motion: 'fixed' });
    const s = await api('POST', '/api/calibration/samples', { distance_mm: cm * 10 });
    calSay(`sample ${s.samples} recorded at ${cm} cm`);
  });
}

function solveCalibration() {
  calRun('fitting…', async () => {
    const fit = await api('POST', '/api/calibration/solve', {});
    calSay(`fitted: rms ${calFmt(fit.rms_px, 3)} px; saved to ${fit.file}`);
  });
}

function resetCalibration() {
  if (!window.confirm('Forget every sample and fitted parameter, back to the configuration?')) return;
  calRun('back to nominal…', async () => {
    await api('DELETE', '/api/calibration');
    calSay('nominal: the configuration\'s values are in use');
  });
}

function setupCalibration() {
  calEl('cal-record').addEventListener('click', recordCalibrationSample);
  calEl('cal-solve').addEventListener('click', solveCalibration);
  calEl('cal-reset').addEventListener('click', resetCalibration);
  calEl('cal-distance').addEventListener('input', calPrompt);
  for (const name of ['rotation', 'timing', 'chessboard']) {
    calEl(`cal-proc-${name}`).addEventListener('click', () => startProcedure(name));
  }
  calPrompt();
  refreshCalibration();
  // The sim panel appears once app.js knows the rig is simulated: the prompt follows it.
  setInterval(calPrompt, 2000);
}

// index.html adds the scripts after the page has loaded, so DOMContentLoaded may be gone.
if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', setupCalibration);
else setupCalibration();
