// Runs: the list (tick two or more to compare), one run's traces (speed target vs actual,
// gear as steps with a tick per gear, engine on/off and mode as bands, SOC, torque, ...
// over time, zoomable, any logged signal selectable), its shift events (hunting
// highlighted) and Table 1 summary, and the side-by-side comparison of several runs with
// % differences.
import {getJson, request, enc} from '../api.js';
import {h, mount, table, fmtDate, fmt, message, errorBox, saveBlob} from '../dom.js';
import {summaryTable} from '../summary.js';
import {chartSignals, normaliseSeries, runCharts, defaultSignals, selectableSignals, shiftEvents} from '../timeseries.js';
import {newPlot, purge, baseLayout, axis, PALETTE} from '../plots.js';
import {perf} from '../perf.js';

const ref = (r) => (r && typeof r === 'object' ? `${r.name} v${r.version}` : String(r ?? '—'));
const runLabel = (run) => `#${run.id}`;
// The vehicle cell: its version, marked when it is not the calibration's own vehicle.
const vehicleCell = (run) => h('td', run.vehicle_mismatch ? {class: 'mismatch', title: run.vehicle_mismatch, 'data-mismatch': ''} : {},
  ref(run.vehicle), run.vehicle_mismatch ? ' ⚠ not the calibration\'s vehicle' : null);

async function renderList(container) {
  const body = await getJson('/api/v1/runs?limit=100');
  const compare = h('button', {type: 'button', class: 'primary', disabled: true}, 'Compare selected');
  const boxes = [];
  const rows = body.runs.map((run) => {
    const box = h('input', {type: 'checkbox', value: run.id, 'aria-label': `Select run ${run.id}`});
    boxes.push(box);
    box.addEventListener('change', () => { compare.disabled = boxes.filter((b) => b.checked).length < 2; });
    const s = run.summary || {};
    return h('tr', {'data-run': run.id}, h('td', {}, box), h('td', {}, h('a', {href: `#/runs/${run.id}`}, runLabel(run))),
      vehicleCell(run), h('td', {}, ref(run.calibration)), h('td', {}, ref(run.cycle)),
      h('td', {class: 'num'}, fmt(run.initial_soc_pct, 1)), h('td', {class: 'num'}, fmt(s.final_soc_pct, 2)),
      h('td', {class: 'num'}, fmt(s.vehicle_fuel_economy_mpgge, 2)), h('td', {}, fmtDate(run.created_at)));
  });
  compare.addEventListener('click', () => {
    // The oldest run is the reference column.
    location.hash = `#/compare/${boxes.filter((b) => b.checked).map((b) => Number(b.value)).sort((a, b) => a - b).join(',')}`;
  });
  mount(container, h('h1', {}, 'Runs'),
    h('section', {class: 'card', 'data-testid': 'runs'},
      rows.length ? [table(['', 'Run', 'Vehicle', 'Calibration', 'Cycle', 'Initial SOC %', 'Final SOC %', 'mpgge', 'Created'],
        rows, {class: 'list'}), h('div', {class: 'actions'}, compare)]
        : h('p', {class: 'empty'}, 'No runs yet. ', h('a', {href: '#/simulate'}, 'Simulate one.'))));
}

// The shift events of a run as a table (time, from, to, APP, speed, SOC), hunting events
// highlighted; a row's button zooms the charts to the 20 s around it.
function shiftTable(events, zoomTo) {
  const hunting = events.filter((e) => e.reverses).length;
  const only = h('input', {type: 'checkbox', id: 'hunting-only'});
  const body = h('tbody', {});
  const fill = () => body.replaceChildren(...events.filter((e) => !only.checked || e.hunting).map((e) => h('tr',
    {class: e.hunting ? 'hunting' : null, 'data-time': e.time_s, title: e.hunting ? 'hunting: reverses or is reversed within 3 s' : null},
    h('td', {class: 'num'}, h('button', {type: 'button', class: 'link', onclick: () => zoomTo(e.time_s),
      'aria-label': `Show ${fmt(e.time_s, 0)} s in the charts`}, fmt(e.time_s, 0))),
    h('td', {class: 'num'}, e.from), h('td', {class: 'num'}, e.to),
    h('td', {}, e.to > e.from ? 'up' : 'down'),
    h('td', {class: 'num'}, fmt(e.app_pct, 1)), h('td', {class: 'num'}, fmt(e.speed_kph, 1)), h('td', {class: 'num'}, fmt(e.soc_pct, 2)))));
  only.addEventListener('change', fill);
  fill();
  return h('section', {class: 'card', 'aria-labelledby': 'shifts-title', 'data-testid': 'shift-events',
    'data-shifts': events.length, 'data-hunting': hunting},
  h('h2', {id: 'shifts-title'}, 'Shift events'),
  h('p', {class: 'hint'}, `${events.length} shifts, ${hunting} hunting events (a shift that reverses the one before within 3 s; `
    + 'both rows highlighted). Click a time to see it in the charts.'),
  h('label', {class: 'check', for: 'hunting-only'}, only, ' hunting events only'),
  h('div', {class: 'table-scroll tall-scroll'}, h('table', {class: 'list compact shift-events'},
    h('thead', {}, h('tr', {}, ['Time s', 'From', 'To', '', 'APP %', 'Speed km/h', 'SOC %'].map((t) => h('th', {scope: 'col'}, t)))),
    body)));
}

