// Calibrations: the list, and one version: shift lines over APP × speed (upshift solid,
// downshift dashed) with a SOC slider across the 3-D layers, the gear map as a heat map,
// a diff against another version, editing into a new draft (engineer role, the edits and
// their highlights: calibration_edit.js), release (releaser role) and downloads in every
// format.
import {getJson, postJson, request, can, enc, session} from '../api.js';
import {h, mount, table, fmtDate, fmt, field, message, errorBox, saveBlob, setFieldError} from '../dom.js';
import {loadPlotly, CONFIG, shiftLineTraces, shiftLineLayout, shiftLegend, gearMapTrace, gearMapLayout, purge} from '../plots.js';
import {perf} from '../perf.js';
import {jobPanel} from '../jobwatch.js';
import {paramDoc} from '../paramdocs.js';
import {calibrationUploader} from '../calupload.js';
import {editSection, editedCard, editsTable, editHighlights} from './calibration_edit.js';

const FORMATS = [
  ['json', 'JSON'], ['csv', 'CSV'], ['m', 'MATLAB .m'], ['h', 'C header .h'], ['dcm', 'DCM (INCA/CANape)'], ['cdfx', 'CDFX (ASAM)'],
];

// The latest version's latest validation (issue 17): passed or failed (how many cases), on
// another vehicle, linked to the version's checklist.
function validationCell(c) {
  const v = c.validation;
  if (!v) return h('td', {'data-validation': 'none'}, 'never validated');
  const cases = `${v.cases} case${v.cases === 1 ? '' : 's'}`;
  const text = v.passed ? `passed (${cases})` : `failed (${v.failed_cases} of ${cases})`;
  return h('td', {'data-validation': v.passed ? 'passed' : 'failed'},
    h('a', {href: `#/calibrations/${enc(c.name)}/${c.latest_version}`, class: v.passed ? 'ok' : 'bad'}, text),
    v.own_vehicle ? '' : ' ⚠ on another vehicle', h('span', {class: 'hint'}, ` ${fmtDate(v.created_at)}`));
}

// The gap to the DP optimum of the cases that recorded one ("udds from 35 %: 2.4 %").
function gapCell(v) {
  const gaps = v ? v.gap_to_dp : [];
  return h('td', {'data-gap': gaps.length ? gaps.map((g) => g.gap_to_dp_pct).join(' ') : ''},
    gaps.length ? gaps.map((g) => `${g.cycle} from ${fmt(g.initial_soc_pct, 0)} %: ${fmt(g.gap_to_dp_pct, 1)} %`).join('; ') : '—');
}

async function renderList(container) {
  const body = await getJson('/api/v1/calibrations');
  const rows = body.calibrations.map((c) => h('tr', {'data-name': c.name},
    h('td', {}, h('a', {href: `#/calibrations/${enc(c.name)}`}, c.name)),
    h('td', {}, c.vehicle ? h('a', {href: `#/vehicles/${enc(c.vehicle.name)}/${c.vehicle.version}`}, `${c.vehicle.name} v${c.vehicle.version}`) : '—'),
    h('td', {}, c.soc_dependent === true ? '3-D (SOC)' : c.soc_dependent === false ? '2-D' : '—'),
    h('td', {class: 'num'}, c.latest_version),
    h('td', {}, c.state ? h('span', {class: `state state-${c.state}`}, c.state) : '—'),
    h('td', {class: 'num'}, c.released_version ?? '—'),
    validationCell(c), gapCell(c.validation),
    h('td', {}, fmtDate(c.updated_at))));
  const list = h('section', {class: 'card', 'data-testid': 'calibrations'},
    rows.length ? table(['Name', 'Vehicle', 'Schedule', 'Latest version', 'State', 'Released version', 'Latest validation',
      'Gap to DP', 'Updated'], rows, {class: 'list'})
      : h('p', {class: 'empty'}, 'No calibrations yet. ', can('write') ? h('a', {href: '#/generate'}, 'Generate one.') : ''));
  // The upload opens the stored version (calupload.js).
  mount(container, h('h1', {}, 'Calibrations'), can('write')
    ? h('div', {class: 'two-col wide-left'}, list, calibrationUploader({onStored: (info) => {
      location.hash = `#/calibrations/${enc(info.name)}/${info.version}`;
    }}))
    : list);
}

