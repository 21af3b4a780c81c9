// Test runs (measured test-cell runs, issue 14): the stored runs (tick two or more to
// compare their measured summaries Table-2 style); an upload card (drop a
// CSV/TSV/MDF4 file, the meta in a form, a channel mapping guessed from a CSV's header as
// the server guesses); one run's measured summary, and "Compare with simulation": the
// `testrun` job, then measured and simulated traces overlaid, the comparison figures and
// the Table-2 view (measured against simulated, % differences coloured better/worse).
import {getJson, request, postJson, can, enc, ApiError} from '../api.js';
import {h, mount, field, fmt, fmtDate, message, errorBox, table, uid, clearFieldErrors, placeFieldErrors,
  setFieldError} from '../dom.js';
import {summaryTable, betterDirection} from '../summary.js';
import {jobForm, jobPanel} from '../jobwatch.js';
import {normaliseSeries} from '../timeseries.js';
import {newPlot, purge, baseLayout, axis, PALETTE} from '../plots.js';
import {SIGNALS, readHeader, guessChannels, unitOf} from '../testcell.js';
import {wireDropZone, nameOrMark} from '../docupload.js';

const ref = (r) => (r && typeof r === 'object' && r.name ? `${r.name}${r.version ? ` v${r.version}` : ''}` : String(r || '—'));
const GUESS = '';       // mapping: the server guesses
const NOT_LOGGED = '-'; // mapping: null (not measured, no guess)

async function listRows() {
  const items = (await getJson('/api/v1/testruns')).testruns;
  return Promise.all(items.map(async (item) => {
    let content = {};
    try {
      content = await getJson(`/api/v1/testruns/${enc(item.name)}/versions/${item.latest_version}`);
    } catch { /* the row shows what the list has */ }
    const meta = content.meta || {};
    const box = h('input', {type: 'checkbox', value: `${item.name}:${item.latest_version}`, 'aria-label': `Select test run ${item.name}`});
    return h('tr', {'data-name': item.name}, h('td', {}, box),
      h('td', {}, h('a', {href: `#/testruns/${enc(item.name)}`}, item.name)), h('td', {class: 'num'}, item.latest_version),
      h('td', {}, ref(content.vehicle)), h('td', {}, ref(content.cycle)), h('td', {}, ref(content.calibration)),
      h('td', {}, meta.test_cell || '—'), h('td', {}, meta.date || fmtDate(item.updated_at)));
  }));
}

