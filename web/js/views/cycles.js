// Drive cycles: the stored cycles with duration, distance and top speed (the composites
// eec and eec2 are built in on the server),
// one cycle's speed trace, and an upload (CSV time_s,speed_mps|kph|mph, JSON or EPA text).
import {getJson, can, enc} from '../api.js';
import {h, mount, fmt} from '../dom.js';
import {versionedList} from '../versioned.js';
import {docUploader} from '../docupload.js';
import {newPlot, purge, baseLayout, axis} from '../plots.js';

// Duration (s), distance (km, trapezoidal) and top speed (km/h) of a cycle's content.
function cycleStats(c) {
  let distance = 0;
  let top = 0;
  for (let i = 0; i < c.time_s.length; i += 1) {
    if (i > 0) distance += (c.time_s[i] - c.time_s[i - 1]) * (c.speed_mps[i] + c.speed_mps[i - 1]) / 2;
    top = Math.max(top, c.speed_mps[i] * 3.6);
  }
  return {duration_s: c.time_s.at(-1) - c.time_s[0], distance_km: distance / 1000, top_kph: top};
}

async function renderList(container) {
  const list = versionedList({url: '/api/v1/cycles', key: 'cycles', base: '#/cycles', noun: 'cycles',
    extra: {headers: ['Duration s', 'Distance km', 'Top speed km/h'], cells: async (item) => {
      const s = cycleStats((await getJson(`/api/v1/cycles/${enc(item.name)}`)).content);
      return [fmt(s.duration_s, 0), fmt(s.distance_km, 2), fmt(s.top_kph, 1)];
    }}});
  mount(container, h('h1', {}, 'Drive cycles'),
    h('div', {class: 'two-col'},
      h('section', {class: 'card', 'data-testid': 'cycles'}, h('h2', {}, 'Stored cycles'), list.el,
        h('p', {class: 'hint'}, 'The E&EC composites eec and eec2 (Simulate) are built from the stored cycles udds, hwfet and us06.')),
      can('write') ? docUploader({title: 'Upload a cycle', what: 'cycle', accept: '.csv,.json,.txt', testid: 'cycle-upload',
        url: (name) => `/api/v1/cycles/${enc(name)}`, onStored: list.refresh}) : null));
  await list.refresh();
}

async function renderCycle(container, {name}) {
  const info = await getJson(`/api/v1/cycles/${enc(name)}`);
  const c = info.content;
  const kph = c.speed_mps.map((v) => v * 3.6);
  const stats = cycleStats(c);
  const plot = h('div', {class: 'plot', role: 'figure', 'aria-label': `Speed over time of ${name}`});
  mount(container, h('p', {class: 'crumbs'}, h('a', {href: '#/cycles'}, 'Cycles')), h('h1', {}, `Cycle ${name}`),
    h('p', {}, `v${info.version}: ${c.time_s.length} points, ${fmt(stats.duration_s, 0)} s, ${fmt(stats.distance_km, 3)} km, `
      + `top speed ${fmt(stats.top_kph, 1)} km/h.`),
    h('section', {class: 'card'}, plot));
  await newPlot(plot, {data: [{type: 'scatter', mode: 'lines', x: c.time_s, y: kph, name: 'speed', line: {color: '#0072B2'}}],
    layout: baseLayout({xaxis: axis('Time (s)'), yaxis: axis('Speed (km/h)'), showlegend: false})});
  return () => purge(plot);
}

export async function render(container, params) {
  return params.name ? renderCycle(container, params) : renderList(container);
}