// The parameters panel: each parameter with its value, what it means in words, its unit
// and the equation it comes from (paramdocs.js); then the source versions.
function paramsTable(calibration) {
  const rows = [];
  const walk = (prefix, obj) => {
    for (const [key, value] of Object.entries(obj || {})) {
      const name = prefix ? `${prefix}.${key}` : key;
      if (value && typeof value === 'object' && !Array.isArray(value)) walk(name, value);
      else {
        const shown = Array.isArray(value) ? (value.length > 8 ? `${value.length} values ${value[0]}…${value.at(-1)}` : value.join(', ')) : String(value);
        const doc = paramDoc(name);
        rows.push(h('tr', {'data-param': name}, h('th', {scope: 'row'}, h('code', {}, name)), h('td', {class: 'num'}, shown),
          h('td', {}, doc ? doc[1] : ''), h('td', {}, doc ? doc[0] : ''), h('td', {class: 'eq'}, doc ? doc[2] : '')));
      }
    }
  };
  walk('generation', calibration.schedule.params);
  walk('torque_split', calibration.torque_split);
  walk('shift_logic', calibration.shift_logic);
  // The edits of an edited version have their own card (calibration_edit.js).
  const {edit, ...source} = calibration.source || calibration.schedule.source || {};
  walk('source', edit ? {...source, 'edit.from_version': edit.from_version} : source);
  return h('div', {class: 'table-scroll'}, h('table', {class: 'list compact params', 'data-testid': 'params'},
    h('thead', {}, h('tr', {}, ['Parameter', 'Value', 'Unit', 'What it does', 'From'].map((t) => h('th', {scope: 'col'}, t)))),
    h('tbody', {}, rows)));
}

// The diff against another version: gear-map cells changed per SOC layer, the shift-line
// changes of the layer on the slider (update() follows the slider), changed parameters;
// optionally the other version's shift lines drawn in grey (onGhost). For an edited version
// (`edit`: its source.edit) the version it was edited from is chosen first and the diff
// lists the edits.
function diffSection(name, v, versions, currentSoc, onGhost, edit = null) {
  const others = versions.filter((x) => x.version !== v);
  const out = h('div', {'aria-live': 'polite'});
  const lineBox = h('div', {});
  let diff = null;
  let against = 0;
  const section = h('section', {class: 'card', 'aria-labelledby': 'diff-title'}, h('h2', {id: 'diff-title'}, 'Diff against another version'));
  if (!others.length) {
    section.append(h('p', {class: 'empty'}, 'There is no other version to compare with.'));
    return {el: section, update() {}, preselect() {}};
  }
  const select = h('select', {id: 'diff-against'}, h('option', {value: ''}, '— choose a version —'),
    others.map((x) => h('option', {value: x.version}, `v${x.version} (${x.state})`)));
  const overlay = h('input', {type: 'checkbox', id: 'diff-overlay', checked: true});
  const renderLines = () => {
    if (!diff) return;
    const soc = currentSoc();
    const lines = (diff.shift_lines || []).filter((x) => Math.abs(x.soc_pct - soc) < 1e-9).map((x) => h('tr', {},
      h('td', {}, x.pair), h('td', {}, x.direction), h('td', {class: 'num'}, fmt(x.max_change_kph, 2)), h('td', {class: 'num'}, fmt(x.at_app_pct, 0))));
    mount(lineBox, h('h3', {}, `Shift lines at SOC ${soc} %`),
      lines.length ? table(['Pair', 'Direction', 'Largest change km/h', 'at APP %'], lines, {class: 'list compact'})
        : h('p', {}, 'No shift line changed in this layer.'));
  };
  const show = async () => {
    out.replaceChildren();
    diff = null;
    if (!select.value) { onGhost(null); return; }
    against = Number(select.value);
    try {
      const [d, other] = await Promise.all([
        getJson(`/api/v1/calibrations/${enc(name)}/versions/${v}/diff?against=${against}`),
        getJson(`/api/v1/calibrations/${enc(name)}/versions/${against}`)]);
      diff = d;
      onGhost(overlay.checked ? other.calibration.schedule : null);
      const cells = (diff.gear_map || []).map((g) => h('tr', {}, h('td', {class: 'num'}, g.soc_pct), h('td', {class: 'num'}, g.changed_cells)));
      const params = (diff.params || []).map((p) => h('tr', {}, h('td', {}, h('code', {}, p.name)), h('td', {}, JSON.stringify(p.from)), h('td', {}, JSON.stringify(p.to))));
      out.append(
        h('h3', {}, `v${v} against v${against}`),
        params.length ? table(['Parameter', `v${against}`, `v${v}`], params, {class: 'list compact'}) : h('p', {}, 'Same parameters.'),
        cells.length ? table(['SOC %', 'Gear-map cells changed'], cells, {class: 'list compact'}) : h('p', {}, 'Gear maps identical.'),
        lineBox,
        edit && against === edit.from_version ? h('div', {'data-testid': 'diff-edits'},
          h('h3', {}, `The edits that made v${v} from v${against}`), editsTable(edit)) : null);
      renderLines();
    } catch (err) {
      out.append(errorBox(err));
    }
  };
  select.addEventListener('change', show);
  overlay.addEventListener('change', show);
  section.append(h('div', {class: 'toolbar'}, h('label', {for: 'diff-against'}, 'Against'), select,
    h('label', {class: 'check', for: 'diff-overlay'}, overlay, ' draw its shift lines in grey')), out);
  const preselect = () => {
    if (!edit || !others.some((x) => x.version === edit.from_version)) return;
    select.value = String(edit.from_version);
    show();
  };
  return {el: section, update: renderLines, preselect};
}