// The upload card. onStored(info) after a 201/200.
function uploader({vehicles, cycles, calibrations, onStored}) {
  let file = null;
  let columns = null;  // CSV/TSV header columns; null for MDF4
  const nameInput = h('input', {type: 'text', name: 'name', required: true, autocomplete: 'off', pattern: '[A-Za-z0-9._-]+'});
  const fileInput = h('input', {type: 'file', name: 'file', accept: '.csv,.tsv,.txt,.mf4,.mdf,.dat', class: 'visually-hidden',
    id: uid('file'), 'aria-label': 'Choose the test-run file', 'data-testid': 'testrun-file'});
  const chosen = h('p', {class: 'chosen', 'aria-live': 'polite'}, 'No file chosen.');
  const dropZone = h('div', {class: 'drop-zone file-row', 'data-testid': 'testrun-drop'},
    h('p', {}, 'Drop the measured run (CSV, TSV or ASAM MDF4) here, or '),
    h('label', {for: fileInput.id, class: 'button'}, 'choose a file…'), fileInput, chosen,
    h('span', {class: 'field-error', role: 'alert', hidden: true}));
  const vehicle = h('select', {name: 'meta.vehicle'}, vehicles.map((v) => h('option', {value: v.name}, `${v.name} (v${v.latest_version})`)));
  const cycle = h('select', {name: 'meta.cycle'},
    h('optgroup', {label: 'E&EC composites'}, h('option', {value: 'eec'}, 'eec'), h('option', {value: 'eec2'}, 'eec2')),
    h('optgroup', {label: 'Stored cycles'}, cycles.map((c) => h('option', {value: c.name}, `${c.name} (v${c.latest_version})`))));
  const calibration = h('select', {name: 'meta.calibration'}, h('option', {value: ''}, '— none —'),
    calibrations.map((c) => h('option', {value: c.name}, c.name)));
  const calVersion = h('select', {name: 'meta.calibration.version', disabled: true});
  calibration.addEventListener('change', async () => {
    calVersion.replaceChildren();
    calVersion.disabled = !calibration.value;
    if (!calibration.value) return;
    const info = await getJson(`/api/v1/calibrations/${enc(calibration.value)}`);
    calVersion.append(...info.versions.slice().reverse().map((x) => h('option', {value: x.version}, `v${x.version} (${x.state})`)));
  });
  const soc = h('input', {type: 'number', name: 'meta.initial_soc_pct', min: 0, max: 100, step: 0.1, inputmode: 'decimal'});
  const testCell = h('input', {type: 'text', name: 'meta.test_cell', autocomplete: 'off'});
  const date = h('input', {type: 'date', name: 'meta.date'});
  const notes = h('textarea', {name: 'meta.notes', rows: 2});
  const mapping = h('div', {class: 'mapping', 'data-testid': 'channel-mapping'});
  const status = h('div', {class: 'form-status'});
  const submit = h('button', {type: 'submit', class: 'primary', disabled: true}, 'Upload test run');
  const form = h('form', {class: 'card upload', novalidate: true, 'data-testid': 'testrun-upload', 'aria-labelledby': 'tr-upload'},
    h('h2', {id: 'tr-upload'}, 'Upload a test run'),
    field('Name', nameInput, 'letters, digits, . _ -').row, dropZone,
    h('div', {class: 'grid-2'}, field('Vehicle', vehicle).row, field('Cycle', cycle).row,
      field('Calibration', calibration, 'the one the car ran (optional)').row, field('Calibration version', calVersion).row,
      field('Initial SOC (%)', soc, 'when SOC is not logged').row, field('Test cell', testCell).row,
      field('Date', date).row),
    field('Notes', notes).row, mapping, status, h('div', {class: 'actions'}, submit));

  function renderMapping() {
    mapping.replaceChildren();
    if (!file) return;
    const guesses = columns ? guessChannels(columns) : {};
    const rows = SIGNALS.map(([signal, label]) => {
      let control;
      if (columns) {
        control = h('select', {name: `meta.channels.${signal}`, id: uid('ch'), 'data-signal': signal},
          h('option', {value: GUESS}, '— server guesses —'), h('option', {value: NOT_LOGGED}, '— not logged —'),
          columns.map((c) => h('option', {value: c.name, selected: guesses[signal] === c.name}, c.header || c.name)));
        if (!guesses[signal]) control.value = GUESS;
      } else {
        control = h('input', {type: 'text', name: `meta.channels.${signal}`, id: uid('ch'), 'data-signal': signal,
          placeholder: 'guessed by the server', autocomplete: 'off'});
      }
      const unit = h('input', {type: 'text', name: `meta.units.${signal}`, class: 'narrow', autocomplete: 'off',
        'aria-label': `Unit of ${label} (override)`});
      const shown = () => {
        const column = columns && columns.find((c) => c.name === control.value);
        unit.placeholder = column ? unitOf(column) || (signal === 'gear' ? '' : '?') : '';
      };
      control.addEventListener('change', shown);
      shown();
      return h('tr', {class: 'file-row', 'data-field': `/meta/channels/${signal}`, 'data-guessed': guesses[signal] ? 'true' : null},
        h('th', {scope: 'row'}, h('label', {for: control.id}, label), ' ', h('code', {}, signal)),
        h('td', {}, control, h('span', {class: 'field-error', role: 'alert', hidden: true})), h('td', {}, unit));
    });
    mapping.append(h('fieldset', {}, h('legend', {}, 'Channels'),
      h('p', {class: 'hint'}, columns
        ? 'Guessed from the header by name and unit, as the server guesses; the unit column overrides the file\'s unit.'
        : 'An MDF4 file: leave a signal empty and the server guesses it from the channel names and units.'),
      h('div', {class: 'table-scroll'}, h('table', {class: 'list compact'},
        h('thead', {}, h('tr', {}, ['Signal', 'File channel', 'Unit'].map((t) => h('th', {scope: 'col'}, t)))), h('tbody', {}, rows)))));
  }

  async function take(f) {
    submit.disabled = true;
    file = null;
    columns = null;
    status.replaceChildren();
    clearFieldErrors(form);
    const head = new Uint8Array(await f.slice(0, 8).arrayBuffer());
    const mdf = String.fromCharCode(...head.slice(0, 3)) === 'MDF' || /\.(mf4|mdf|dat)$/i.test(f.name);
    if (!mdf) {
      const header = readHeader(await f.text());
      if (!header) {
        setFieldError(dropZone, `${f.name}: no header line above the numbers was found`);
        return;
      }
      columns = header.columns;
    }
    file = f;
    chosen.textContent = `${f.name} (${mdf ? 'MDF4' : `${columns.length} columns`}, ${Math.round(f.size / 102.4) / 10} kB)`;
    if (!nameInput.value) nameInput.value = f.name.replace(/\.[^.]+$/, '').replace(/[^A-Za-z0-9._-]/g, '-');
    renderMapping();
    submit.disabled = false;
  }
  wireDropZone(dropZone, fileInput, take);

  function meta() {
    const m = {vehicle: vehicle.value, cycle: cycle.value};
    if (calibration.value) m.calibration = {name: calibration.value, version: Number(calVersion.value)};
    if (soc.value.trim() !== '') m.initial_soc_pct = Number(soc.value);
    for (const [key, input] of [['test_cell', testCell], ['date', date], ['notes', notes]]) {
      if (input.value.trim()) m[key] = input.value.trim();
    }
    const channels = {};
    const units = {};
    for (const control of mapping.querySelectorAll('[data-signal]')) {
      const v = control.value.trim();
      if (v === NOT_LOGGED && columns) channels[control.dataset.signal] = null;
      else if (v !== GUESS) channels[control.dataset.signal] = v;
    }
    for (const input of mapping.querySelectorAll('input[name^="meta.units."]')) {
      if (input.value.trim()) units[input.name.slice('meta.units.'.length)] = input.value.trim();
    }
    if (Object.keys(channels).length) m.channels = channels;
    if (Object.keys(units).length) m.units = units;
    return m;
  }

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    status.replaceChildren();
    clearFieldErrors(form);
    const name = nameOrMark(nameInput);
    if (!name) return;
    const body = new FormData();
    body.append('file', file, file.name);
    body.append('meta', JSON.stringify(meta()));
    submit.disabled = true;
    try {
      const response = await request('POST', `/api/v1/testruns/${enc(name)}`, {body});
      const info = await response.json();
      const verb = response.status === 201 ? 'Stored' : 'Unchanged: already stored as';
      status.append(message('ok', `${verb} test run ${info.name} version ${info.version}. `,
        h('a', {href: `#/testruns/${enc(info.name)}/${info.version}`, 'data-testid': 'open-testrun'}, 'Open it')));
      if (onStored) onStored(info);
    } catch (err) {
      const unplaced = err instanceof ApiError ? placeFieldErrors(form, err.fieldErrors) : [];
      const placed = err instanceof ApiError && unplaced.length < err.fieldErrors.length;
      status.append(placed ? message('error', `The server refused the test run: ${err.message}`) : errorBox(err));
    } finally {
      submit.disabled = !file;
    }
  });
  return form;
}

