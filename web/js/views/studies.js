// Studies (#/studies, linked from Jobs): forms for the long jobs — sweep, dp, optimize,
// calibrate and compare — each submitted as a job and followed with a progress bar, the
// server's field errors shown at their controls, and the result as a table: a sweep's
// columns against the first, the DP optimum with a calibration's gap to it, the optimized
// or calibrated version (linked) with its report, and the comparison of strategies ×
// schedules with the gap to the DP per cycle.
import {getJson, can, enc} from '../api.js';
import {h, mount, field, message, fmt, uid, table} from '../dom.js';
import {jobForm} from '../jobwatch.js';
import {summaryTable} from '../summary.js';
import {tableTwo} from './testruns.js';

const KINDS = [
  ['compare', 'Compare strategies', 'Strategies × schedules (and stored calibrations) on cycles × initial SOCs, each against the DP optimum at the same end SOC.'],
  ['calibrate', 'Calibrate a strategy', 'Tunes an online strategy (adaptive ECMS by default) and picks its schedule against the DP optimum; stores the result as the next draft of a calibration.'],
  ['sweep', 'Sweep', 'Every calibration × cycle × initial SOC simulated into one table, each column against the first.'],
  ['dp', 'DP optimum', 'The dynamic-programming optimum of one cycle, and a calibration\'s gap to it.'],
  ['optimize', 'Optimize a calibration', 'Searches a calibration\'s cost-function weights on cycles; stores the best as its next version with its gap to the DP.'],
];
const STRATEGIES = [['cost', 'Paper\'s cost function'], ['ecms', 'ECMS'], ['aecms', 'Adaptive ECMS']];
const SCHEDULES = [['eq12-2d', 'Eq 12, 2-D'], ['eq12-3d', 'Eq 12, 3-D (SOC-dependent)'], ['dp-2d', 'DP-derived 2-D'], ['dp-3d', 'DP-derived 3-D']];

// A group of checkboxes sharing `name`, inside a .field row so that an error at /name/i
// (placeFieldErrors tries "name.i", then "name") shows under the group.
function checks(labelText, name, options, checked, hint) {
  const boxes = options.map(([value, text]) => {
    const id = uid('c');
    return h('label', {class: 'check', for: id},
      h('input', {type: 'checkbox', id, name, value, checked: checked.includes(value)}), ` ${text}`);
  });
  const legendId = uid('g');
  const row = h('div', {class: 'field', role: 'group', 'aria-labelledby': legendId},
    h('span', {class: 'label', id: legendId}, labelText), h('div', {class: 'check-list'}, boxes),
    hint ? h('span', {class: 'hint'}, hint) : null,
    h('span', {class: 'field-error', role: 'alert', hidden: true}));
  return {row, values: () => [...row.querySelectorAll('input:checked')].map((b) => b.value)};
}

// "30, 35, 40" → [30, 35, 40]; what is not a number is sent as is so the server names it.
function numberList(text) {
  return text.split(/[,\s]+/).filter(Boolean).map((t) => (Number.isFinite(Number(t)) ? Number(t) : t));
}

function cycleOptions(cycles) {
  return [['eec', 'eec (E&EC composite)'], ['eec2', 'eec2 (two passes)'], ...cycles.map((c) => [c.name, c.name])];
}

// A calibration and its version: the version select fills per calibration.
function calibrationPicker(calibrations, name = 'calibration') {
  const cal = h('select', {name}, calibrations.map((c) => h('option', {value: c.name}, c.name)));
  const version = h('select', {name: `${name}.version`});
  const load = async () => {
    version.replaceChildren();
    if (!cal.value) return;
    const info = await getJson(`/api/v1/calibrations/${enc(cal.value)}`);
    version.append(...info.versions.slice().reverse().map((v) => h('option', {value: v.version}, `v${v.version} (${v.state})`)));
  };
  cal.addEventListener('change', load);
  return {rows: [field('Calibration', cal).row, field('Version', version).row], load,
    value: () => ({name: cal.value, version: Number(version.value)})};
}

function link(calibration) {
  return h('a', {class: 'button primary', 'data-testid': 'open-calibration',
    href: `#/calibrations/${enc(calibration.name)}/${calibration.version}`}, `Open ${calibration.name} v${calibration.version}`);
}