// The signals chooser: every logged signal, ticked ones drawn.
function signalChooser(list, shown, onChange) {
  const boxes = list.map((s) => {
    const box = h('input', {type: 'checkbox', value: s.name, checked: shown.has(s.name), id: `signal-${s.name}`});
    box.addEventListener('change', () => {
      if (box.checked) shown.add(s.name);
      else shown.delete(s.name);
      onChange();
    });
    return h('label', {class: 'check', for: box.id}, box, ` ${s.label} `, h('span', {class: 'hint'}, `${s.name}${s.unit && s.unit !== '-' ? `, ${s.unit}` : ''}`));
  });
  return h('details', {class: 'signals-chooser', 'data-testid': 'signal-chooser'}, h('summary', {}, `Signals (${list.length} logged)`),
    h('div', {class: 'signal-list'}, boxes));
}

async function renderRun(container, {id}) {
  const run = await getJson(`/api/v1/runs/${id}`);
  const chartsEl = h('div', {class: 'charts', 'data-testid': 'run-charts'});
  const chooserEl = h('div', {});
  const shiftsEl = h('div', {});
  const linksEl = h('div', {class: 'button-row'});
  const segments = Array.isArray(run.summary?.segments) ? run.summary.segments : run.segments || [];
  mount(container,
    h('p', {class: 'crumbs'}, h('a', {href: '#/runs'}, 'Runs')),
    h('h1', {}, `Run ${id}`),
    h('p', {class: 'lead'}, `${ref(run.vehicle)} · ${ref(run.calibration)} · cycle ${ref(run.cycle)} · initial SOC ${fmt(run.initial_soc_pct, 1)} %`),
    run.vehicle_mismatch ? message('error', `Vehicle mismatch: ${run.vehicle_mismatch}.`) : null,
    linksEl,
    h('section', {class: 'card', 'aria-labelledby': 'traces-title'}, h('h2', {id: 'traces-title'}, 'Traces'), chooserEl, chartsEl),
    h('div', {class: 'two-col'},
      h('section', {class: 'card', 'aria-labelledby': 'summary-title'}, h('h2', {id: 'summary-title'}, 'Summary'),
        summaryTable([{label: runLabel(run), summary: run.summary}]),
        h('p', {}, h('button', {type: 'button', onclick: async () => {
          const response = await request('GET', `/api/v1/runs/${id}/timeseries?format=csv`);
          saveBlob(await response.blob(), `run_${id}.csv`);
        }}, 'Download the time series (CSV)'))),
      shiftsEl),
    segments.length ? h('section', {class: 'card', 'aria-labelledby': 'segments-title'},
      h('h2', {id: 'segments-title'}, 'Segments'),
      summaryTable(segments.map((s, i) => ({label: `${s.name || `segment ${i + 1}`}${s.weight_pct ? ` (${fmt(s.weight_pct, 0)} %)` : ''}`,
        summary: s})), {allMetrics: false, diffs: false})) : null);
  const [body, signals] = await Promise.all([getJson(`/api/v1/runs/${id}/timeseries?format=json`), chartSignals()]);
  const t0 = performance.now();
  const series = normaliseSeries(body);
  const shown = defaultSignals(signals);
  let charts = runCharts(chartsEl, series, signals, shown);
  await new Promise(requestAnimationFrame);
  perf.record('run_render_ms', performance.now() - t0);
  const redraw = () => {
    const {min, max} = charts.range();
    charts.destroy();
    charts = runCharts(chartsEl, series, signals, shown);
    charts.setRange(min, max);
    chartsEl.dataset.signals = String(charts.signals);
  };
  chooserEl.append(signalChooser(selectableSignals(signals, series.columns), shown, redraw));
  shiftsEl.append(shiftTable(shiftEvents(series), (t) => {
    charts.setRange(t - 10, t + 10);
    chartsEl.scrollIntoView({block: 'nearest'});
  }));
  chartsEl.dataset.points = String(series.time.length);
  chartsEl.dataset.signals = String(charts.signals);
  // Where this run operated, on its vehicle's engine and motor maps.
  try {
    const vehicle = await getJson(`/api/v1/vehicles/${enc(run.vehicle.name)}/versions/${run.vehicle.version}`);
    const link = (kind) => {
      const m = vehicle[kind];
      return m && m.name ? h('a', {class: 'button', href: `#/maps/${kind}/${enc(m.name)}/${m.version || ''}?run=${id}`.replace('/?', '?'),
        'data-testid': `points-${kind}`}, `Operating points on the ${kind} map (${m.name})`) : null;
    };
    linksEl.append(link('engine'), link('motor'),
      h('a', {class: 'button', href: `/api/v1/runs/${id}/plots/operating-points.svg`, 'data-testid': 'points-svg',
        onclick: async (event) => {
          // The SVG needs the token: fetched and saved rather than followed.
          event.preventDefault();
          const response = await request('GET', `/api/v1/runs/${id}/plots/operating-points.svg`);
          saveBlob(await response.blob(), `run_${id}_engine_points.svg`);
        }}, 'Engine operating points as SVG'));
  } catch (err) {
    linksEl.append(errorBox(err));
  }
  return () => charts.destroy();
}