async function renderList(container) {
  const listEl = h('div', {});
  const refresh = async () => {
    try {
      const rows = await listRows();
      const compare = h('button', {type: 'button', class: 'primary', disabled: true}, 'Compare selected');
      const boxes = rows.map((tr) => tr.querySelector('input[type=checkbox]'));
      const ticked = () => boxes.filter((b) => b.checked).map((b) => b.value);
      for (const box of boxes) box.addEventListener('change', () => { compare.disabled = ticked().length < 2; });
      compare.addEventListener('click', () => { location.hash = `#/testruns?compare=${ticked().join(',')}`; });
      mount(listEl, rows.length
        ? [table(['', 'Name', 'Version', 'Vehicle', 'Cycle', 'Calibration', 'Test cell', 'Date'], rows, {class: 'list'}),
          h('div', {class: 'actions'}, h('span', {class: 'hint'}, 'Tick two or more to compare them (the first is the reference). '),
            compare)]
        : h('p', {class: 'empty'}, 'No test runs yet.'));
    } catch (err) {
      mount(listEl, errorBox(err));
    }
  };
  let side;
  if (can('write')) {
    const [vehicles, cycles, calibrations] = await Promise.all([
      getJson('/api/v1/vehicles').then((b) => b.vehicles),
      getJson('/api/v1/cycles').then((b) => b.cycles),
      getJson('/api/v1/calibrations').then((b) => b.calibrations)]);
    side = vehicles.length ? uploader({vehicles, cycles, calibrations, onStored: refresh})
      : h('aside', {class: 'card'}, message('info', 'A vehicle is needed first (Vehicles).'));
  } else {
    side = h('aside', {class: 'card'}, message('info', 'Your role may read test runs; uploading needs an engineer token.'));
  }
  mount(container, h('h1', {}, 'Test runs'),
    h('div', {class: 'two-col wide-left'},
      h('section', {class: 'card', 'aria-labelledby': 'tr-list', 'data-testid': 'testruns'}, h('h2', {id: 'tr-list'}, 'Stored test runs'), listEl),
      side));
  await refresh();
}

