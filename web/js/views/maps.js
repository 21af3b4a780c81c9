// Maps: the stored engine, motor and battery maps with their versions (each with where it
// came from and the vehicles that use it), the upload panel,
// and one map version as a plot (engine efficiency or BSFC, motor efficiency, filled up to
// the torque curves; battery OCV and resistance) with its scalars, and on engine and motor
// maps a run's or a DP optimum's operating points (time-weighted, whole run or one segment;
// ?run=ID, ?dp=JOB_ID).
import {getJson, can, enc} from '../api.js';
import {h, mount, fmtDate, fmt, message} from '../dom.js';
import {versionedList} from '../versioned.js';
import {mapUploader} from '../mapupload.js';
import {engineMapFigure, motorMapFigure, batteryFigure, operatingPointTrace, newPlot, purge} from '../plots.js';
import {normaliseSeries} from '../timeseries.js';

const KINDS = ['engine', 'motor', 'battery'];

// Which map is which (issue 17): where the latest version came from, and the vehicle
// versions that pin a version of the map.
export function usedByText(usedBy) {
  if (!usedBy || !usedBy.length) return 'no vehicle';
  return usedBy.map((u) => `${u.name} v${u.version}${u.map_version ? ` (map v${u.map_version})` : ''}`).join(', ');
}
const sourceText = (source) => source || 'not recorded';

async function renderList(container) {
  const provenance = {headers: ['Source (latest version)', 'Used by'], text: true,
    cells: async (item) => [sourceText(item.sources?.[item.latest_version]), usedByText(item.used_by)]};
  const lists = KINDS.map((kind) => versionedList({url: `/api/v1/maps/${kind}`, key: 'maps', base: `#/maps/${kind}`,
    noun: `${kind} maps`, extra: provenance}));
  const refresh = () => Promise.all(lists.map((list) => list.refresh()));
  mount(container, h('h1', {}, 'Maps'),
    h('div', {class: 'two-col'},
      h('div', {class: 'lists'}, KINDS.map((kind, i) => h('section', {class: 'card', 'aria-labelledby': `maps-${kind}`,
        'data-testid': `maps-${kind}`}, h('h2', {id: `maps-${kind}`}, `${kind[0].toUpperCase()}${kind.slice(1)} maps`), lists[i].el))),
      can('write') ? mapUploader({onStored: () => refresh()})
        : h('aside', {class: 'card'}, message('info', 'Your role may read maps; uploading needs an engineer token.'))));
  await refresh();
}

function scalarsTable(map) {
  const skip = new Set(['kind', 'name', 'speed_rpm', 'torque_nm', 'fuel_gps', 'efficiency', 'max_torque_nm',
    'min_torque_nm', 'soc_pct', 'ocv_v', 'r_discharge_ohm', 'r_charge_ohm']);
  const rows = [];
  const add = (key, value) => rows.push(h('tr', {}, h('th', {scope: 'row'}, key), h('td', {}, String(value))));
  for (const [key, value] of Object.entries(map)) {
    if (skip.has(key)) continue;
    if (value && typeof value === 'object' && !Array.isArray(value)) {
      for (const [k, v] of Object.entries(value)) add(`${key}.${k}`, v);
    } else {
      add(key, Array.isArray(value) ? value.join(', ') : value);
    }
  }
  const axes = [];
  if (map.speed_rpm) axes.push(`${map.speed_rpm.length} speeds ${map.speed_rpm[0]}…${map.speed_rpm.at(-1)} rpm`);
  if (map.torque_nm) axes.push(`${map.torque_nm.length} torques ${map.torque_nm[0]}…${map.torque_nm.at(-1)} N·m`);
  if (map.soc_pct) axes.push(`${map.soc_pct.length} SOC points ${map.soc_pct[0]}…${map.soc_pct.at(-1)} %`);
  add('grid', axes.join('; '));
  return h('table', {class: 'kv'}, h('tbody', {}, rows));
}

// A run's operating points on a map: the steps where the machine turns (engine: engine
// on; motor: any torque), each weighted by its time step; `segment` (an index into the
// run's segments, whose durations follow one another) narrows them to one segment.
export function operatingPoints(series, kind, {from = -Infinity, to = Infinity} = {}) {
  const {time, columns} = series;
  const speed = columns.get(kind === 'engine' ? 'engine_speed_rpm' : 'motor_speed_rpm') || [];
  const torque = columns.get(kind === 'engine' ? 'engine_torque_nm' : 'motor_torque_nm') || [];
  const on = columns.get('engine_on');
  const out = {speed_rpm: [], torque_nm: [], dt_s: []};
  for (let k = 0; k < time.length; k += 1) {
    if (time[k] < from || time[k] >= to) continue;
    const dt = k + 1 < time.length ? time[k + 1] - time[k] : (time[k] - time[k - 1]) || 1;
    const turning = kind === 'engine' ? Boolean(on ? on[k] : torque[k] > 0) : Math.abs(torque[k]) > 1e-6;
    if (!turning || speed[k] == null || torque[k] == null) continue;
    out.speed_rpm.push(speed[k]);
    out.torque_nm.push(torque[k]);
    out.dt_s.push(dt);
  }
  return out;
}

