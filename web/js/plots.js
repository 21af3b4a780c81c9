// Plot helpers: Plotly.js (contours, heat maps, line overlays) loaded on first use from
// web/vendor/ (copied there from npm by deploy/web-setup.sh), and the shared styling.
// Time series use uPlot (see timeseries.js).

let plotlyPromise = null;

export function loadPlotly() {
  if (window.Plotly) return Promise.resolve(window.Plotly);
  if (!plotlyPromise) {
    plotlyPromise = new Promise((resolve, reject) => {
      const script = document.createElement('script');
      script.src = 'vendor/plotly.min.js';
      script.onload = () => resolve(window.Plotly);
      script.onerror = () => {
        plotlyPromise = null;
        reject(new Error('The plotting library is missing (web/vendor/plotly.min.js): run deploy/web-setup.sh.'));
      };
      document.head.appendChild(script);
    });
  }
  return plotlyPromise;
}

// Okabe–Ito, then darker companions: distinguishable for colour-blind readers.
export const PALETTE = ['#0072B2', '#E69F00', '#009E73', '#CC79A7', '#56B4E9', '#D55E00', '#000000',
  '#8C6D1F', '#5B3A8C', '#2F7F5F', '#A33B3B', '#4D4D4D'];

export const CONFIG = {responsive: true, displaylogo: false, scrollZoom: false,
  modeBarButtonsToRemove: ['lasso2d', 'select2d', 'toImage']};

export function baseLayout(extra = {}) {
  return {
    margin: {l: 64, r: 24, t: 36, b: 52},
    font: {family: 'system-ui, -apple-system, "Segoe UI", Roboto, sans-serif', size: 13, color: '#1f2933'},
    paper_bgcolor: '#ffffff',
    plot_bgcolor: '#ffffff',
    legend: {orientation: 'h', y: -0.18},
    hovermode: 'closest',
    ...extra,
  };
}

export function axis(title, extra = {}) {
  return {title: {text: title}, zeroline: false, gridcolor: '#e4e7eb', linecolor: '#9aa5b1', ...extra};
}

// Linear interpolation of (xs, ys) at x (clamped).
export function interp(xs, ys, x) {
  if (!xs.length) return NaN;
  if (x <= xs[0]) return ys[0];
  if (x >= xs[xs.length - 1]) return ys[ys.length - 1];
  let i = 1;
  while (xs[i] < x) i += 1;
  const f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + f * (ys[i] - ys[i - 1]);
}

// A grid cell (speed i, torque j) is drawn when it lies under the torque limit or is the
// first row above it, so the fill reaches the limit line; a mask above the limit
// (limitMask) hides what lies beyond.
function underLimit(torques, j, limit) {
  return torques[j] <= limit * 1.0001 || (j > 0 && torques[j - 1] < limit);
}

// Engine efficiency (%) over speed × torque: z[torque][speed] (Plotly's row = y), from the
// efficiency grid or the fuel-rate grid (η = T·ω / (fuel · LHV)); cells beyond the first
// row above the WOT curve are left empty.
export function engineEfficiency(map) {
  const lhv = map.fuel && map.fuel.lhv_j_per_g;
  return map.torque_nm.map((torque, j) => map.speed_rpm.map((rpm, i) => {
    if (!underLimit(map.torque_nm, j, interp(map.speed_rpm, map.max_torque_nm, rpm))) return null;
    if (map.efficiency) return map.efficiency[i][j] * 100;
    const fuel = map.fuel_gps[i][j];
    const power = torque * rpm * Math.PI / 30;
    if (!(fuel > 0) || !(lhv > 0) || power <= 0) return null;
    return (power / (fuel * lhv)) * 100;
  }));
}

// Brake-specific fuel consumption (g/kWh) over speed × torque: fuel / power, or
// 3.6e6 / (η · LHV) from an efficiency grid.
export function engineBsfc(map) {
  const lhv = map.fuel && map.fuel.lhv_j_per_g;
  const eta = engineEfficiency(map);
  return map.torque_nm.map((torque, j) => map.speed_rpm.map((rpm, i) => {
    if (eta[j][i] === null) return null;
    const power = torque * rpm * Math.PI / 30;
    if (map.fuel_gps && power > 0 && map.fuel_gps[i][j] > 0) return (map.fuel_gps[i][j] * 3.6e6) / power;
    return eta[j][i] > 0 && lhv > 0 ? 3.6e6 / ((eta[j][i] / 100) * lhv) : null;
  }));
}