// The comparison rows (a compare job's table, a calibrate report's runs): first the gap to
// the DP per entry and cycle (mean over the initial SOCs; the colour says how far), then
// every row with its columns.
export function comparisonView(rows, columns) {
  const cycles = [...new Set(rows.map((r) => r.cycle))];
  const entries = [...new Set(rows.map((r) => `${r.strategy} · ${r.schedule}`))];
  const mean = (xs) => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : NaN);
  const gapCell = (gap, sustained) => h('td', {class: `num ${gap <= 3 ? 'better' : gap > 5 ? 'worse' : ''}`,
    title: sustained ? null : 'not charge sustaining on every SOC'}, Number.isFinite(gap) ? `${fmt(gap, 2)}${sustained ? '' : ' *'}` : '—');
  const pivot = h('table', {class: 'summary', 'data-testid': 'gap-per-cycle'},
    h('caption', {}, 'Gap to the DP optimum at the same end SOC, % (mean over the initial SOCs; * = a run missed the charge-sustaining band)'),
    h('thead', {}, h('tr', {}, h('th', {scope: 'col'}, 'Strategy · schedule'), cycles.map((c) => h('th', {scope: 'col', class: 'num'}, c)))),
    h('tbody', {}, entries.map((e) => h('tr', {'data-entry': e}, h('th', {scope: 'row'}, e), cycles.map((c) => {
      const mine = rows.filter((r) => `${r.strategy} · ${r.schedule}` === e && r.cycle === c);
      const gaps = mine.map((r) => r.gap_same_end_soc_pct).filter((g) => typeof g === 'number');
      return gapCell(mean(gaps), mine.every((r) => r.charge_sustaining !== false));
    })))));
  const cols = columns || Object.keys(rows[0] || {}).filter((k) => !['strategy', 'schedule', 'cycle', 'initial_soc_pct'].includes(k))
    .map((name) => ({name, label: name.replace(/_/g, ' ')}));
  const full = table(['Strategy', 'Schedule', 'Cycle', 'Initial SOC %', ...cols.map((c) => c.label)],
    rows.map((r) => h('tr', {}, h('td', {}, r.strategy), h('td', {}, r.schedule), h('td', {}, r.cycle),
      h('td', {class: 'num'}, fmt(r.initial_soc_pct, 1)),
      cols.map((c) => h('td', {class: 'num'}, typeof r[c.name] === 'boolean' ? (r[c.name] ? 'yes' : 'no') : fmt(r[c.name], 2))))),
    {class: 'list', 'data-testid': 'comparison-rows'});
  return h('div', {}, h('div', {class: 'table-scroll'}, pivot),
    h('details', {}, h('summary', {}, `Every row (${rows.length})`), h('div', {class: 'table-scroll'}, full)));
}

// A calibration's gap split into its gears' share and its torque split's (the dp job's
// gap_decomposition): one stacked bar, the shares' widths in proportion, and the figures.
export function decompositionView(d) {
  if (!d.valid) return message('error', `The gap (${fmt(d.gap_pct, 2)} %) could not be split: ${d.reason}`);
  const shares = [['schedule', 'Schedule (its gears)', d.schedule_share_pct], ['torque-split', 'Torque split', d.torque_split_share_pct]];
  const total = shares.reduce((a, [, , v]) => a + Math.max(0, v), 0) || 1;
  const bar = h('div', {class: 'decomposition', role: 'img',
    'aria-label': `gap ${fmt(d.gap_pct, 2)} %: schedule ${fmt(d.schedule_share_pct, 2)} %, torque split ${fmt(d.torque_split_share_pct, 2)} %`},
  shares.map(([key, label, v]) => h('div', {class: `share share-${key}`, 'data-share': key,
    style: {width: `${(100 * Math.max(0, v)) / total}%`}, title: `${label}: ${fmt(v, 2)} %`}, `${label} ${fmt(v, 2)} %`)));
  return h('div', {'data-testid': 'gap-decomposition'},
    h('p', {}, `Gap to the optimum at the same end SOC (${fmt(d.final_soc_pct, 2)} %): ${fmt(d.gap_pct, 2)} % = schedule ${fmt(d.schedule_share_pct, 2)} % + torque split ${fmt(d.torque_split_share_pct, 2)} %. The schedule's share is what its gears cost even with the best split (the DP held to them on the ${d.fixed_gear_steps} engine-on steps); the rest is the torque split's.`),
    bar);
}