// The operating-point controls of an engine or motor map: a run (the newest 100) or a DP
// optimum (the newest 50 succeeded dp jobs), and one of its segments; onChange({source,
// segment}) redraws. A source is "RUN_ID" or "dp:JOB_ID".
function pointsControls(runs, dps, query, onChange) {
  const selected = query.get('dp') ? `dp:${query.get('dp')}` : query.get('run');
  const runSelect = h('select', {id: 'points-run'}, h('option', {value: ''}, '— none —'),
    dps.length ? h('optgroup', {label: 'DP optimum'}, dps.map((d) => h('option', {value: `dp:${d.id}`,
      selected: `dp:${d.id}` === selected}, dpLabel(d)))) : null,
    h('optgroup', {label: 'Runs'}, runs.map((r) => h('option', {value: r.id, selected: String(r.id) === selected},
      `#${r.id} ${r.calibration.name} v${r.calibration.version} · ${r.cycle} · ${fmtDate(r.created_at)}`))));
  const segmentSelect = h('select', {id: 'points-segment', disabled: true}, h('option', {value: ''}, 'the whole run'));
  const fire = () => onChange({source: runSelect.value, segment: segmentSelect.value});
  runSelect.addEventListener('change', () => { segmentSelect.value = ''; fire(); });
  segmentSelect.addEventListener('change', fire);
  return {
    el: h('div', {class: 'toolbar'}, h('label', {for: 'points-run'}, 'Operating points of'), runSelect,
      h('label', {for: 'points-segment'}, 'segment'), segmentSelect),
    setSegments(segments) {
      segmentSelect.replaceChildren(h('option', {value: ''}, 'the whole run'),
        ...segments.map((seg, i) => h('option', {value: i}, seg.name || `segment ${i + 1}`)));
      segmentSelect.disabled = !segments.length;
    },
  };
}

// "DP optimum, eec2 from 35 % (job 12)" of a dp job in the jobs list.
export function dpLabel(job) {
  const cycle = job.inputs?.cycle?.name || '?';
  return `DP optimum, ${cycle} from ${fmt(job.inputs?.initial_soc_pct, 0)} % (job ${job.id})`;
}

// A points source's series, segments and words: a stored run or a dp job's optimum.
async function loadSource(source, runs, dps) {
  if (source.startsWith('dp:')) {
    const id = source.slice(3);
    const job = await getJson(`/api/v1/jobs/${id}`);
    const d = dps.find((x) => String(x.id) === id) || job;
    return {series: normaliseSeries(await getJson(`/api/v1/jobs/${id}/timeseries?format=json`)),
      segments: job.result?.summary?.segments || [], label: dpLabel(d), what: `the optimum of ${d.inputs?.vehicle?.name || 'its vehicle'}`};
  }
  const run = runs.find((r) => String(r.id) === source);
  const full = await getJson(`/api/v1/runs/${source}`);
  return {series: normaliseSeries(await getJson(`/api/v1/runs/${source}/timeseries?format=json`)),
    segments: full.summary?.segments || [], label: `run #${source}`,
    what: run ? `${run.calibration.name} v${run.calibration.version}, ${run.cycle}` : ''};
}

