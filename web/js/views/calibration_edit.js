// Editing a calibration version on its page (engineer role): drag a shift-line point (pick
// it by clicking the line or in the chooser, then drag the ring that marks it along the
// speed axis, or type the speed), set a range of gear-map cells to a gear, and save the
// edits as the next draft (POST .../versions/{v}/edits). The server checks the shaping
// properties; each of its messages appears at the edit it names (/edits/{i}/...). Also the
// edits of an edited version (its source.edit): listed, and highlighted on the plots.
import {postJson, enc} from '../api.js';
import {h, mount, table, fmt, field, message, errorBox, placeFieldErrors, clearFieldErrors} from '../dom.js';

const RING_KPH = 3;  // the ring's half-width in km/h
const RING_PCT = 4;  // ... and half-height in % APP

const lineName = (direction, pair) => `${direction === 'up' ? 'upshift' : 'downshift'} ${pair.replace('-', '→')}`;

// The pair as the API writes it in the direction's order ("2-3" up, "3-2" down) from the
// pair index k (0-based).
const pairName = (direction, k) => (direction === 'up' ? `${k + 1}-${k + 2}` : `${k + 2}-${k + 1}`);

function options(values, unit, selected) {
  return values.map((x, i) => h('option', {value: i, selected: i === selected}, `${x} ${unit}`));
}