// The comparison figures (report.comparison): whole run, then one column per segment.
function comparisonTable(comparison) {
  const whole = comparison.whole || {};
  const segments = Array.isArray(comparison.segments) ? comparison.segments : [];
  // Fuel first, then SOC, speed, gears and shifts, engine on; anything new after them.
  const order = ['fuel_diff_pct', 'fuel_measured_g', 'fuel_simulated_g', 'final_soc_measured_pct', 'final_soc_simulated_pct',
    'soc_rmse_pct', 'speed_rmse_kph', 'app_rmse_pct', 'gear_agreement_pct', 'shifts_measured', 'shifts_simulated',
    'shift_count_diff', 'engine_on_time_measured_s', 'engine_on_time_simulated_s', 'engine_on_time_diff_s', 'samples'];
  const rank = (k) => (order.includes(k) ? order.indexOf(k) : order.length);
  const keys = Object.keys(whole).filter((k) => typeof whole[k] === 'number' || whole[k] === null)
    .sort((a, b) => rank(a) - rank(b) || a.localeCompare(b));
  const label = (k) => k.replace(/_pct$/, ' %').replace(/_kph$/, ' km/h').replace(/_g$/, ' g').replace(/_s$/, ' s').replace(/_/g, ' ');
  return h('div', {class: 'table-scroll'}, h('table', {class: 'summary', 'data-testid': 'comparison'},
    h('thead', {}, h('tr', {}, h('th', {scope: 'col'}, 'Figure'), h('th', {scope: 'col', class: 'num'}, 'whole run'),
      segments.map((s) => h('th', {scope: 'col', class: 'num'}, s.name)))),
    h('tbody', {}, keys.map((k) => h('tr', {'data-figure': k}, h('th', {scope: 'row'}, label(k)),
      h('td', {class: 'num'}, fmt(whole[k], k === 'samples' ? 0 : 2)),
      segments.map((s) => h('td', {class: 'num'}, fmt(s[k], k === 'samples' ? 0 : 2))))))));
}