// The release gate's evidence: the latest validation's checklist (each case with its checks
// and a link to its run) and, for engineers, a button that runs the deployment's checklist.
const CHECKS = ['charge_sustaining', 'trace', 'hunting', 'energy_balance'];

function gateOpen(version) {
  const v = version.validation;
  return Boolean(v && v.passed && !v.vehicle_mismatch);
}

function validationSection(name, version, onValidated) {
  const v = version.validation;
  const card = h('section', {class: 'card', 'data-testid': 'validation', 'aria-labelledby': 'validation-title'},
    h('h2', {id: 'validation-title'}, 'Validation'));
  if (!v) {
    card.append(h('p', {'data-testid': 'validation-state'},
      'Not validated: a release needs a passed validation (the deployment\'s checklist on the vehicle the calibration was made for) or an override reason.'));
  } else {
    const who = `job ${v.job_id}, ${fmtDate(v.created_at)}, on ${v.vehicle.name} v${v.vehicle.version}`;
    card.append(v.passed
      ? message('ok', `Passed every check (${who}).`)
      : message('error', `Failed ${v.failures.length} check(s) (${who}).`));
    card.lastChild.dataset.testid = 'validation-state';
    if (v.vehicle_mismatch) card.append(message('error', `Ran on another vehicle (${v.vehicle_mismatch}): it does not open the release gate.`));
    const mark = (check) => check
      ? h('td', {class: check.passed ? 'ok' : 'bad', title: check.detail, 'data-check': check.name}, `${check.passed ? '✓' : '✗'} ${fmt(check.measured)} ${check.unit}`)
      : h('td', {}, '—');
    const rows = v.cases.map((c) => h('tr', {'data-case': `${c.cycle}@${c.initial_soc_pct}`, class: c.passed ? null : 'failed'},
      h('td', {}, h('a', {href: `#/runs/${c.run_id}`}, c.cycle)), h('td', {class: 'num'}, `${fmt(c.initial_soc_pct)} %`),
      ...CHECKS.map((n) => mark(c.checks.find((k) => k.name === n))), h('td', {}, c.passed ? 'pass' : 'fail')));
    card.append(table(['Cycle', 'Initial SOC', 'Charge sustaining', 'Trace', 'Hunting', 'Energy balance', 'Case'], rows, {class: 'list', 'data-testid': 'checklist'}));
    if (v.failures.length) card.append(h('ul', {class: 'failures'}, v.failures.map((f) => h('li', {}, f))));
  }
  if (can('write') && version.state !== 'released') {
    const status = h('div', {});
    const button = h('button', {type: 'button'}, v ? 'Validate again' : 'Validate');
    button.addEventListener('click', async () => {
      button.disabled = true;
      status.replaceChildren();
      try {
        const job = await postJson('/api/v1/jobs', {type: 'validate', calibration: {name, version: version.version}});
        const panel = jobPanel(job, {label: 'Validation progress'});
        status.append(panel.el);
        const done = await panel.done;
        if (done.status === 'succeeded') { onValidated(); return; }
      } catch (err) {
        status.append(errorBox(err));
      }
      button.disabled = false;
    });
    card.append(h('div', {class: 'actions'}, button), status);
  }
  return card;
}