// A white polygon from the limit curve to the edge of the grid: hides the contour beyond
// the limit (above for `upper`, below otherwise).
function limitMask(speeds, limit, edge) {
  return {type: 'scatter', mode: 'none', x: [...speeds, ...speeds.slice().reverse()], y: [...limit, ...speeds.map(() => edge)],
    fill: 'toself', fillcolor: '#ffffff', hoverinfo: 'skip', showlegend: false, name: 'beyond the limit'};
}

// Operating points: a run's time-weighted share per speed × torque cell, drawn as circles
// (area ∝ share) with the share in the hover. points: {speed_rpm[], torque_nm[], dt_s[]}.
export function operatingPointTrace(points, {name = 'operating points', colour = '#E4002B', bins = [28, 24]} = {}) {
  const {speed_rpm: xs, torque_nm: ys, dt_s: dts} = points;
  let x0 = Infinity; let x1 = -Infinity; let y0 = Infinity; let y1 = -Infinity; let total = 0;
  for (let k = 0; k < xs.length; k += 1) {
    x0 = Math.min(x0, xs[k]); x1 = Math.max(x1, xs[k]); y0 = Math.min(y0, ys[k]); y1 = Math.max(y1, ys[k]);
    total += dts[k];
  }
  const cells = new Map();
  const dx = (x1 - x0) / bins[0] || 1;
  const dy = (y1 - y0) / bins[1] || 1;
  for (let k = 0; k < xs.length; k += 1) {
    const i = Math.min(bins[0] - 1, Math.floor((xs[k] - x0) / dx));
    const j = Math.min(bins[1] - 1, Math.floor((ys[k] - y0) / dy));
    const key = i * 1000 + j;
    const c = cells.get(key) || {x: 0, y: 0, t: 0};
    c.x += xs[k] * dts[k]; c.y += ys[k] * dts[k]; c.t += dts[k];
    cells.set(key, c);
  }
  const list = [...cells.values()].filter((c) => c.t > 0);
  const share = list.map((c) => (100 * c.t) / total);
  const max = Math.max(...share, 1e-9);
  return {type: 'scatter', mode: 'markers', name, x: list.map((c) => c.x / c.t), y: list.map((c) => c.y / c.t),
    customdata: share, meta: {points: xs.length, time_s: total, cells: list.length},
    marker: {size: share.map((p) => 4 + 22 * Math.sqrt(p / max)), color: colour, opacity: 0.75,
      line: {color: '#ffffff', width: 1}},
    hovertemplate: '%{x:.0f} rpm, %{y:.0f} N·m: %{customdata:.2f} % of the time<extra>' + name + '</extra>'};
}

// view: 'efficiency' (η %) or 'bsfc' (g/kWh); overlays: extra traces (operating points).
export function engineMapFigure(map, {view = 'efficiency', overlays = []} = {}) {
  const bsfc = view === 'bsfc';
  const z = bsfc ? engineBsfc(map) : engineEfficiency(map);
  const top = map.torque_nm[map.torque_nm.length - 1];
  return {
    data: [
      {type: 'contour', x: map.speed_rpm, y: map.torque_nm, z, name: bsfc ? 'BSFC' : 'efficiency',
        colorscale: 'Viridis', reversescale: bsfc, connectgaps: false,
        contours: {coloring: 'heatmap', showlabels: true, labelfont: {size: 11, color: '#ffffff'},
          ...(bsfc ? {start: 220, end: 600, size: 20} : {})},
        ...(bsfc ? {zmin: 220, zmax: 600} : {}),
        colorbar: {title: {text: bsfc ? 'g/kWh' : 'η %'}},
        hovertemplate: bsfc ? '%{x:.0f} rpm, %{y:.1f} N·m: %{z:.0f} g/kWh<extra></extra>'
          : '%{x:.0f} rpm, %{y:.1f} N·m: η %{z:.1f} %<extra></extra>'},
      limitMask(map.speed_rpm, map.max_torque_nm, top),
      {type: 'scatter', mode: 'lines+markers', x: map.speed_rpm, y: map.max_torque_nm, name: 'WOT torque',
        line: {color: '#D55E00', width: 3}, marker: {size: 5}},
      ...overlays,
    ],
    layout: baseLayout({
      title: {text: `Engine ${map.name || ''}: ${bsfc ? 'BSFC' : 'efficiency'} and WOT curve`},
      xaxis: axis('Engine speed (rpm)', {range: [map.speed_rpm[0], map.speed_rpm.at(-1)]}),
      yaxis: axis('Torque (N·m)', {range: [Math.min(0, map.torque_nm[0]), top]}),
    }),
  };
}