// The edit card. `layer()` is the SOC layer on the slider; `redraw()` draws the plots again
// (the ring moves); onSaved(version) opens the new version.
export function editSection({name, version, schedule, layer, redraw, onSaved}) {
  const soc = schedule.soc_pct;
  const pending = [];  // {kind, layer, ...} in the API's terms, plus `input` once listed
  let picked = null;   // {direction, k, j, speed}: the point the ring marks
  const status = h('div', {'aria-live': 'polite'});
  const list = h('div', {'data-testid': 'pending-edits'});

  // The point chooser (keyboard and test path) and the plot click both pick a point.
  const direction = h('select', {name: 'pick.direction'}, h('option', {value: 'up'}, 'upshift'), h('option', {value: 'down'}, 'downshift'));
  const pair = h('select', {name: 'pick.pair'}, Array.from({length: schedule.gears - 1}, (_, k) => h('option', {value: k}, `${k + 1}↔${k + 2}`)));
  const app = h('select', {name: 'pick.app'}, options(schedule.app_pct, '% APP', 0));
  const lineValue = (d, k, j, l = layer()) => (d === 'up' ? schedule.upshift_kph : schedule.downshift_kph)[l][k][j];

  const pointEdit = (p) => pending.find((e) => e.kind === 'shift_point' && e.layer === (p.layer ?? layer()) && e.direction === p.direction
    && e.k === p.k && e.j === p.j);
  const pick = (d, k, j) => {
    direction.value = d;
    pair.value = String(k);
    app.value = String(j);
    const existing = pointEdit({direction: d, k, j});
    picked = {layer: layer(), direction: d, k, j, speed: existing ? existing.speed_kph : lineValue(d, k, j)};
    redraw();
  };
  const pickButton = h('button', {type: 'button'}, 'Pick this point');
  pickButton.addEventListener('click', () => pick(direction.value, Number(pair.value), Number(app.value)));

  // The speed of the picked point: a pending edit (made on the first move).
  const setPickedSpeed = (speed) => {
    if (!picked) return;
    const rounded = Math.round(speed * 100) / 100;
    picked.speed = rounded;
    let edit = pointEdit(picked);
    if (!edit) {
      edit = {kind: 'shift_point', layer: picked.layer, direction: picked.direction, k: picked.k, j: picked.j,
        old: lineValue(picked.direction, picked.k, picked.j, picked.layer), speed_kph: rounded};
      pending.push(edit);
      renderList();
    } else {
      edit.speed_kph = rounded;
      if (edit.input) edit.input.value = String(rounded);
    }
    redraw();
  };

  // Cells: a range of the grid and a gear.
  const appFrom = h('select', {name: 'cells.app_from'}, options(schedule.app_pct, '%', 0));
  const appTo = h('select', {name: 'cells.app_to'}, options(schedule.app_pct, '%', 0));
  const speedFrom = h('select', {name: 'cells.speed_from'}, options(schedule.speed_kph, 'km/h', 0));
  const speedTo = h('select', {name: 'cells.speed_to'}, options(schedule.speed_kph, 'km/h', 0));
  const gear = h('input', {type: 'number', name: 'cells.gear', min: 1, max: schedule.gears, step: 1, value: 1});
  const addCells = h('button', {type: 'button'}, 'Add cell edit');
  addCells.addEventListener('click', () => {
    const [a0, a1] = [Number(appFrom.value), Number(appTo.value)].sort((x, y) => x - y);
    const [s0, s1] = [Number(speedFrom.value), Number(speedTo.value)].sort((x, y) => x - y);
    pending.push({kind: 'gear_cells', layer: layer(), a0, a1, s0, s1, gear: Number(gear.value)});
    renderList();
    redraw();
  });

  const note = h('textarea', {name: 'note', rows: 2, class: 'wide'});
  const save = h('button', {type: 'submit', class: 'primary'}, 'Save as new draft');
  const form = h('form', {class: 'card', novalidate: true, 'data-testid': 'edit', 'aria-labelledby': 'edit-title'},
    h('h2', {id: 'edit-title'}, 'Edit'),
    h('p', {class: 'hint'}, 'Edits go to a new draft version; the shaping properties (lines rising with the pedal, pairs in order, '
      + 'the up/down gap, no islands, the engine in its speed range) are checked when you save.'),
    h('fieldset', {}, h('legend', {}, 'Shift-line point'),
      h('p', {class: 'hint'}, 'Click a line in the shift-line plot, or choose the point here; then drag the ring along the speed axis or type the speed below.'),
      h('div', {class: 'toolbar'}, field('Line', direction).row, field('Pair', pair).row, field('At', app).row, pickButton)),
    h('fieldset', {}, h('legend', {}, 'Gear-map cells (this SOC layer)'),
      h('div', {class: 'toolbar'}, field('APP from', appFrom).row, field('APP to', appTo).row,
        field('Speed from', speedFrom).row, field('Speed to', speedTo).row, field('Gear', gear).row, addCells)),
    list,
    field('Edit note', note, 'stored with the new version').row,
    status, h('div', {class: 'actions'}, save));

  function describe(e) {
    if (e.kind === 'shift_point') {
      return `${lineName(e.direction, pairName(e.direction, e.k))} at ${schedule.app_pct[e.j]} % APP, SOC ${soc[e.layer]} % (was ${fmt(e.old, 2)} km/h)`;
    }
    return `cells APP ${schedule.app_pct[e.a0]}–${schedule.app_pct[e.a1]} %, ${schedule.speed_kph[e.s0]}–${schedule.speed_kph[e.s1]} km/h, SOC ${soc[e.layer]} % → gear`;
  }

  function renderList() {
    if (!pending.length) {
      mount(list, h('p', {class: 'empty'}, 'No edits yet.'));
      save.disabled = true;
      return;
    }
    save.disabled = false;
    mount(list, h('ol', {class: 'edits'}, pending.map((e, i) => {
      const input = e.kind === 'shift_point'
        ? h('input', {type: 'number', step: 'any', name: `edits.${i}.speed_kph`, value: e.speed_kph ?? '', 'data-edit': i})
        : h('input', {type: 'number', step: 1, min: 1, max: schedule.gears, name: `edits.${i}.gear`, value: e.gear, 'data-edit': i});
      e.input = input;
      input.addEventListener('change', () => {
        if (e.kind === 'shift_point') {
          e.speed_kph = input.value === '' ? null : Number(input.value);
          if (picked && pointEdit(picked) === e) picked.speed = e.speed_kph;
        } else {
          e.gear = Number(input.value);
        }
        redraw();
      });
      const remove = h('button', {type: 'button', class: 'link'}, 'remove');
      remove.addEventListener('click', () => { pending.splice(i, 1); renderList(); redraw(); });
      const row = field(describe(e), input, e.kind === 'shift_point' ? 'km/h, empty = never' : `1–${schedule.gears}`).row;
      row.setAttribute('name', `edits.${i}`);  // errors at other fields of the edit land here
      row.append(remove);
      return h('li', {'data-kind': e.kind}, row);
    })));
  }
  renderList();

  const body = () => ({
    note: note.value.trim(),
    edits: pending.map((e) => (e.kind === 'shift_point'
      ? {kind: 'shift_point', soc_pct: soc[e.layer], direction: e.direction, pair: pairName(e.direction, e.k),
        app_pct: schedule.app_pct[e.j], speed_kph: e.speed_kph}
      : {kind: 'gear_cells', soc_pct: soc[e.layer], app_pct: [schedule.app_pct[e.a0], schedule.app_pct[e.a1]],
        speed_kph: [schedule.speed_kph[e.s0], schedule.speed_kph[e.s1]], gear: e.gear})),
  });

  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    status.replaceChildren();
    clearFieldErrors(form);
    if (!pending.length) return;
    save.disabled = true;
    try {
      const created = await postJson(`/api/v1/calibrations/${enc(name)}/versions/${version}/edits`, body());
      onSaved(created.version);
    } catch (err) {
      // Several messages for one field are shown together.
      const merged = new Map();
      for (const {pointer, detail} of err.fieldErrors || []) merged.set(pointer, merged.has(pointer) ? `${merged.get(pointer)}; ${detail}` : detail);
      const unplaced = placeFieldErrors(form, [...merged].map(([pointer, detail]) => ({pointer, detail})));
      status.append(message('error', `Not saved: ${(err.fieldErrors || []).length || 1} problem(s); nothing was stored.`));
      for (const u of unplaced) status.append(message('error', `${u.pointer}: ${u.detail}`));
      if (!(err.fieldErrors || []).length) status.append(errorBox(err));
      save.disabled = false;
    }
  });

  return {
    el: form,
    // The ring on the picked point (a draggable shape of the shift-line plot).
    shapes(l) {
      if (!picked || l !== picked.layer || picked.speed === null || picked.speed === undefined) return [];
      const y = schedule.app_pct[picked.j];
      return [{type: 'circle', xref: 'x', yref: 'y', x0: picked.speed - RING_KPH, x1: picked.speed + RING_KPH,
        y0: y - RING_PCT, y1: y + RING_PCT, line: {color: '#d64545', width: 3}, fillcolor: 'rgba(214,69,69,0.15)'}];
    },
    // A click on a shift line (plotly_click) picks its nearest point.
    click(event) {
      const p = event && event.points && event.points[0];
      const meta = p && p.data && p.data.meta;
      if (!meta || (meta.direction !== 'up' && meta.direction !== 'down')) return;
      const k = Number(meta.pair.split('-')[0]) - 1;
      pick(meta.direction, k, p.pointIndex);
    },
    // The ring dragged (plotly_relayout): its centre's speed is the point's new speed; the
    // APP stays.
    relayout(event) {
      if (!picked || !event) return;
      const x0 = event['shapes[0].x0'];
      const x1 = event['shapes[0].x1'];
      if (typeof x0 !== 'number' || typeof x1 !== 'number') return;
      setPickedSpeed((x0 + x1) / 2);
    },
  };
}