function releaseSection(name, version, onReleased) {
  if (version.state === 'released') {
    const override = version.release_override_reason;
    return h('section', {class: 'card'}, h('h2', {}, 'Release'),
      message('ok', `Released by ${version.released_by || '—'} on ${fmtDate(version.released_at)}: ${version.release_note || ''}`),
      override ? message('error', `Released without a passed validation. Reason: ${override}`) : null);
  }
  if (!can('release')) {
    return h('section', {class: 'card'}, h('h2', {}, 'Release'), h('p', {}, 'Draft. Releasing needs a releaser token.'));
  }
  const open = gateOpen(version);
  const note = h('textarea', {name: 'note', rows: 2, required: true, class: 'wide'});
  const reason = h('textarea', {name: 'override_reason', rows: 2, required: true, class: 'wide'});
  const confirm = h('input', {type: 'checkbox', name: 'confirm', id: 'release-confirm'});
  const status = h('div', {});
  const button = h('button', {type: 'submit', class: 'primary'}, `Release v${version.version}`);
  const form = h('form', {class: 'card', novalidate: true, 'data-testid': 'release'}, h('h2', {}, 'Release'),
    field('Release note', note, 'why this version goes to vehicles').row,
    open ? null : field('Override reason', reason, 'the checklist did not pass: why this version goes out anyway (stored with the release)').row,
    h('div', {class: 'field'}, h('label', {class: 'check', for: 'release-confirm'}, confirm,
      open ? ' I have read the checklist; release this version to vehicles'
        : ' Release without a passed validation')),
    status, h('div', {class: 'actions'}, button));
  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    status.replaceChildren();
    setFieldError(note, '');
    setFieldError(reason, '');
    if (!note.value.trim()) { setFieldError(note, 'A release note is required.'); note.focus(); return; }
    if (!open && !reason.value.trim()) { setFieldError(reason, 'An override reason is required.'); reason.focus(); return; }
    if (!confirm.checked) { status.append(message('error', 'Confirm the release first.')); confirm.focus(); return; }
    button.disabled = true;
    const body = {note: note.value.trim()};
    if (!open) body.override_reason = reason.value.trim();
    try {
      await postJson(`/api/v1/calibrations/${enc(name)}/versions/${version.version}/release`, body);
      onReleased();
    } catch (err) {
      status.append(errorBox(err));
      button.disabled = false;
    }
  });
  return form;
}

function downloadsSection(name, v) {
  const status = h('div', {'aria-live': 'polite'});
  const buttons = FORMATS.map(([format, label]) => h('button', {type: 'button', 'data-format': format, onclick: async () => {
    status.replaceChildren();
    try {
      const response = await request('GET', `/api/v1/calibrations/${enc(name)}/versions/${v}/export?format=${format}`);
      const disposition = response.headers.get('content-disposition') || '';
      const m = disposition.match(/filename="?([^";]+)"?/);
      saveBlob(await response.blob(), m ? m[1] : `${name}_v${v}.${format}`);
    } catch (err) {
      status.append(errorBox(err));
    }
  }}, label));
  return h('section', {class: 'card', 'data-testid': 'downloads'}, h('h2', {}, 'Download'), h('div', {class: 'button-row'}, buttons), status);
}

// Vehicle tokens read released versions only: the newest released one, no version list.
async function versionsOf(name) {
  if (session.user && session.user.role === 'vehicle') {
    return [await getJson(`/api/v1/calibrations/${enc(name)}/released`)];
  }
  return (await getJson(`/api/v1/calibrations/${enc(name)}`)).versions || [];
}

