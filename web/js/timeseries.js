// A run's time series as stacked uPlot charts sharing one time axis: drag across a chart to
// zoom all of them, double-click to reset; buttons zoom and pan by keyboard too.
import uPlot from '../vendor/uPlot.esm.js';
import {getJson} from './api.js';
import {h} from './dom.js';

// Accepts {signals:[{name,unit}], data:[[...], ...]} (uPlot layout) or {name: [...], ...}
// (column arrays); returns {time, columns: Map(name -> Float64Array|Array)}.
export function normaliseSeries(body) {
  const columns = new Map();
  if (Array.isArray(body.signals) && Array.isArray(body.data)) {
    body.signals.forEach((s, i) => columns.set(typeof s === 'string' ? s : s.name, body.data[i]));
  } else {
    for (const [name, values] of Object.entries(body)) if (Array.isArray(values)) columns.set(name, values);
  }
  const timeKey = ['time_s', 't_s', 'time'].find((k) => columns.has(k));
  return {time: timeKey ? columns.get(timeKey) : [], columns};
}

// The signals and the charts they are drawn in come from the server (GET /api/v1/signals:
// each signal's name, unit, label and chart, chart empty = not drawn; the charts top to
// bottom), read once per page load. The page
// only picks the colours: the first line of a chart is dashed when the chart has two
// (target against actual speed).
const COLOURS = ['#0072B2', '#E69F00', '#5B3A8C', '#009E73', '#D55E00', '#CC79A7', '#56B4E9'];
let signalsPromise = null;
export function chartSignals() {
  if (!signalsPromise) signalsPromise = getJson('/api/v1/signals').catch((err) => {
    signalsPromise = null;
    throw err;
  });
  return signalsPromise;
}

// [title, unit, [[name, label, colour, dash?, stepped?]...]] in the server's chart order.
function chartsOf({signals, charts: titles}) {
  const charts = new Map(titles.map((title) => [title, {unit: '', lines: []}]));
  for (const s of signals) {
    const chart = charts.get(s.chart);
    if (!chart) continue;
    if (!chart.lines.length) chart.unit = s.unit === '-' ? '' : s.unit;
    chart.lines.push(s);
  }
  let colour = 0;
  return [...charts].filter(([, {lines}]) => lines.length).map(([title, {unit, lines}]) => [title, unit, lines.map((s, i) => [s.name, s.label,
    lines.length > 1 && i === 0 && s.name.startsWith('target') ? '#6b7280' : COLOURS[colour++ % COLOURS.length],
    lines.length > 1 && i === 0 && s.name.startsWith('target') ? [6, 4] : null, s.stepped])]);
}

// Builds the charts of `signalList` (what chartSignals() resolves to) into `el`; returns
// {charts, signals (how many were drawn), destroy()}.
export function runCharts(el, series, signalList) {
  const {time, columns} = series;
  const charts = [];
  let signals = 0;
  let syncing = false;
  const width = () => Math.max(320, el.clientWidth - 8);
  const tMin = time[0];
  const tMax = time[time.length - 1];

  const onScale = (u, key) => {
    if (key !== 'x' || syncing) return;
    syncing = true;
    const {min, max} = u.scales.x;
    for (const other of charts) if (other !== u) other.setScale('x', {min, max});
    syncing = false;
  };

  for (const [title, unit, lines] of chartsOf(signalList)) {
    const present = lines.filter(([name]) => columns.has(name));
    if (!present.length) continue;
    const data = [time, ...present.map(([name]) => columns.get(name))];
    signals += present.length;
    const opts = {
      title: unit ? `${title} (${unit})` : title,
      width: width(),
      height: title === 'Vehicle speed' ? 230 : 160,
      scales: {x: {time: false}},
      cursor: {sync: {key: 'hevcal-run', setSeries: false}, drag: {x: true, y: false, setScale: true}},
      series: [{label: 'time s', value: (u, v) => (v == null ? '—' : v.toFixed(0))},
        ...present.map(([, label, stroke, dash, stepped]) => ({label, stroke, width: 1.6, dash: dash || undefined,
          paths: stepped ? uPlot.paths.stepped({align: 1}) : undefined,
          value: (u, v) => (v == null ? '—' : v.toFixed(stepped ? 0 : 1))}))],
      axes: [{label: 'Time (s)', size: 40}, {label: unit || title, size: 60, space: 24}],
      hooks: {setScale: [onScale]},
    };
    const box = h('div', {class: charts.length ? 'uplot-box no-time' : 'uplot-box', 'data-chart': title});
    el.appendChild(box);
    charts.push(new uPlot(opts, data, box));
  }

  const setRange = (min, max) => {
    const span = Math.max(5, max - min);
    let lo = Math.max(tMin, min);
    let hi = Math.min(tMax, lo + span);
    lo = Math.max(tMin, hi - span);
    if (charts[0]) charts[0].setScale('x', {min: lo, max: hi});
  };
  const current = () => (charts[0] ? charts[0].scales.x : {min: tMin, max: tMax});
  const zoom = (factor) => {
    const {min, max} = current();
    const mid = (min + max) / 2;
    const half = ((max - min) * factor) / 2;
    setRange(mid - half, mid + half);
  };
  const pan = (fraction) => {
    const {min, max} = current();
    const d = (max - min) * fraction;
    setRange(min + d, max + d);
  };
  const controls = h('div', {class: 'button-row', role: 'group', 'aria-label': 'Zoom the time axis'},
    h('button', {type: 'button', onclick: () => zoom(0.5)}, 'Zoom in'),
    h('button', {type: 'button', onclick: () => zoom(2)}, 'Zoom out'),
    h('button', {type: 'button', onclick: () => pan(-0.5), 'aria-label': 'Pan left'}, '← Earlier'),
    h('button', {type: 'button', onclick: () => pan(0.5), 'aria-label': 'Pan right'}, 'Later →'),
    h('button', {type: 'button', onclick: () => setRange(tMin, tMax)}, 'Reset zoom'),
    h('span', {class: 'hint'}, 'or drag across a chart to zoom, double-click to reset'));
  el.prepend(controls);

  let lastWidth = width();
  const observer = new ResizeObserver(() => {
    const w = width();
    if (w === lastWidth) return;
    lastWidth = w;
    requestAnimationFrame(() => { for (const c of charts) c.setSize({width: w, height: c.height}); });
  });
  observer.observe(el);
  return {charts, signals, destroy() { observer.disconnect(); for (const c of charts) c.destroy(); }};
}