export function motorMapFigure(map, {overlays = []} = {}) {
  const lo = map.min_torque_nm || map.max_torque_nm.map((t) => -t);
  const torques = map.torque_nm;
  const negated = torques.map((t) => -t).reverse();
  const z = torques.map((torque, j) => map.speed_rpm.map((rpm, i) => {
    const upper = interp(map.speed_rpm, map.max_torque_nm, rpm);
    const lower = interp(map.speed_rpm, lo, rpm);
    const above = torque >= 0 ? underLimit(torques, j, upper) : true;
    const below = torque < 0 ? underLimit(negated, torques.length - 1 - j, -lower) : true;
    return above && below ? map.efficiency[i][j] * 100 : null;
  }));
  return {
    data: [
      {type: 'contour', x: map.speed_rpm, y: torques, z, name: 'efficiency', colorscale: 'Viridis',
        connectgaps: false, contours: {coloring: 'heatmap', showlabels: true, labelfont: {size: 11, color: '#ffffff'}},
        colorbar: {title: {text: 'η %'}}, hovertemplate: '%{x:.0f} rpm, %{y:.0f} N·m: η %{z:.1f} %<extra></extra>'},
      limitMask(map.speed_rpm, map.max_torque_nm, torques[torques.length - 1]),
      limitMask(map.speed_rpm, lo, torques[0]),
      {type: 'scatter', mode: 'lines', x: map.speed_rpm, y: map.max_torque_nm, name: 'maximum torque',
        line: {color: '#D55E00', width: 3}},
      {type: 'scatter', mode: 'lines', x: map.speed_rpm, y: lo, name: 'minimum (regen) torque',
        line: {color: '#0072B2', width: 3}},
      ...overlays,
    ],
    layout: baseLayout({
      title: {text: `Motor ${map.name || ''}: efficiency and torque limits`},
      xaxis: axis('Motor speed (rpm)', {range: [map.speed_rpm[0], map.speed_rpm.at(-1)]}),
      yaxis: axis('Torque (N·m)', {range: [torques[0], torques[torques.length - 1]]}),
    }),
  };
}

export function batteryFigure(map) {
  return {
    data: [
      {type: 'scatter', mode: 'lines+markers', x: map.soc_pct, y: map.ocv_v, name: 'OCV (V)',
        line: {color: '#0072B2', width: 3}},
      {type: 'scatter', mode: 'lines+markers', x: map.soc_pct, y: map.r_discharge_ohm.map((r) => r * 1000),
        name: 'R discharge (mΩ)', yaxis: 'y2', line: {color: '#D55E00', width: 2}},
      {type: 'scatter', mode: 'lines+markers', x: map.soc_pct, y: map.r_charge_ohm.map((r) => r * 1000),
        name: 'R charge (mΩ)', yaxis: 'y2', line: {color: '#009E73', width: 2, dash: 'dash'}},
    ],
    layout: baseLayout({
      title: {text: `Battery ${map.name || ''}: open-circuit voltage and resistance`},
      xaxis: axis('SOC (%)'),
      yaxis: axis('Open-circuit voltage (V)'),
      yaxis2: axis('Resistance (mΩ)', {overlaying: 'y', side: 'right', showgrid: false}),
      margin: {l: 64, r: 72, t: 36, b: 52},
      shapes: [map.soc_min_pct, map.soc_max_pct].filter((v) => typeof v === 'number').map((x) => ({
        type: 'line', x0: x, x1: x, yref: 'paper', y0: 0, y1: 1, line: {color: '#9aa5b1', dash: 'dot'}})),
    }),
  };
}

// Shift lines of one SOC layer over APP (y) × speed (x): one solid trace per upshift pair
// and one dashed per downshift pair, both in the pair's colour. `ghost` (optional) is
// another schedule drawn thin and grey for a diff; `hidden` a Set of pair indices not to
// show. The legend is the page's (shiftLegend), so Plotly draws none.
export function shiftLineTraces(schedule, layer, {ghost = null, hidden = new Set()} = {}) {
  const traces = [];
  const add = (s, kind, k, extra, direction = kind) => {
    const speeds = (kind === 'up' ? s.upshift_kph : s.downshift_kph)[layer]?.[k];
    if (!speeds) return;
    traces.push({type: 'scatter', mode: 'lines', x: speeds, y: s.app_pct, connectgaps: false, showlegend: false, ...extra,
      meta: {pair: `${k + 1}-${k + 2}`, direction},
      hovertemplate: `${kind === 'up' ? `${k + 1}→${k + 2}` : `${k + 2}→${k + 1}`}: %{x:.1f} km/h at %{y:.0f} %<extra></extra>`});
  };
  if (ghost && layer < ghost.gear_map.length) {
    for (let k = 0; k < ghost.gears - 1; k += 1) {
      for (const kind of ['up', 'down']) {
        add(ghost, kind, k, {name: `other ${kind}`, line: {color: '#9aa5b1', width: 1.5, dash: kind === 'up' ? 'solid' : 'dash'}},
          `ghost-${kind}`);
      }
    }
  }
  for (let k = 0; k < schedule.gears - 1; k += 1) {
    if (hidden.has(k)) continue;
    const color = PALETTE[k % PALETTE.length];
    add(schedule, 'up', k, {name: `${k + 1}→${k + 2} up`, line: {color, width: 2.5, dash: 'solid'}});
    add(schedule, 'down', k, {name: `${k + 2}→${k + 1} down`, line: {color, width: 2, dash: 'dash'}});
  }
  return traces;
}