// The edits an edited version's source lists (source.edit), as a table.
export function editsTable(edit) {
  const rows = (edit.edits || []).map((e, i) => {
    const what = e.kind === 'shift_point'
      ? `${lineName(e.direction, e.pair)} at ${e.app_pct} % APP`
      : `cells APP ${e.app_pct[0]}–${e.app_pct[1]} %, ${e.speed_kph[0]}–${e.speed_kph[1]} km/h`;
    const kph = (x) => (x === null || x === undefined ? 'never' : fmt(x, 2));
    const change = e.kind === 'shift_point'
      ? `${kph(e.old_speed_kph)} → ${kph(e.speed_kph)} km/h`
      : `gears ${[...new Set(e.old_gears.flat())].join(', ')} → ${e.gear}`;
    const follows = (e.lines_changed || []).map((c) => `${lineName(c.direction, c.pair)} at ${c.app_pct} %: ${kph(c.old_speed_kph)} → ${kph(c.speed_kph)} km/h`);
    return h('tr', {'data-edit': i}, h('td', {class: 'num'}, i + 1), h('td', {}, `${e.soc_pct} %`), h('td', {}, what),
      h('td', {}, change), h('td', {class: 'num'}, e.gear_cells_changed), h('td', {}, follows.join('; ') || '—'));
  });
  return table(['#', 'SOC', 'Edit', 'Old → new', 'Cells changed', 'Lines that followed'], rows, {class: 'list compact', 'data-testid': 'edit-list'});
}

// The card of an edited version: who edited which version, why, and its edits.
export function editedCard(name, edit) {
  return h('section', {class: 'card', 'data-testid': 'edited', 'aria-labelledby': 'edited-title'},
    h('h2', {id: 'edited-title'}, 'Edits'),
    h('p', {}, `Edited from `, h('a', {href: `#/calibrations/${enc(name)}/${edit.from_version}`}, `v${edit.from_version}`),
      ` by ${edit.by}${edit.note ? `: ${edit.note}` : ''}.`),
    editsTable(edit));
}

// What an edited version changed on the plots of layer `l` (soc_pct `socPct`): markers on the
// edited line points and outlines around the edited cells.
export function editHighlights(edit, schedule, l) {
  const socPct = schedule.soc_pct[l];
  const points = {x: [], y: []};
  const cells = [];
  for (const e of (edit && edit.edits) || []) {
    if (Math.abs(e.soc_pct - socPct) > 1e-9) continue;
    const moved = e.kind === 'shift_point' ? [e, ...(e.lines_changed || [])] : e.lines_changed || [];
    for (const m of moved) {
      if (m.speed_kph === null || m.speed_kph === undefined) continue;
      points.x.push(m.speed_kph);
      points.y.push(m.app_pct);
    }
    if (e.kind === 'gear_cells') cells.push(e);
  }
  const dx = (schedule.speed_kph[1] - schedule.speed_kph[0]) / 2;
  const dy = (schedule.app_pct[1] - schedule.app_pct[0]) / 2;
  return {
    trace: points.x.length ? {type: 'scatter', mode: 'markers', x: points.x, y: points.y, name: 'edited', showlegend: false,
      meta: {direction: 'edited'}, marker: {symbol: 'circle-open', size: 14, color: '#d64545', line: {width: 2.5}},
      hovertemplate: 'edited: %{x:.1f} km/h at %{y:.0f} %<extra></extra>'} : null,
    shapes: cells.map((e) => ({type: 'rect', xref: 'x', yref: 'y', x0: e.speed_kph[0] - dx, x1: e.speed_kph[1] + dx,
      y0: e.app_pct[0] - dy, y1: e.app_pct[1] + dy, line: {color: '#d64545', width: 3}, fillcolor: 'rgba(0,0,0,0)'})),
  };
}