// The vehicle role's start page: the calibrations with a released version (the list the
// server gives a vehicle token), and a look-up by name.
export async function renderReleasedLookup(container) {
  const body = await getJson('/api/v1/calibrations');
  const released = body.calibrations.filter((c) => c.released_version);
  const rows = released.map((c) => h('tr', {'data-name': c.name},
    h('td', {}, h('a', {href: `#/calibrations/${enc(c.name)}/${c.released_version}`}, c.name)),
    h('td', {class: 'num'}, c.released_version)));
  const input = h('input', {type: 'text', name: 'name', required: true, autocomplete: 'off', list: 'released-names'});
  const form = h('form', {class: 'card narrow'}, h('h2', {}, 'Open by name'),
    field('Calibration name', input, 'vehicle tokens read released versions only').row,
    h('datalist', {id: 'released-names'}, released.map((c) => h('option', {value: c.name}))),
    h('div', {class: 'actions'}, h('button', {type: 'submit', class: 'primary'}, 'Open')));
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    if (input.value.trim()) location.hash = `#/calibrations/${enc(input.value.trim())}`;
  });
  mount(container, h('h1', {}, 'Released calibrations'),
    h('section', {class: 'card', 'data-testid': 'released-list'},
      rows.length ? table(['Name', 'Released version'], rows, {class: 'list'})
        : h('p', {class: 'empty'}, 'No calibration has been released yet.')),
    form);
}