// The Table-2 view (report.table: columns, rows {name, label, unit, values, diff_pct}): each
// column against the reference one, coloured by which way the metric is better.
export function tableTwo(t) {
  const refIndex = t.reference_column || 0;
  const cols = t.columns || [];
  const others = cols.map((c, i) => i).filter((i) => i !== refIndex);
  return h('div', {class: 'table-scroll'}, h('table', {class: 'summary', 'data-testid': 'table2'},
    h('caption', {}, `Differences relative to ${cols[refIndex] ? cols[refIndex].label : 'the reference'}`),
    h('thead', {}, h('tr', {}, h('th', {scope: 'col'}, 'Metric'), cols.map((c) => h('th', {scope: 'col', class: 'num'}, c.label)),
      others.map((i) => h('th', {scope: 'col', class: 'num'}, `${cols[i].label} vs ${cols[refIndex].label} %`)))),
    h('tbody', {}, (t.rows || []).map((row) => h('tr', {'data-metric': row.name},
      h('th', {scope: 'row'}, row.unit ? `${row.label} (${row.unit})` : row.label),
      row.values.map((v) => h('td', {class: 'num'}, fmt(v, 2))),
      others.map((i) => {
        const d = row.diff_pct[i];
        const verdict = typeof d === 'number' && Math.abs(d) >= 0.005 ? Math.sign(d) * betterDirection(row.name) : 0;
        return h('td', {class: `num${verdict > 0 ? ' better' : verdict < 0 ? ' worse' : ''}`,
          title: verdict > 0 ? 'better' : verdict < 0 ? 'worse' : null},
        typeof d === 'number' ? `${d > 0 ? '+' : ''}${fmt(d, 2)}` : '—');
      }))))));
}

// [measured name, simulated name, title, unit]: drawn when both series have values.
const OVERLAY = [
  ['speed_kph', 'speed_kph', 'Vehicle speed', 'km/h'], ['soc_pct', 'soc_pct', 'SOC', '%'], ['gear', 'gear', 'Gear', ''],
  ['engine_speed_rpm', 'engine_speed_rpm', 'Engine speed', 'rpm'], ['fuel_gps', 'fuel_gps', 'Fuel rate', 'g/s'],
  ['app_pct', 'app_pct', 'Accelerator pedal', '%'], ['engine_on', 'engine_on', 'Engine on', ''],
];

const hasValues = (values) => Array.isArray(values) && values.some((v) => v !== null && v !== undefined);
const numeric = (values) => values.map((v) => (typeof v === 'boolean' ? Number(v) : v));

// Measured and simulated traces of the signals both have, one row each on a shared time axis.
async function overlayPlot(el, measured, simulated) {
  const shown = OVERLAY.filter(([m, s]) => hasValues(measured.columns.get(m)) && hasValues(simulated.columns.get(s)));
  const data = [];
  shown.forEach(([m, s, title], i) => {
    const y = i ? `y${i + 1}` : 'y';
    const stepped = m === 'gear' || m === 'engine_on';
    const line = (width, dash, colour) => ({width, dash, color: colour, shape: stepped ? 'hv' : 'linear'});
    data.push({type: 'scatter', mode: 'lines', x: measured.time, y: numeric(measured.columns.get(m)), xaxis: 'x', yaxis: y,
      name: `measured ${title.toLowerCase()}`, legendgroup: 'measured', line: line(1.6, 'solid', PALETTE[0])});
    data.push({type: 'scatter', mode: 'lines', x: simulated.time, y: numeric(simulated.columns.get(s)), xaxis: 'x', yaxis: y,
      name: `simulated ${title.toLowerCase()}`, legendgroup: 'simulated', line: line(1.4, 'dash', PALETTE[1])});
  });
  const layout = baseLayout({height: 70 + 170 * shown.length, grid: {rows: shown.length, columns: 1, pattern: 'coupled'},
    hovermode: 'x unified', legend: {orientation: 'h', y: 1.02, yanchor: 'bottom'}, margin: {l: 64, r: 24, t: 40, b: 48},
    xaxis: axis('Time (s)')});
  shown.forEach(([, , title, unit], i) => { layout[i ? `yaxis${i + 1}` : 'yaxis'] = axis(unit ? `${title} (${unit})` : title); });
  el.dataset.signals = shown.map(([m]) => m).join(' ');
  await newPlot(el, {data, layout});
  return shown.length;
}

