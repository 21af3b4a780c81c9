// Simulate: pick a calibration version, a cycle (a stored one or the E&EC composites eec /
// eec2) and the initial SOC; the vehicle is the one the calibration was made for unless
// another is picked, which the page warns about and the run records (allow_other_vehicle);
// a progress bar while the job runs; then the summary and a link to the run's traces.
import {getJson, can, enc} from '../api.js';
import {h, mount, field, message} from '../dom.js';
import {jobForm} from '../jobwatch.js';
import {summaryTable} from '../summary.js';

export async function render(container, _params, query) {
  if (!can('write')) {
    mount(container, h('h1', {}, 'Simulate'), message('info', 'Running simulations needs an engineer token.'));
    return undefined;
  }
  const [vehicles, calibrations, cycles] = await Promise.all([
    getJson('/api/v1/vehicles').then((b) => b.vehicles),
    getJson('/api/v1/calibrations').then((b) => b.calibrations),
    getJson('/api/v1/cycles').then((b) => b.cycles)]);
  // The first option is the calibration's own vehicle version (filled in per version).
  const ownOption = h('option', {value: ''}, 'the calibration\'s vehicle');
  const vehicleSelect = h('select', {name: 'vehicle'}, ownOption,
    h('optgroup', {label: 'Another vehicle (latest version)'}, vehicles.map((v) => h('option', {value: v.name}, v.name))));
  const vehicleWarning = h('div', {'data-testid': 'vehicle-warning', 'aria-live': 'polite'});
  let madeFor = null;  // {name, version} of the selected calibration version's source
  const warnVehicle = () => {
    vehicleWarning.replaceChildren();
    if (!vehicleSelect.value) return;
    const picked = vehicles.find((v) => v.name === vehicleSelect.value);
    if (madeFor && picked && picked.name === madeFor.name && picked.latest_version === madeFor.version) return;
    const own = madeFor ? `${madeFor.name} v${madeFor.version}` : 'no recorded vehicle';
    vehicleWarning.append(message('error', `Vehicle mismatch: the calibration was made for ${own}; this run uses ${vehicleSelect.value} (latest version) and is recorded as a mismatch.`));
  };
  vehicleSelect.addEventListener('change', warnVehicle);
  const calSelect = h('select', {name: 'calibration'}, calibrations.map((c) =>
    h('option', {value: c.name, selected: c.name === query.get('calibration')}, c.name)));
  const calVersion = h('select', {name: 'calibration.version'});
  const cycleSelect = h('select', {name: 'cycle'},
    h('optgroup', {label: 'E&EC composites'}, h('option', {value: 'eec'}, 'eec — E&EC 4-cycle composite'),
      h('option', {value: 'eec2'}, 'eec2 — two passes')),
    h('optgroup', {label: 'Stored cycles'}, cycles.map((c) => h('option', {value: c.name}, `${c.name} (v${c.latest_version})`))));
  const soc = h('input', {type: 'number', name: 'initial_soc_pct', value: 35, min: 0, max: 100, step: 0.5});

  let versionInfo = [];
  const showOwnVehicle = () => {
    const chosen = versionInfo.find((x) => String(x.version) === calVersion.value);
    const vehicle = chosen && chosen.source && chosen.source.vehicle;
    madeFor = vehicle && vehicle.name ? {name: vehicle.name, version: vehicle.version} : null;
    ownOption.textContent = madeFor ? `${madeFor.name} v${madeFor.version} (the calibration's)` : 'the calibration\'s vehicle (none recorded)';
    warnVehicle();
  };
  async function loadCalVersions() {
    calVersion.replaceChildren();
    if (!calSelect.value) return;
    const info = await getJson(`/api/v1/calibrations/${enc(calSelect.value)}`);
    versionInfo = info.versions;
    const wanted = query.get('version');
    calVersion.append(...info.versions.slice().reverse().map((x, i) => h('option', {value: x.version,
      selected: wanted ? String(x.version) === wanted : i === 0}, `v${x.version} (${x.state})`)));
    showOwnVehicle();
  }
  calSelect.addEventListener('change', loadCalVersions);
  calVersion.addEventListener('change', showOwnVehicle);

  const status = h('div', {class: 'form-status'});
  const result = h('div', {'aria-live': 'polite'});
  const submit = h('button', {type: 'submit', class: 'primary'}, 'Simulate');
  const form = h('form', {class: 'card', novalidate: true, 'data-testid': 'simulate-form'},
    h('div', {class: 'grid-3'}, field('Calibration', calSelect).row,
      field('Calibration version', calVersion).row, field('Vehicle', vehicleSelect, 'default: the one the calibration was made for').row,
      field('Cycle', cycleSelect).row, field('Initial SOC (%)', soc).row),
    vehicleWarning, status, h('div', {class: 'actions'}, submit));

  const stop = jobForm({form, submit, status, result, type: 'simulate', label: 'Simulation progress',
    body: () => ({type: 'simulate',
      ...(vehicleSelect.value ? {vehicle: {name: vehicleSelect.value}, allow_other_vehicle: true} : {}),
      calibration: {name: calSelect.value, version: Number(calVersion.value)},
      cycle: cycleSelect.value, initial_soc_pct: Number(soc.value)}),
    onSuccess: (done, request) => {
      const runId = done.result.run_id;
      const vehicle = done.inputs.vehicle;
      const link = h('a', {class: 'button primary', href: `#/runs/${runId}`, 'data-testid': 'open-run'}, `Open run ${runId}: traces`);
      return {el: h('section', {class: 'card', 'data-testid': 'sim-summary'},
        h('h2', {}, `Run ${runId}: ${request.cycle} from ${request.initial_soc_pct} %, ${request.calibration.name} v${request.calibration.version} on ${vehicle.name} v${vehicle.version}`),
        done.result.vehicle_mismatch ? message('error', `Vehicle mismatch: ${done.result.vehicle_mismatch}`) : null,
        summaryTable([{label: `run ${runId}`, summary: done.result.summary}]), link), focus: link};
    }});

  mount(container, h('h1', {}, 'Simulate a drive cycle'),
    vehicles.length && calibrations.length ? [form, result]
      : message('info', 'A vehicle and a calibration are needed first (Vehicles, Generate).'));
  await loadCalVersions();
  return stop;
}
