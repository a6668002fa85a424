// The dashboard's Experiments card: start the seed's depth experiment with options, follow its
// progress (and, on real hardware, the operator's prompt and Next), the live table and plot.
// Uses api() and $() from app.js, which loads first.
'use strict';

const experiments = {
  id: null,        // the experiment shown
  trialsShown: -1, // redraw the plot only when a trial was added
  timer: null,
};

function expText(v, digits) {
  return v === null || v === undefined || !Number.isFinite(v) ? '–' : v.toFixed(digits);
}

function expDistances() {
  const text = $('exp-distances').value.trim();
  if (text === '' || text === 'seed') return undefined;
  const list = text.split(',').map((s) => Number(s.trim()));
  if (list.some((v) => !Number.isFinite(v))) throw new Error(`distances: "${text}" is not a list of numbers (cm)`);
  return list;
}

async function expStart() {
  try {
    const body = { mode: $('exp-mode').value, samples: Number($('exp-samples').value) };
    const distances = expDistances();
    if (distances) body.distances_cm = distances;
    const started = await api('POST', '/api/experiments', body);
    experiments.id = started.id;
    experiments.trialsShown = -1;
    expRender(started);
    expSchedule(500);
  } catch (e) {
    $('exp-message').textContent = e.message;
  }
}

async function expAct(method, suffix) {
  if (!experiments.id) return;
  try {
    expRender(await api(method, `/api/experiments/${experiments.id}${suffix}`));
  } catch (e) {
    $('exp-message').textContent = e.message;
  }
}

function expRenderTable(summary) {
  const samples = summary.samples || 0;
  const head = ['cm'];
  for (let i = 1; i <= samples; i++) head.push(`#${i}`);
  head.push('mean', 'std', 'seed mean', 'seed std', 'floor');
  const rows = summary.distances.map((d) => {
    const cells = [expText(d.true_mm / 10, 0)];
    for (let i = 0; i < samples; i++) {
      const r = d.readings_mm[i];
      cells.push(r === undefined ? '' : (r === null ? 'failed' : expText(r / 10, 2)));
    }
    cells.push(d.mean_mm === null ? '–' : expText(d.mean_mm / 10, 2), d.std_mm === null ? '–' : expText(d.std_mm / 10, 2));
    cells.push(d.seed ? expText(d.seed.mean_cm, 1) : '–', d.seed ? expText(d.seed.std_cm, 1) : '–');
    cells.push(expText(d.floor_mm.total / 10, 3));
    return cells;
  });
  const table = $('exp-table');
  table.replaceChildren();
  const tr = document.createElement('tr');
  for (const h of head) { const th = document.createElement('th'); th.textContent = h; tr.appendChild(th); }
  table.appendChild(tr);
  for (const cells of rows) {
    const row = document.createElement('tr');
    for (const c of cells) { const td = document.createElement('td'); td.textContent = c; row.appendChild(td); }
    table.appendChild(row);
  }
}

function expRender(e) {
  if (!e) return;
  const running = e.state === 'running' || e.state === 'stopping';
  $('exp-state').textContent = `#${e.id} ${e.options.mode} · ${e.state}`;
  $('exp-start').disabled = running;
  $('exp-stop').disabled = !running;
  const p = e.progress;
  $('exp-bar').style.width = `${Math.round(100 * p.fraction)}%`;
  const eta = p.eta_s === null ? '' : ` · ETA ${Math.round(p.eta_s)} s`;
  $('exp-progress').textContent = running
    ? `${p.trials_done}/${p.trials_total} · sample ${p.sample} · ${expText(p.distance_mm / 10, 0)} cm · ${p.phase}${eta}`
    : `${p.trials_done}/${p.trials_total} readings${e.error ? ` · ${e.error}` : ''}`;
  $('exp-prompt').textContent = e.prompt || '';
  $('exp-prompt').classList.toggle('hidden', !e.prompt);
  $('exp-next').classList.toggle('hidden', !e.prompt);
  const s = e.summary;
  const seed = s.seed_figure_5_1_cm ?? s.seed_equation_5_1_cm;
  $('exp-summary').textContent = s.readings + s.failures === 0 ? '' :
    `eq. 5.1 ${expText(s.equation_5_1_cm, 3)} cm (seed ${seed === null ? '–' : expText(seed, 2) + ' cm'}) · ` +
    `mean relative error ${expText(100 * s.mean_relative_error, 2)} % · failed ${s.failures}`;
  expRenderTable(s);
  if (e.trials.length !== experiments.trialsShown) {
    experiments.trialsShown = e.trials.length;
    $('exp-plot').src = withToken(`${e.figures.figure_4_2}?n=${e.trials.length}`);
    $('exp-plot').classList.remove('hidden');
  }
  $('exp-message').textContent = '';
}

function expSchedule(ms) {
  clearTimeout(experiments.timer);
  experiments.timer = setTimeout(expPoll, ms);
}

async function expPoll() {
  try {
    const list = await api('GET', '/api/experiments');
    const newest = list.experiments.length ? list.experiments[list.experiments.length - 1].id : null;
    const id = list.running || experiments.id || newest;
    if (id) {
      if (id !== experiments.id) experiments.trialsShown = -1;
      experiments.id = id;
      expRender(await api('GET', `/api/experiments/${id}`));
    }
    expSchedule(list.running ? 1000 : 4000);
  } catch (e) {
    if (e.status === 404) experiments.id = null;
    expSchedule(4000);
  }
}

async function expInit() {
  try {
    const status = await api('GET', '/api/status');
    const select = $('exp-mode');
    for (const mode of status.modes || ['geometric', 'gradual']) {
      if (mode === 'manual') continue;
      const option = document.createElement('option');
      option.value = mode;
      option.textContent = mode;
      select.appendChild(option);
    }
    select.value = 'geometric';
  } catch (e) { /* the list fills on the next load */ }
  $('exp-start').addEventListener('click', expStart);
  $('exp-stop').addEventListener('click', () => expAct('DELETE', ''));
  $('exp-next').addEventListener('click', () => expAct('POST', '/next'));
  expPoll();
}

expInit();