async function renderRun(container, {name, version}) {
  // GET .../{name} answers {content (the latest), versions}; .../versions/{v} the content.
  const info = version ? null : await getJson(`/api/v1/testruns/${enc(name)}`);
  const run = version ? await getJson(`/api/v1/testruns/${enc(name)}/versions/${version}`) : info.content;
  const v = Number(version) || Math.max(...info.versions.map((x) => x.version));
  const meta = run.meta || {};
  const result = h('div', {'aria-live': 'polite'});
  const status = h('div', {class: 'form-status'});
  const overlayEl = h('div', {class: 'plot overlay', role: 'figure', id: 'overlay-plot', 'data-testid': 'overlay',
    'aria-label': 'Measured and simulated traces over time'});
  let overlayPanel = null;
  const channelRows = (run.channels || []).map((c) => h('tr', {'data-signal': c.signal}, h('td', {}, h('code', {}, c.signal)),
    h('td', {}, c.channel), h('td', {}, c.unit || '—'), h('td', {}, c.guessed ? 'guessed' : 'mapped'), h('td', {class: 'num'}, c.samples)));

  const calibrations = can('write') ? (await getJson('/api/v1/calibrations')).calibrations : [];
  const calSelect = h('select', {name: 'calibration'}, calibrations.map((c) =>
    h('option', {value: c.name, selected: run.calibration && c.name === run.calibration.name}, c.name)));
  const calVersion = h('input', {type: 'number', name: 'calibration.version', min: 1, step: 1,
    value: run.calibration ? run.calibration.version : ''});
  const submit = h('button', {type: 'submit', class: 'primary'}, 'Compare with simulation');
  const form = h('form', {class: 'card', novalidate: true, 'data-testid': 'testrun-compare', 'aria-labelledby': 'tr-compare'},
    h('h2', {id: 'tr-compare'}, 'Compare with simulation'),
    h('p', {class: 'hint'}, 'Simulates the same vehicle, calibration, cycle and initial SOC and compares it with the measurement.'),
    h('div', {class: 'grid-2'}, field('Calibration', calSelect, 'default: the one the car ran').row,
      field('Calibration version', calVersion).row),
    status, h('div', {class: 'actions'}, submit));

  mount(container,
    h('p', {class: 'crumbs'}, h('a', {href: '#/testruns'}, 'Test runs')),
    h('h1', {}, `Test run ${name} v${v}`),
    h('p', {class: 'lead'}, `${ref(run.vehicle)} · calibration ${ref(run.calibration)} · cycle ${ref(run.cycle)}`
      + `${meta.test_cell ? ` · ${meta.test_cell}` : ''}${meta.date ? ` · ${meta.date}` : ''}`),
    meta.notes ? h('p', {}, meta.notes) : null,
    h('div', {class: 'two-col'},
      h('section', {class: 'card', 'aria-labelledby': 'tr-summary', 'data-testid': 'measured-summary'},
        h('h2', {id: 'tr-summary'}, 'Measured summary'), summaryTable([{label: 'measured', summary: run.measured}])),
      h('div', {},
        h('section', {class: 'card', 'aria-labelledby': 'tr-channels'}, h('h2', {id: 'tr-channels'}, 'Channels'),
          h('p', {class: 'hint'}, `${run.file ? `${run.file.name} (${run.file.format}, ${run.file.bytes} bytes)` : ''}`),
          table(['Signal', 'File channel', 'Unit', '', 'Samples'], channelRows, {class: 'list compact'})),
        can('write') ? form : message('info', 'Comparing with the simulation needs an engineer token.'))),
    result);

  const stop = jobForm({form, submit, status, result, type: 'testrun', label: 'Comparison progress',
    body: () => {
      const request = {type: 'testrun', testrun: {name, version: v}};
      if (calSelect.value) request.calibration = calVersion.value ? {name: calSelect.value, version: Number(calVersion.value)} : {name: calSelect.value};
      return request;
    },
    onSuccess: (done) => {
      const report = done.result.report;
      const cal = done.result.calibration;
      const overlayStatus = h('div', {});
      const el = h('div', {'data-testid': 'testrun-result'},
        h('section', {class: 'card', 'aria-labelledby': 'tr-traces'}, h('h2', {id: 'tr-traces'}, 'Measured and simulated traces'),
          overlayStatus, overlayEl),
        h('div', {class: 'two-col'},
          h('section', {class: 'card', 'aria-labelledby': 'tr-table2'},
            h('h2', {id: 'tr-table2', tabindex: '-1'}, `Table 2: measured against simulated (${cal.name} v${cal.version})`),
            tableTwo(report.table)),
          h('section', {class: 'card', 'aria-labelledby': 'tr-comparison'}, h('h2', {id: 'tr-comparison'}, 'Comparison'),
            comparisonTable(report.comparison || {}))));
      // The job's result holds summaries, not traces: the simulated traces come from a
      // simulate job with the same inputs (a stored run, linked), drawn over the measured.
      (async () => {
        try {
          const cycleRef = run.cycle && run.cycle.composite ? run.cycle.name : {name: run.cycle.name, version: run.cycle.version};
          const soc = report.simulated && typeof report.simulated.initial_soc_pct === 'number'
            ? report.simulated.initial_soc_pct : run.measured.initial_soc_pct;
          const job = await postJson('/api/v1/jobs', {type: 'simulate', vehicle: {name: run.vehicle.name, version: run.vehicle.version},
            calibration: {name: cal.name, version: cal.version}, cycle: cycleRef, initial_soc_pct: soc});
          if (overlayPanel) overlayPanel.stop();
          overlayPanel = jobPanel({...job, type: 'simulate'}, {label: 'Simulated traces'});
          overlayStatus.replaceChildren(overlayPanel.el);
          const sim = await overlayPanel.done;
          if (sim.status !== 'succeeded') return;
          const runId = sim.result.run_id;
          const [measured, simulated] = await Promise.all([
            getJson(`/api/v1/testruns/${enc(name)}/versions/${v}/timeseries?format=json`).then(normaliseSeries),
            getJson(`/api/v1/runs/${runId}/timeseries?format=json`).then(normaliseSeries)]);
          overlayStatus.replaceChildren(h('p', {class: 'hint'}, 'Measured solid, simulated dashed; the simulation is ',
            h('a', {href: `#/runs/${runId}`, 'data-testid': 'simulated-run'}, `run ${runId}`), '.'));
          await overlayPlot(overlayEl, measured, simulated);
        } catch (err) {
          overlayStatus.replaceChildren(errorBox(err));
        }
      })();
      return {el, focus: el.querySelector('#tr-table2')};
    }});
  return () => {
    stop();
    if (overlayPanel) overlayPanel.stop();
    purge(overlayEl);
  };
}