// The shift-line legend as toggle buttons (keyboard-usable): one per gear pair, with its
// solid/dashed sample; onToggle(pairIndex, shown).
export function shiftLegend(gears, onToggle) {
  const items = [];
  for (let k = 0; k < gears - 1; k += 1) {
    const color = PALETTE[k % PALETTE.length];
    const sample = document.createElement('span');
    sample.className = 'swatch';
    sample.setAttribute('aria-hidden', 'true');
    sample.style.setProperty('--c', color);
    const button = document.createElement('button');
    button.type = 'button';
    button.className = 'legend-item';
    button.setAttribute('aria-pressed', 'true');
    button.title = `Show or hide the ${k + 1}↔${k + 2} shift lines`;
    button.append(sample, `${k + 1}↔${k + 2}`);
    button.addEventListener('click', () => {
      const shown = button.getAttribute('aria-pressed') !== 'true';
      button.setAttribute('aria-pressed', String(shown));
      onToggle(k, shown);
    });
    items.push(button);
  }
  const el = document.createElement('div');
  el.className = 'shift-legend';
  el.setAttribute('role', 'group');
  el.setAttribute('aria-label', 'Gear pairs (upshift solid, downshift dashed)');
  el.append(...items);
  return el;
}

export function shiftLineLayout(schedule) {
  const speedMax = schedule.speed_kph[schedule.speed_kph.length - 1];
  return baseLayout({
    title: {text: 'Shift lines', x: 0, xanchor: 'left', xref: 'paper'},
    xaxis: axis('Vehicle speed (km/h)', {range: [0, speedMax]}),
    yaxis: axis('Accelerator pedal (APP, %)', {range: [0, 100]}),
    showlegend: false,
    margin: {l: 64, r: 16, t: 40, b: 52},
    uirevision: 'shift-lines',
  });
}

// Gear colours in order (sampled from viridis): neighbouring gears stay apart and the
// order reads from dark (low gears) to light (high gears).
const GEAR_COLOURS = ['#440154', '#482878', '#3e4989', '#31688e', '#26828e', '#1f9e89', '#35b779', '#6ece58', '#b5de2b', '#fde725'];

export function gearColour(gear, gears) {
  const i = gears <= 1 ? 0 : Math.round(((gear - 1) / (gears - 1)) * (GEAR_COLOURS.length - 1));
  return GEAR_COLOURS[i];
}

// The gear map of one layer as a heat map with one colour per gear.
export function gearMapTrace(schedule, layer) {
  const gears = schedule.gears;
  const colorscale = [];
  for (let g = 0; g < gears; g += 1) {
    const color = gearColour(g + 1, gears);
    colorscale.push([g / gears, color], [(g + 1) / gears, color]);
  }
  return {type: 'heatmap', x: schedule.speed_kph, y: schedule.app_pct, z: schedule.gear_map[layer],
    zmin: 0.5, zmax: gears + 0.5, colorscale,
    colorbar: {title: {text: 'gear'}, tickvals: Array.from({length: gears}, (_, i) => i + 1)},
    hovertemplate: '%{x:.1f} km/h, APP %{y:.0f} %: gear %{z}<extra></extra>'};
}

export function gearMapLayout() {
  return baseLayout({
    title: {text: 'Gear map', x: 0, xanchor: 'left', xref: 'paper'},
    xaxis: axis('Vehicle speed (km/h)'), yaxis: axis('Accelerator pedal (APP, %)'),
    uirevision: 'gear-map',
  });
}

export async function newPlot(el, figure) {
  const Plotly = await loadPlotly();
  await Plotly.newPlot(el, figure.data, figure.layout, CONFIG);
  return Plotly;
}

export function purge(el) {
  if (window.Plotly && el) window.Plotly.purge(el);
}