async function renderVersion(container, {name, version}) {
  const vehicleRole = Boolean(session.user && session.user.role === 'vehicle');
  const versions = await versionsOf(name);
  const latest = versions.reduce((m, x) => Math.max(m, x.version), 0);
  const v = version ? Number(version) : latest;
  const t0 = performance.now();
  const doc = await getJson(`/api/v1/calibrations/${enc(name)}/versions/${v}`);
  const meta = versions.find((x) => x.version === v) || doc;
  const calibration = doc.calibration;
  const schedule = calibration.schedule;
  const layers = schedule.soc_pct.length;
  let layer = Math.max(0, schedule.soc_pct.findIndex((s) => Math.abs(s - 35) < 1e-9));
  if (layer < 0 || layer >= layers) layer = 0;
  let ghost = null;
  const hiddenPairs = new Set();
  let ready = false;    // the first draw is done
  let busy = false;     // a redraw is running
  let pending = null;   // the next redraw: {start, value, silent}

  const versionSelect = h('select', {id: 'cal-version'}, versions.slice().reverse().map((x) =>
    h('option', {value: x.version, selected: x.version === v}, `v${x.version} — ${x.state} — ${fmtDate(x.created_at)}`)));
  versionSelect.addEventListener('change', () => { location.hash = `#/calibrations/${enc(name)}/${versionSelect.value}`; });
  const slider = h('input', {type: 'range', id: 'soc-layer', min: 0, max: layers - 1, step: 1, value: layer,
    disabled: layers < 2, 'aria-valuetext': `SOC ${schedule.soc_pct[layer]} %`, list: 'soc-layer-marks'});
  const marks = h('datalist', {id: 'soc-layer-marks'}, schedule.soc_pct.map((s, i) => h('option', {value: i, label: `${s}`})));
  const socValue = h('output', {for: 'soc-layer', class: 'soc-value'}, `${schedule.soc_pct[layer]} %`);
  const shiftPlot = h('div', {class: 'plot tall', id: 'shift-lines', 'data-testid': 'shift-lines', role: 'figure',
    'aria-label': 'Shift lines: accelerator pedal over vehicle speed'});
  const gearPlot = h('div', {class: 'plot', id: 'gear-map', 'data-testid': 'gear-map', role: 'figure',
    'aria-label': 'Gear map heat map over accelerator pedal and vehicle speed'});
  const layerList = h('p', {class: 'hint'}, layers > 1
    ? `${layers} SOC layers: ${schedule.soc_pct.join(', ')} %. Use the slider (arrow keys) to move across them.`
    : `A 2-D schedule (one layer at SOC ${schedule.soc_pct[0]} %).`);

  const rerender = () => renderVersion(container, {name, version: v});
  const redrawSilently = () => {
    if (!ready) return;  // the first draw picks it up
    pending = {start: performance.now(), value: layer, silent: true};
    if (!busy) redraw();
  };
  const edited = doc.source && typeof doc.source === 'object' && doc.source.edit ? doc.source.edit : null;
  const diff = diffSection(name, v, versions, () => schedule.soc_pct[layer], (other) => {
    ghost = other;
    redrawSilently();
  }, edited);
  const editor = can('write') && !vehicleRole ? editSection({name, version: v, schedule, layer: () => layer,
    redraw: redrawSilently, onSaved: (n) => { location.hash = `#/calibrations/${enc(name)}/${n}`; }}) : null;
  const legend = shiftLegend(schedule.gears, (pair, shown) => {
    if (shown) hiddenPairs.delete(pair);
    else hiddenPairs.add(pair);
    redrawSilently();
  });
  mount(container,
    h('p', {class: 'crumbs'}, vehicleRole ? h('a', {href: '#/released'}, 'Released calibrations')
      : h('a', {href: '#/calibrations'}, 'Calibrations')),
    h('h1', {}, `Calibration ${name} v${v}`),
    h('div', {class: 'toolbar'}, h('label', {for: 'cal-version'}, 'Version'), versionSelect,
      h('span', {class: `state state-${meta.state}`, 'data-testid': 'cal-state'}, meta.state),
      h('span', {class: 'hint'}, `${schedule.gears} gears · APP ${schedule.app_pct.length} × speed ${schedule.speed_kph.length} points`),
      can('write') ? h('a', {class: 'button', href: `#/simulate?calibration=${enc(name)}&version=${v}`}, 'Simulate with it…') : null),
    h('section', {class: 'card'},
      h('div', {class: 'toolbar'}, h('label', {for: 'soc-layer'}, 'SOC layer'), slider, marks, socValue),
      layerList,
      h('div', {class: 'plots-2'}, h('div', {}, shiftPlot,
        h('p', {class: 'hint'}, 'Upshift solid, downshift dashed, one colour per gear pair (buttons show or hide a pair; '
          + 'a compared version is grey):'), legend), gearPlot)),
    edited ? editedCard(name, edited) : null,
    editor ? editor.el : null,
    h('div', {class: 'two-col'},
      vehicleRole ? null : diff.el,
      h('div', {}, validationSection(name, doc, rerender), releaseSection(name, doc, rerender), downloadsSection(name, v))),
    h('section', {class: 'card', 'aria-labelledby': 'params-title'}, h('h2', {id: 'params-title'}, 'Parameters'),
      h('details', {}, h('summary', {}, 'Every parameter, what it does and where it comes from'), paramsTable(calibration))));

  const Plotly = await loadPlotly();
  // The ring of the point being edited can be dragged (shape positions editable).
  const shiftConfig = editor ? {...CONFIG, edits: {shapePosition: true}} : CONFIG;
  async function draw() {
    const marks = editHighlights(edited, schedule, layer);
    const traces = shiftLineTraces(schedule, layer, {ghost, hidden: hiddenPairs});
    if (marks.trace) traces.push(marks.trace);
    await Promise.all([
      Plotly.react(shiftPlot, traces, {...shiftLayout, shapes: editor ? editor.shapes(layer) : []}, shiftConfig),
      Plotly.react(gearPlot, [gearMapTrace(schedule, layer)], {...gearLayout, shapes: marks.shapes}, CONFIG)]);
    shiftPlot.dataset.layer = String(layer);
    shiftPlot.dataset.socPct = String(schedule.soc_pct[layer]);
  }
  const shiftLayout = shiftLineLayout(schedule);
  const gearLayout = gearMapLayout(schedule);
  await draw();
  await new Promise(requestAnimationFrame);
  ready = true;
  if (editor) {
    shiftPlot.on('plotly_click', (e) => editor.click(e));
    shiftPlot.on('plotly_relayout', (e) => editor.relayout(e));
  }
  diff.preselect();
  perf.record('calibration_first_render_ms', performance.now() - t0);

  // Slider moves are coalesced: while a redraw runs, only the newest position is kept, and
  // the time from that input to the painted frame is recorded.
  async function redraw() {
    busy = true;
    while (pending) {
      const {start, value, silent} = pending;
      pending = null;
      layer = value;
      await draw();
      diff.update();
      await new Promise(requestAnimationFrame);
      if (silent) continue;
      perf.record('soc_slider_redraw_ms', performance.now() - start);
    }
    busy = false;
  }
  slider.addEventListener('input', () => {
    const value = Number(slider.value);
    socValue.textContent = `${schedule.soc_pct[value]} %`;
    slider.setAttribute('aria-valuetext', `SOC ${schedule.soc_pct[value]} %`);
    pending = {start: performance.now(), value};
    if (ready && !busy) redraw();
  });
  return () => { purge(shiftPlot); purge(gearPlot); };
}

export async function render(container, params) {
  if (params.released) return renderReleasedLookup(container);
  return params.name ? renderVersion(container, params) : renderList(container);
}