// Two or more test runs side by side (Table-2 style, e.g. a candidate calibration against
// the stock one): their measured summaries with % differences against the first, coloured
// better/worse per metric. `compare`: "name:version,name:version,...".
async function renderCompare(container, compare) {
  const keys = compare.split(',').filter(Boolean).map((item) => {
    const [name, version] = item.split(':');
    return {name, version: Number(version)};
  });
  const runs = await Promise.all(keys.map(({name, version}) => getJson(`/api/v1/testruns/${enc(name)}/versions/${version}`)));
  const label = (i) => `${keys[i].name} v${keys[i].version}`;
  mount(container,
    h('p', {class: 'crumbs'}, h('a', {href: '#/testruns'}, 'Test runs')),
    h('h1', {}, `Compare test runs ${keys.map((k, i) => label(i)).join(', ')}`),
    h('section', {class: 'card', 'data-testid': 'testrun-compare-table'},
      table(['Test run', 'Vehicle', 'Calibration', 'Cycle', 'Test cell'], runs.map((r, i) => h('tr', {},
        h('td', {}, h('a', {href: `#/testruns/${enc(keys[i].name)}/${keys[i].version}`}, label(i))), h('td', {}, ref(r.vehicle)),
        h('td', {}, ref(r.calibration)), h('td', {}, ref(r.cycle)), h('td', {}, (r.meta || {}).test_cell || '—'))),
      {class: 'list compact'}),
      summaryTable(runs.map((r, i) => ({label: label(i), summary: r.measured})))));
}

export async function render(container, params, query) {
  if (params.name) return renderRun(container, params);
  if (query && query.get('compare')) return renderCompare(container, query.get('compare'));
  return renderList(container);
}