async function renderCompare(container, {compare}) {
  const ids = compare.split(',').filter(Boolean);
  const runs = await Promise.all(ids.map((id) => getJson(`/api/v1/runs/${id}`)));
  const socPlot = h('div', {class: 'plot', role: 'figure', 'aria-label': 'SOC of the compared runs over time'});
  const speedPlot = h('div', {class: 'plot', role: 'figure', 'aria-label': 'Speed of the compared runs over time'});
  mount(container,
    h('p', {class: 'crumbs'}, h('a', {href: '#/runs'}, 'Runs')),
    h('h1', {}, `Compare runs ${ids.map((i) => `#${i}`).join(', ')}`),
    h('section', {class: 'card', 'data-testid': 'compare'},
      table(['Run', 'Vehicle', 'Calibration', 'Cycle', 'Initial SOC %'], runs.map((r) => h('tr', {},
        h('td', {}, h('a', {href: `#/runs/${r.id}`}, runLabel(r))), vehicleCell(r), h('td', {}, ref(r.calibration)),
        h('td', {}, ref(r.cycle)), h('td', {class: 'num'}, fmt(r.initial_soc_pct, 1)))), {class: 'list compact'}),
      summaryTable(runs.map((r) => ({label: runLabel(r), summary: r.summary})))),
    h('div', {class: 'plots-2'}, h('section', {class: 'card'}, socPlot), h('section', {class: 'card'}, speedPlot)));
  try {
    const series = await Promise.all(ids.map((id) => getJson(`/api/v1/runs/${id}/timeseries?format=json`).then(normaliseSeries)));
    const lines = (name, title) => series.map((s, i) => ({type: 'scatter', mode: 'lines', x: s.time, y: s.columns.get(name) || [],
      name: runLabel(runs[i]), line: {color: PALETTE[i % PALETTE.length], width: 1.5}}));
    await newPlot(socPlot, {data: lines('soc_pct'), layout: baseLayout({title: {text: 'SOC'}, xaxis: axis('Time (s)'), yaxis: axis('SOC (%)')})});
    await newPlot(speedPlot, {data: lines('speed_kph'), layout: baseLayout({title: {text: 'Vehicle speed'}, xaxis: axis('Time (s)'), yaxis: axis('km/h')})});
  } catch (err) {
    container.append(errorBox(err));
  }
  return () => { purge(socPlot); purge(speedPlot); };
}

export async function render(container, params) {
  if (params.compare) return renderCompare(container, params);
  if (params.id) return renderRun(container, params);
  return renderList(container);
}
