// Runs: the list (tick two or more to compare), one run's traces (speed target vs actual,
// gear, SOC, engine and motor torque, ... over time, zoomable) and its Table 1 summary,
// and the side-by-side comparison of several runs with % differences.
import {getJson, request} from '../api.js';
import {h, mount, table, fmtDate, fmt, errorBox, saveBlob} from '../dom.js';
import {summaryTable} from '../summary.js';
import {chartSignals, normaliseSeries, runCharts} from '../timeseries.js';
import {newPlot, purge, baseLayout, axis, PALETTE} from '../plots.js';
import {perf} from '../perf.js';

const ref = (r) => (r && typeof r === 'object' ? `${r.name} v${r.version}` : String(r ?? '—'));
const runLabel = (run) => `#${run.id}`;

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
      h('td', {}, ref(run.vehicle)), h('td', {}, ref(run.calibration)), h('td', {}, ref(run.cycle)),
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

async function renderRun(container, {id}) {
  const run = await getJson(`/api/v1/runs/${id}`);
  const chartsEl = h('div', {class: 'charts', 'data-testid': 'run-charts'});
  const timing = h('p', {class: 'hint', 'data-testid': 'render-ms'});
  const segments = Array.isArray(run.summary?.segments) ? run.summary.segments : run.segments || [];
  mount(container,
    h('p', {class: 'crumbs'}, h('a', {href: '#/runs'}, 'Runs')),
    h('h1', {}, `Run ${id}`),
    h('p', {class: 'lead'}, `${ref(run.vehicle)} · ${ref(run.calibration)} · cycle ${ref(run.cycle)} · initial SOC ${fmt(run.initial_soc_pct, 1)} %`),
    h('div', {class: 'two-col wide-left'},
      h('section', {class: 'card', 'aria-labelledby': 'traces-title'}, h('h2', {id: 'traces-title'}, 'Traces'), chartsEl, timing),
      h('section', {class: 'card', 'aria-labelledby': 'summary-title'}, h('h2', {id: 'summary-title'}, 'Summary'),
        summaryTable([{label: runLabel(run), summary: run.summary}]),
        h('p', {}, h('button', {type: 'button', onclick: async () => {
          const response = await request('GET', `/api/v1/runs/${id}/timeseries?format=csv`);
          saveBlob(await response.blob(), `run_${id}.csv`);
        }}, 'Download the time series (CSV)')))),
    segments.length ? h('section', {class: 'card', 'aria-labelledby': 'segments-title'},
      h('h2', {id: 'segments-title'}, 'Segments'),
      summaryTable(segments.map((s, i) => ({label: `${s.name || `segment ${i + 1}`}${s.weight_pct ? ` (${fmt(s.weight_pct, 0)} %)` : ''}`,
        summary: s})), {allMetrics: false, diffs: false})) : null);
  const [body, signals] = await Promise.all([getJson(`/api/v1/runs/${id}/timeseries?format=json`), chartSignals()]);
  const t0 = performance.now();
  const series = normaliseSeries(body);
  const charts = runCharts(chartsEl, series, signals);
  await new Promise(requestAnimationFrame);
  const ms = performance.now() - t0;
  perf.record('run_render_ms', ms);
  chartsEl.dataset.points = String(series.time.length);
  chartsEl.dataset.signals = String(charts.signals);
  timing.textContent = `${series.time.length} points × ${charts.signals} signals drawn in ${ms.toFixed(0)} ms.`;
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
        h('td', {}, h('a', {href: `#/runs/${r.id}`}, runLabel(r))), h('td', {}, ref(r.vehicle)), h('td', {}, ref(r.calibration)),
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