async function renderMap(container, {kind, name, version}, query) {
  const info = await getJson(`/api/v1/maps/${kind}/${enc(name)}`);
  const v = version ? Number(version) : info.version;
  const map = v === info.version ? info.content : await getJson(`/api/v1/maps/${kind}/${enc(name)}/versions/${v}`);
  const versionSelect = h('select', {id: 'map-version'},
    info.versions.slice().reverse().map((x) => h('option', {value: x.version, selected: x.version === v},
      `v${x.version} — ${fmtDate(x.created_at)} by ${x.created_by} — used by ${usedByText(x.used_by)}`)));
  const shown = info.versions.find((x) => x.version === v) || {};
  const provenance = h('p', {class: 'hint', 'data-testid': 'map-provenance'},
    `Source: ${sourceText(shown.source)}. Used by: ${usedByText(shown.used_by)}.`);
  versionSelect.addEventListener('change', () => {
    location.hash = `#/maps/${kind}/${enc(name)}/${versionSelect.value}`;
  });
  const plot = h('div', {class: 'plot tall', id: 'map-plot', role: 'figure',
    'aria-label': kind === 'battery' ? 'Open-circuit voltage and resistance over SOC' : 'Efficiency contour with torque curves'});
  const machine = kind === 'engine' || kind === 'motor';
  let view = query.get('view') === 'bsfc' ? 'bsfc' : 'efficiency';
  const viewSelect = kind === 'engine' ? h('select', {id: 'map-view'},
    h('option', {value: 'efficiency', selected: view === 'efficiency'}, 'efficiency η (%)'),
    h('option', {value: 'bsfc', selected: view === 'bsfc'}, 'BSFC (g/kWh)')) : null;
  const pointsNote = h('p', {class: 'hint', 'data-testid': 'points-note', 'aria-live': 'polite'});
  const runs = machine ? (await getJson('/api/v1/runs?limit=100').catch(() => ({runs: []}))).runs : [];
  const dps = machine ? (await getJson('/api/v1/jobs?type=dp&status=succeeded&limit=50').catch(() => ({jobs: []}))).jobs : [];
  let overlays = [];
  let loaded = null;  // {source, series, segments, label, what}
  const draw = () => newPlot(plot, kind === 'engine' ? engineMapFigure(map, {view, overlays})
    : kind === 'motor' ? motorMapFigure(map, {overlays}) : batteryFigure(map));
  let controls = null;
  const showPoints = async ({source, segment}) => {
    overlays = [];
    pointsNote.textContent = '';
    if (source) {
      if (!loaded || loaded.source !== source) {
        loaded = {source, ...await loadSource(source, runs, dps)};
        controls.setSegments(loaded.segments);
        plot.dataset.segments = String(loaded.segments.length);
      }
      let window = {};
      const one = segment !== '' && segment !== undefined;
      if (one) {
        const start = loaded.series.time[0] + loaded.segments.slice(0, Number(segment)).reduce((t, s) => t + (s.duration_s || 0), 0);
        window = {from: start, to: start + (loaded.segments[Number(segment)]?.duration_s || 0)};
      }
      const points = operatingPoints(loaded.series, kind, window);
      const label = `${loaded.label}${one ? `, segment ${Number(segment) + 1}` : ''}`;
      if (points.dt_s.length) {
        overlays = [operatingPointTrace(points, {name: label})];
        const total = points.dt_s.reduce((a, b) => a + b, 0);
        pointsNote.textContent = `${label}${loaded.what ? ` (${loaded.what})` : ''}: `
          + `${fmt(total, 0)} s ${kind === 'engine' ? 'with the engine on' : 'with motor torque'}, one circle per cell, its area the share of that time.`;
      } else {
        pointsNote.textContent = `${label[0].toUpperCase()}${label.slice(1)} never ${kind === 'engine' ? 'ran the engine' : 'used the motor'} here.`;
      }
    }
    plot.dataset.run = source && !source.startsWith('dp:') ? source : '';
    plot.dataset.dp = source && source.startsWith('dp:') ? source.slice(3) : '';
    await draw();
  };
  controls = machine ? pointsControls(runs, dps, query, showPoints) : null;
  if (viewSelect) viewSelect.addEventListener('change', async () => { view = viewSelect.value; await draw(); });
  mount(container,
    h('p', {class: 'crumbs'}, h('a', {href: '#/maps'}, 'Maps'), ' / ', kind),
    h('h1', {}, `${kind} map ${name}`),
    h('div', {class: 'toolbar'}, h('label', {for: 'map-version'}, 'Version'), versionSelect,
      viewSelect ? [h('label', {for: 'map-view'}, 'Show'), viewSelect] : null,
      h('span', {class: 'hint'}, `sha256 ${String(shown.sha256 || '').slice(0, 12)}…`)),
    provenance,
    h('div', {class: 'two-col wide-left'},
      h('section', {class: 'card'}, controls ? [controls.el, pointsNote] : null, plot),
      h('section', {class: 'card', 'aria-labelledby': 'scalars-title'}, h('h2', {id: 'scalars-title'}, 'Parameters'),
        scalarsTable(map))));
  if (controls && query.get('dp') && dps.some((d) => String(d.id) === query.get('dp'))) {
    await showPoints({source: `dp:${query.get('dp')}`, segment: ''});
  } else if (controls && query.get('run') && runs.some((r) => String(r.id) === query.get('run'))) {
    await showPoints({source: query.get('run'), segment: ''});
  } else {
    await draw();
  }
  return () => purge(plot);
}

export async function render(container, params, query) {
  if (params.kind) return renderMap(container, params, query);
  return renderList(container);
}
