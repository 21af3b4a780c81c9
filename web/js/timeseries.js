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

// [title, unit, [[name, label, colour, dash?, stepped?]...]] in the server's chart order,
// of the signals `shown` (a Set of names); a shown signal without a chart of its own (fuel
// rate, voltage, ...) gets one, after the server's charts.
function chartsOf({signals, charts: titles}, shown) {
  const charts = new Map(titles.map((title) => [title, {unit: '', lines: []}]));
  for (const s of signals) {
    if (!shown.has(s.name) || s.name === 'time_s') continue;
    const title = s.chart || `${s.label[0].toUpperCase()}${s.label.slice(1)}`;
    if (!charts.has(title)) charts.set(title, {unit: '', lines: []});
    const chart = charts.get(title);
    if (!chart.lines.length) chart.unit = s.unit === '-' ? '' : s.unit;
    chart.lines.push(s);
  }
  let colour = 0;
  return [...charts].filter(([, {lines}]) => lines.length).map(([title, {unit, lines}]) => [title, unit, lines.map((s, i) => [s.name, s.label,
    lines.length > 1 && i === 0 && s.name.startsWith('target') ? '#6b7280' : COLOURS[colour++ % COLOURS.length],
    lines.length > 1 && i === 0 && s.name.startsWith('target') ? [6, 4] : null, s.stepped])]);
}

// The signals a run view offers: every logged numeric one (mode is drawn as a band).
export function selectableSignals(signalList, columns) {
  return signalList.signals.filter((s) => s.name !== 'time_s' && s.name !== 'mode' && columns.has(s.name));
}

// The signals drawn before the user picks: those the server puts in a chart.
export function defaultSignals(signalList) {
  return new Set(signalList.signals.filter((s) => s.chart).map((s) => s.name));
}

// The gear axis: one tick per gear between the lowest and the highest gear of the run.
function gearAxis(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (v == null) continue;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
  const ticks = [];
  for (let g = lo; g <= hi; g += 1) ticks.push(g);
  return {range: [lo - 0.5, hi + 0.5], ticks};
}

// Runs of equal values of `values` (over `time`): [{from, to, value}] (to = the next run's
// start, the last one ends at the last sample).
export function runsOf(time, values) {
  const out = [];
  for (let i = 0; i < time.length; i += 1) {
    const v = values[i];
    if (out.length && out[out.length - 1].value === v) continue;
    if (out.length) out[out.length - 1].to = time[i];
    out.push({from: time[i], to: time[time.length - 1], value: v});
  }
  return out;
}

export const MODE_COLOURS = {stop: '#d9dee5', ev: '#009E73', engine: '#D55E00', assist: '#E69F00',
  charge: '#0072B2', regen: '#56B4E9', brake: '#6b7280'};

// The band chart: engine on/off (top row) and the operating mode (bottom row) over time,
// coloured rectangles instead of lines.
function bandChart(time, columns, widthPx, onScale) {
  const engine = runsOf(time, columns.get('engine_on') || []).filter((r) => r.value);
  const modes = columns.has('mode') ? runsOf(time, columns.get('mode')) : [];
  const draw = (u) => {
    const {ctx} = u;
    const top = u.bbox.top;
    const rowH = u.bbox.height / 2;
    ctx.save();
    ctx.beginPath();
    ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
    ctx.clip();
    const paint = (runs, row, colour) => {
      for (const r of runs) {
        const x0 = u.valToPos(r.from, 'x', true);
        const x1 = u.valToPos(r.to, 'x', true);
        if (x1 < u.bbox.left || x0 > u.bbox.left + u.bbox.width) continue;
        ctx.fillStyle = colour(r.value);
        ctx.fillRect(x0, top + row * rowH + 2, Math.max(1, x1 - x0), rowH - 4);
      }
    };
    paint(engine, 0, () => '#D55E00');
    paint(modes, 1, (m) => MODE_COLOURS[m] || '#999');
    ctx.restore();
  };
  const opts = {
    title: 'Engine on (top) and mode (bottom)',
    width: widthPx,
    height: 110,
    scales: {x: {time: false}, y: {range: [0, 2]}},
    cursor: {sync: {key: 'hevcal-run', setSeries: false}, drag: {x: true, y: false, setScale: true}, points: {show: false}},
    legend: {show: false},
    series: [{label: 'time s'}, {label: 'engine on', stroke: 'transparent', points: {show: false}}],
    axes: [{label: 'Time (s)', size: 40}, {label: '', size: 60, splits: () => [0.5, 1.5],
      values: () => ['mode', 'engine']}],
    hooks: {draw: [draw], setScale: [onScale]},
  };
  const data = [time, (columns.get('engine_on') || []).map((v) => (v ? 1 : 0))];
  const used = [...new Set(modes.map((r) => r.value))];
  const item = (colour, text) => h('span', {}, h('span', {class: 'swatch', style: {background: colour}}), text);
  const legend = h('div', {class: 'band-legend'}, item('#D55E00', 'engine on'), 'modes:',
    used.map((m) => item(MODE_COLOURS[m] || '#999', m)));
  return {opts, data, legend, engineRuns: engine.length, modes: used};
}