function formFor(kind, lists) {
  const {vehicles, calibrations, cycles} = lists;
  const vehicle = h('select', {name: 'vehicle'}, vehicles.map((v) => h('option', {value: v.name}, `${v.name} (v${v.latest_version})`)));
  const socs = h('input', {type: 'text', name: 'initial_soc_pct', value: kind === 'dp' ? '35' : '30, 35, 40', inputmode: 'decimal'});
  const pieces = [];
  let picker = null;
  let body;
  let show;
  if (kind === 'compare' || kind === 'calibrate') {
    const cyc = checks('Cycles', 'cycles', cycleOptions(cycles), kind === 'compare' ? ['eec2', 'udds', 'hwfet', 'us06'] : ['udds', 'hwfet', 'us06', 'eec2']);
    const sched = checks(kind === 'compare' ? 'Schedules' : 'Candidate schedules', 'schedules', SCHEDULES, ['eq12-2d', 'eq12-3d', 'dp-2d'],
      'DP-derived schedules come from the DP optimum\'s gears on udds, hwfet, us06 and eec2');
    if (kind === 'compare') {
      const strat = checks('Strategies (default parameters)', 'strategies', STRATEGIES, ['cost', 'ecms', 'aecms']);
      const cals = checks('Stored calibrations (their own schedule and parameters)', 'calibrations', calibrations.map((c) => [c.name, c.name]), []);
      const minOn = h('input', {type: 'number', name: 'dp_min_engine_on_s', value: 0, min: 0, max: 60, step: 0.5});
      pieces.push(field('Vehicle', vehicle).row, strat.row, sched.row, cals.row, cyc.row, field('Initial SOCs (%)', socs, 'comma-separated').row,
        field('Optimum\'s least engine-on time (s)', minOn, '5 holds the DP to the driveability line (no engine-on event under 5 s), like the strategies; 0 = free').row);
      body = () => ({type: 'compare', vehicle: vehicle.value, strategies: strat.values(), schedules: sched.values(),
        ...(cals.values().length ? {calibrations: cals.values(), allow_other_vehicle: true} : {}),
        cycles: cyc.values(), initial_soc_pct: numberList(socs.value), dp_min_engine_on_s: Number(minOn.value)});
      show = (done) => h('section', {class: 'card', 'data-testid': 'study-result'}, h('h2', {}, `Comparison on ${done.result.vehicle.name} v${done.result.vehicle.version}`),
        done.result.vehicle_mismatch ? message('error', `Vehicle mismatch: ${done.result.vehicle_mismatch}`) : null,
        done.result.table.dp_min_engine_on_s > 0 ? message('info', `The DP optimum of every row keeps each engine-on event at least ${fmt(done.result.table.dp_min_engine_on_s, 1)} s.`) : null,
        comparisonView(done.result.table.rows, done.result.table.columns));
    } else {
      const strategy = h('select', {name: 'strategy'}, STRATEGIES.map(([v, t]) => h('option', {value: v, selected: v === 'aecms'}, t)));
      const evals = h('input', {type: 'number', name: 'max_evaluations', value: 660, min: 1, step: 1});
      const offDwell = h('input', {type: 'number', name: 'min_engine_off_s', value: 1, min: 0, step: 0.5});
      const seed = h('input', {type: 'number', name: 'seed', value: 0, min: 0, step: 1});
      const restarts = h('input', {type: 'number', name: 'restarts', value: 2, min: 1, max: 16, step: 1});
      const target = h('input', {type: 'text', name: 'target', placeholder: '<vehicle>-<strategy>-calibrated'});
      pieces.push(field('Vehicle', vehicle).row, field('Strategy', strategy).row, sched.row, cyc.row,
        field('Initial SOCs (%)', socs, 'comma-separated').row,
        field('Evaluations', evals, 'of the scans, searches and polish together, per restart; 660 take about 12 s on four cycles from three SOCs').row,
        field('Engine-off dwell (s)', offDwell, 'adaptive ECMS: least time off after a stop, kept through the search (the on-dwell is 5 s)').row,
        field('Seed', seed, 'of the random start points: the search is path-dependent, so another seed may end closer to the DP').row,
        field('Restarts', restarts, 'searches from the seeds seed, seed + 1, …, each with the evaluations above; the best is kept').row,
        field('Store as calibration', target, 'its next draft version').row);
      body = () => ({type: 'calibrate', vehicle: vehicle.value, strategy: strategy.value, schedules: sched.values(),
        cycles: cyc.values(), initial_soc_pct: numberList(socs.value), max_evaluations: Number(evals.value),
        min_engine_off_s: Number(offDwell.value), seed: Number(seed.value), restarts: Number(restarts.value), threads: 2,
        ...(target.value.trim() ? {target: target.value.trim()} : {})});
      show = (done) => {
        const r = done.result;
        const a = link(r.calibration);
        return {el: h('section', {class: 'card', 'data-testid': 'study-result'},
          h('h2', {}, `${r.strategy} on ${r.schedule}: ${r.calibration.name} v${r.calibration.version}`),
          message(r.feasible ? 'ok' : 'error', `${r.summary.charge_sustaining_runs} of ${r.summary.runs} runs charge sustaining; gap to the DP mean ${fmt(r.summary.mean_gap_same_end_soc_pct, 2)} %, at most ${fmt(r.summary.max_gap_same_end_soc_pct, 2)} %; ${fmt(r.summary.shifts_per_km, 2)} shifts/km${r.feasible ? '' : ' — the constraints were not met'}`),
          comparisonView(r.report.runs), h('div', {class: 'actions'}, a)), focus: a};
      };
    }
  } else if (kind === 'sweep') {
    const cals = checks('Calibrations (latest versions)', 'calibrations', calibrations.map((c) => [c.name, c.name]), calibrations.slice(0, 2).map((c) => c.name));
    const cyc = checks('Cycles', 'cycles', cycleOptions(cycles), ['udds']);
    pieces.push(cals.row, cyc.row, field('Initial SOCs (%)', socs, 'comma-separated').row);
    body = () => ({type: 'sweep', calibrations: cals.values(), cycles: cyc.values(), initial_soc_pct: numberList(socs.value)});
    show = (done) => h('section', {class: 'card', 'data-testid': 'study-result'}, h('h2', {}, 'Sweep'), tableTwo(done.result.table));
  } else if (kind === 'dp' || kind === 'optimize') {
    picker = calibrationPicker(calibrations);
    if (kind === 'dp') {
      const cycle = h('select', {name: 'cycle'}, cycleOptions(cycles).map(([v, t]) => h('option', {value: v, selected: v === 'udds'}, t)));
      const step = h('input', {type: 'number', name: 'params.soc_step_pct', value: 0.1, min: 0.01, step: 0.01});
      const minOn = h('input', {type: 'number', name: 'params.min_engine_on_s', value: 0, min: 0, max: 60, step: 0.5});
      const split = checks('Gap', 'gap_decomposition', [['yes', 'Split it into the schedule\'s share and the torque split\'s']], [],
        'a second DP held to the calibration\'s gears; the optimum is then the one at the calibration\'s end SOC');
      pieces.push(...picker.rows, field('Cycle', cycle).row, field('Initial SOC (%)', socs).row,
        field('SOC step (%)', step, 'of the DP grid; smaller is finer and slower').row,
        field('Least engine-on time (s)', minOn, 'every engine-on event of the optimum lasts this long (5: the driveability line); 0 = free').row, split.row);
      body = () => ({type: 'dp', calibration: picker.value(), cycle: cycle.value, initial_soc_pct: Number(socs.value),
        params: {soc_step_pct: Number(step.value), min_engine_on_s: Number(minOn.value)}, gap_decomposition: split.values().length > 0});
      show = (done) => {
        const r = done.result;
        return h('section', {class: 'card', 'data-testid': 'study-result'},
          h('h2', {}, `DP optimum on ${done.inputs.cycle.name} from ${r.summary.initial_soc_pct} %${r.summary.dp.min_engine_on_s > 0 ? `, engine-on events ≥ ${fmt(r.summary.dp.min_engine_on_s, 1)} s` : ''}`),
          r.calibration ? message('info', `${r.calibration.name} v${r.calibration.version} is ${fmt(r.calibration.gap_to_dp_pct, 2)} % behind the optimum (SOC-corrected fuel).`) : null,
          r.calibration && r.calibration.decomposition ? decompositionView(r.calibration.decomposition) : null,
          summaryTable([{label: 'DP optimum', summary: r.summary}, ...(r.calibration ? [{label: `${r.calibration.name} v${r.calibration.version}`, summary: r.calibration}] : [])], {allMetrics: false}));
      };
    } else {
      const cyc = checks('Cycles', 'cycles', cycleOptions(cycles), ['udds']);
      const evals = h('input', {type: 'number', name: 'options.max_evaluations', value: 60, min: 2, step: 1});
      pieces.push(...picker.rows, cyc.row, field('Initial SOCs (%)', socs, 'comma-separated').row, field('Evaluations', evals).row);
      body = () => ({type: 'optimize', calibration: picker.value(), cycles: cyc.values(), initial_soc_pct: numberList(socs.value),
        options: {max_evaluations: Number(evals.value)}});
      show = (done) => {
        const r = done.result;
        const a = link(r.calibration);
        return {el: h('section', {class: 'card', 'data-testid': 'study-result'}, h('h2', {}, `Optimized: ${r.calibration.name} v${r.calibration.version}`),
          message(r.feasible ? 'ok' : 'error', `${fmt(r.improvement_pct, 2)} % less SOC-corrected fuel than the start after ${r.evaluations} evaluations${r.gap_to_dp_pct !== undefined ? `; gap to the DP ${fmt(r.start_gap_to_dp_pct, 2)} → ${fmt(r.gap_to_dp_pct, 2)} %` : ''}`),
          h('div', {class: 'actions'}, a)), focus: a};
      };
    }
  }
  const status = h('div', {class: 'form-status'});
  const result = h('div', {'aria-live': 'polite'});
  const submit = h('button', {type: 'submit', class: 'primary'}, `Start ${kind}`);
  const form = h('form', {class: 'card', novalidate: true, 'data-testid': `${kind}-form`},
    h('div', {class: 'grid-3'}, pieces), status, h('div', {class: 'actions'}, submit));
  const stop = jobForm({form, submit, status, result, type: kind, label: `${kind} progress`, body,
    onSuccess: (done, request) => {
      const shown = show(done, request);
      return shown instanceof Node ? {el: shown} : shown;
    }});
  return {el: [form, result], stop, ready: picker ? picker.load() : Promise.resolve()};
}

