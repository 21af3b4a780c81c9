// Jobs: the newest jobs with status and progress, refreshed while any is queued or
// running; cancel (engineer role) for those not finished.
import {getJson, del, can} from '../api.js';
import {h, mount, table, fmtDate, errorBox, message} from '../dom.js';
import {TERMINAL} from '../jobwatch.js';

// The list leaves results out; a finished job's detail is fetched once (it no longer
// changes) to link what it made.
const details = new Map();

async function finishedDetail(job) {
  if (!details.has(job.id)) details.set(job.id, getJson(`/api/v1/jobs/${job.id}`).catch(() => null));
  return details.get(job.id);
}

function inputsText(job) {
  const r = job.request || {};
  const name = (x) => (x && typeof x === 'object' ? `${x.name}${x.version ? ` v${x.version}` : ''}` : x || '');
  if (job.type === 'generate') return `${name(r.vehicle)} → ${r.calibration || ''}`;
  if (job.type === 'simulate') return `${name(r.calibration)} on ${name(r.cycle)}, SOC ${r.initial_soc_pct ?? '—'} %`;
  if (job.type === 'sweep') return `${(r.calibrations || []).length} calibrations × ${(r.cycles || []).length} cycles`;
  if (job.type === 'calibrate') return `${r.strategy || 'aecms'} for ${name(r.vehicle)}${r.target ? ` → ${r.target}` : ''}`;
  if (job.type === 'compare') {
    const entries = (r.strategies || ['cost', 'ecms', 'aecms']).length * (r.schedules || [1, 2, 3]).length + (r.calibrations || []).length;
    return `${entries} strategies × schedules on ${name(r.vehicle)}`;
  }
  return '';
}

function resultCell(job) {
  const cell = h('td', {});
  if (job.error) {
    cell.append(h('span', {class: 'error-text'}, job.error.detail || job.error.title || 'failed'));
  } else if (job.status === 'succeeded') {
    cell.append('…');
    finishedDetail(job).then((full) => {
      const r = (full && full.result) || {};
      cell.replaceChildren(r.calibration
        ? h('a', {href: `#/calibrations/${encodeURIComponent(r.calibration.name)}/${r.calibration.version}`}, `${r.calibration.name} v${r.calibration.version}`)
        : r.run_id ? h('a', {href: `#/runs/${r.run_id}`}, `run #${r.run_id}`)
          : r.table ? h('a', {href: `#/studies?kind=${job.type === 'compare' ? 'compare' : 'sweep'}`}, `${job.type} table`) : '—');
    });
  } else {
    cell.append('—');
  }
  return cell;
}

export async function render(container) {
  const filter = h('select', {id: 'job-filter'}, ['', 'queued', 'running', 'succeeded', 'failed', 'cancelled', 'interrupted']
    .map((s) => h('option', {value: s}, s || 'all')));
  const list = h('div', {'data-testid': 'jobs'});
  const status = h('div', {'aria-live': 'polite'});
  let timer = null;
  let stopped = false;

  const refresh = async () => {
    clearTimeout(timer);
    let jobs = [];
    try {
      jobs = (await getJson(`/api/v1/jobs?limit=50${filter.value ? `&status=${filter.value}` : ''}`)).jobs;
    } catch (err) {
      mount(list, errorBox(err));
      return;
    }
    const focused = document.activeElement && document.activeElement.dataset ? document.activeElement.dataset.cancel : null;
    const rows = jobs.map((job) => {
      const pct = Math.round((job.status === 'succeeded' ? 1 : job.progress || 0) * 100);
      const cancel = !TERMINAL.has(job.status) && can('write')
        ? h('button', {type: 'button', class: 'danger small', 'data-cancel': job.id, onclick: async () => {
          try { await del(`/api/v1/jobs/${job.id}`); } catch (err) { status.replaceChildren(errorBox(err)); }
          refresh();
        }}, `Cancel job ${job.id}`) : null;
      return h('tr', {'data-job': job.id, 'data-status': job.status},
        h('td', {class: 'num'}, job.id), h('td', {}, job.type), h('td', {}, h('span', {class: `state state-${job.status}`}, job.status)),
        h('td', {}, h('progress', {max: 100, value: pct, 'aria-label': `Job ${job.id} progress`}), ` ${pct} %`),
        h('td', {}, inputsText(job)), h('td', {}, job.created_by || '—'), h('td', {}, fmtDate(job.created_at)), resultCell(job),
        h('td', {}, cancel));
    });
    mount(list, rows.length ? table(['Job', 'Type', 'Status', 'Progress', 'Inputs', 'By', 'Created', 'Result', ''], rows, {class: 'list'})
      : h('p', {class: 'empty'}, 'No jobs.'));
    if (focused) list.querySelector(`[data-cancel="${focused}"]`)?.focus();
    if (!stopped && jobs.some((j) => !TERMINAL.has(j.status))) timer = setTimeout(refresh, 1000);
  };
  filter.addEventListener('change', refresh);
  mount(container, h('h1', {}, 'Jobs'),
    h('div', {class: 'toolbar'}, h('label', {for: 'job-filter'}, 'Status'), filter,
      h('button', {type: 'button', onclick: refresh}, 'Refresh')),
    can('write') ? h('p', {}, h('a', {href: '#/studies', 'data-testid': 'new-study'}, 'Start a study'),
      ': compare strategies, calibrate a strategy, sweep, DP optimum, optimize')
      : message('info', 'Cancelling jobs needs an engineer token.'),
    h('section', {class: 'card'}, list, status));
  await refresh();
  return () => { stopped = true; clearTimeout(timer); };
}