// Builds the charts of the signals `shown` (a Set of names; default: the server's charts)
// from `signalList` (what chartSignals() resolves to) into `el`, with the engine/mode band
// chart under the speed; returns {charts, signals (how many were drawn), setRange(min, max),
// range(), destroy()}.
export function runCharts(el, series, signalList, shown = defaultSignals(signalList)) {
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

  const addBands = () => {
    if (!columns.has('engine_on') && !columns.has('mode')) return;
    const band = bandChart(time, columns, width(), onScale);
    const box = h('div', {class: 'uplot-box no-time', 'data-chart': 'Engine and mode', 'data-engine-runs': band.engineRuns,
      'data-modes': band.modes.join(' ')});
    el.appendChild(box);
    charts.push(new uPlot(band.opts, band.data, box));
    box.appendChild(band.legend);
  };

  for (const [title, unit, lines] of chartsOf(signalList, shown)) {
    const present = lines.filter(([name]) => columns.has(name));
    if (!present.length) continue;
    const data = [time, ...present.map(([name]) => columns.get(name).map((v) => (typeof v === 'boolean' ? Number(v) : v)))];
    signals += present.length;
    const gear = present.length === 1 && present[0][0] === 'gear' ? gearAxis(columns.get('gear')) : null;
    const opts = {
      title: unit ? `${title} (${unit})` : title,
      width: width(),
      height: title === 'Vehicle speed' ? 230 : gear ? 70 + 20 * gear.ticks.length : 160,
      scales: {x: {time: false}, ...(gear ? {y: {range: gear.range}} : {})},
      cursor: {sync: {key: 'hevcal-run', setSeries: false}, drag: {x: true, y: false, setScale: true}},
      series: [{label: 'time s', value: (u, v) => (v == null ? '—' : v.toFixed(0))},
        ...present.map(([, label, stroke, dash, stepped]) => ({label, stroke, width: 1.6, dash: dash || undefined,
          paths: stepped ? uPlot.paths.stepped({align: 1}) : undefined,
          value: (u, v) => (v == null ? '—' : v.toFixed(stepped ? 0 : 1))}))],
      axes: [{label: 'Time (s)', size: 40}, gear ? {label: 'gear', size: 60, splits: () => gear.ticks, values: (u, ticks) => ticks.map(String)}
        : {label: unit || title, size: 60, space: 24}],
      hooks: {setScale: [onScale]},
    };
    const box = h('div', {class: charts.length ? 'uplot-box no-time' : 'uplot-box', 'data-chart': title,
      'data-signals': present.map(([name]) => name).join(' '), ...(gear ? {'data-gear-ticks': gear.ticks.join(',')} : {})});
    el.appendChild(box);
    charts.push(new uPlot(opts, data, box));
    if (title === 'Vehicle speed') addBands();
  }
  if (!el.querySelector('[data-chart="Engine and mode"]')) addBands();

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
  return {charts, signals, setRange, range: () => ({...current()}),
    destroy() { observer.disconnect(); for (const c of charts) c.destroy(); el.replaceChildren(); }};
}

// The gear changes of a run: [{time_s, from, to, app_pct, speed_kph, soc_pct, hunting}].
// A hunting event is a shift B→A that reverses the previous shift A→B within `windowS`
// (core/metrics.h, hunting_window_s: 3 s by default); both shifts of the pair are marked.
export function shiftEvents(series, windowS = 3) {
  const {time, columns} = series;
  const gear = columns.get('gear') || [];
  const col = (name) => columns.get(name) || [];
  const app = col('app_pct');
  const speed = col('speed_kph');
  const soc = col('soc_pct');
  const events = [];
  for (let i = 1; i < gear.length; i += 1) {
    if (gear[i] === gear[i - 1] || gear[i] == null || gear[i - 1] == null) continue;
    events.push({time_s: time[i], from: gear[i - 1], to: gear[i], app_pct: app[i], speed_kph: speed[i], soc_pct: soc[i], hunting: false});
  }
  for (let k = 1; k < events.length; k += 1) {
    const a = events[k - 1];
    const b = events[k];
    if (b.from === a.to && b.to === a.from && b.time_s - a.time_s <= windowS + 1e-9) {
      a.hunting = true;
      b.hunting = true;
      b.reverses = true;
    }
  }
  return events;
}