export async function render(container, _params, query) {
  if (!can('write')) {
    mount(container, h('h1', {}, 'Studies'), message('info', 'Starting studies needs an engineer token.'));
    return undefined;
  }
  const [vehicles, calibrations, cycles] = await Promise.all([
    getJson('/api/v1/vehicles').then((b) => b.vehicles),
    getJson('/api/v1/calibrations').then((b) => b.calibrations),
    getJson('/api/v1/cycles').then((b) => b.cycles)]);
  const kind = KINDS.some(([k]) => k === query.get('kind')) ? query.get('kind') : 'compare';
  const tabs = h('nav', {class: 'toolbar', 'aria-label': 'Study kinds'}, KINDS.map(([k, title]) =>
    h('a', {href: `#/studies?kind=${k}`, class: `button${k === kind ? ' primary' : ''}`, 'aria-current': k === kind ? 'page' : null}, title)));
  const [, title, text] = KINDS.find(([k]) => k === kind);
  if (!vehicles.length) {
    mount(container, h('h1', {}, 'Studies'), tabs, message('info', 'A vehicle is needed first (Vehicles).'));
    return undefined;
  }
  if (['sweep', 'dp', 'optimize'].includes(kind) && !calibrations.length) {
    mount(container, h('h1', {}, 'Studies'), tabs, message('info', 'A calibration is needed first (Generate).'));
    return undefined;
  }
  const f = formFor(kind, {vehicles, calibrations, cycles});
  mount(container, h('h1', {}, `Studies: ${title}`), tabs, h('p', {class: 'hint'}, text), f.el);
  await f.ready;
  return f.stop;
}
