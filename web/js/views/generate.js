// Generate: the generation parameters of a shift schedule (fitness weights, grids,
// hysteresis, SOC layers, the sigmoid's I_sat and σ) and the torque-split strategy, sent
// as a generate job; a progress bar while it runs, then the calibration it made.
import {getJson, can, enc} from '../api.js';
import {h, mount, field, message} from '../dom.js';
import {jobForm} from '../jobwatch.js';
import {formHint} from '../paramdocs.js';

// [json path, label, default, hint]
const PARAMS = [
  ['Fitness weights (Eq 11)', [
    ['params.weight_efficiency', 'Efficiency weight W_η', 0.5, '≥ 0'],
    ['params.weight_power_loss', 'Power-loss weight W_PL', 0.5, '≥ 0'],
  ]],
  ['Grids', [
    ['params.app_step_pct', 'Pedal (APP) step (%)', 2, 'grid 0…100 %'],
    ['params.speed_step_kph', 'Speed step (km/h)', 3.125, ''],
    ['params.speed_max_kph', 'Speed maximum (km/h)', 131.25, 'grid 0…max'],
  ]],
  ['Shift lines', [
    ['params.hysteresis_kph', 'Hysteresis (km/h)', 5, 'upshift − downshift'],
  ]],
  ['SOC layers (3-D schedule)', [
    ['params.soc_pct', 'SOC layers (%)', layersAround(35), 'comma-separated, increasing'],
    ['params.soc_target_pct', 'SOC target (%)', 35, ''],
    ['params.current_saturation_a', 'Current saturation I_sat (A)', 45, 'sigmoid of the battery current'],
    ['params.soc_sigma_pct', 'SOC spread σ (%)', 2.5, 'sigmoid width'],
  ]],
];

const SPLIT = [
  ['torque_split.cost_function.w1_ev_loss', 'w1 EV loss', 1],
  ['torque_split.cost_function.w2_ic_loss', 'w2 IC loss', 1],
  ['torque_split.cost_function.w3_charge_sustaining', 'w3 charge sustaining', 2],
  ['torque_split.cost_function.w4_transient', 'w4 transient', 0.05],
  ['torque_split.ecms.equivalence_factor', 'ECMS equivalence factor s', 4.25],
];

function numberInput(name, value) {
  return h('input', {type: 'text', inputmode: 'decimal', name, value: String(value), autocomplete: 'off'});
}

// The server's default SOC layers around a target (core SocLayersAround): 5, 3 and 1 %
// either side and the target itself.
function layersAround(targetPct) {
  return [-5, -3, -1, 0, 1, 3, 5].map((d) => Math.round((targetPct + d) * 1e6) / 1e6).join(', ');
}

function setPath(obj, path, value) {
  const keys = path.split('.');
  let node = obj;
  for (const key of keys.slice(0, -1)) node = node[key] = node[key] || {};
  node[keys.at(-1)] = value;
}

export async function render(container, _params, query) {
  if (!can('write')) {
    mount(container, h('h1', {}, 'Generate'), message('info', 'Generating a calibration needs an engineer token.'));
    return undefined;
  }
  const vehicles = (await getJson('/api/v1/vehicles')).vehicles;
  const vehicleSelect = h('select', {name: 'vehicle', required: true},
    vehicles.map((v) => h('option', {value: v.name, selected: v.name === query.get('vehicle')}, v.name)));
  const versionSelect = h('select', {name: 'vehicle.version'});
  const calName = h('input', {type: 'text', name: 'calibration', required: true, autocomplete: 'off', pattern: '[A-Za-z0-9._-]+'});
  const socDependent = h('input', {type: 'checkbox', name: 'soc_dependent', checked: true, id: 'soc-dependent'});
  const note = h('input', {type: 'text', name: 'note', class: 'wide', autocomplete: 'off'});
  const strategy = h('select', {name: 'torque_split.strategy'},
    h('option', {value: 'cost_function'}, 'cost function (Eq 3–9)'), h('option', {value: 'ecms'}, 'ECMS (Eq 1–2)'));

  async function loadVersions() {
    versionSelect.replaceChildren();
    if (!vehicleSelect.value) return;
    const info = await getJson(`/api/v1/vehicles/${enc(vehicleSelect.value)}`);
    versionSelect.append(h('option', {value: ''}, `latest (v${info.version})`),
      ...info.versions.slice().reverse().map((x) => h('option', {value: x.version, selected: String(x.version) === query.get('version')}, `v${x.version}`)));
    if (!calName.dataset.touched) calName.value = `${vehicleSelect.value}-cal`;
  }
  vehicleSelect.addEventListener('change', loadVersions);
  calName.addEventListener('input', () => { calName.dataset.touched = '1'; });

  const status = h('div', {class: 'form-status'});
  const result = h('div', {'aria-live': 'polite'});
  const submit = h('button', {type: 'submit', class: 'primary'}, 'Generate');
  const form = h('form', {class: 'card', novalidate: true, 'data-testid': 'generate-form'},
    h('fieldset', {}, h('legend', {}, 'Vehicle and calibration'),
      h('div', {class: 'grid-3'}, field('Vehicle', vehicleSelect).row, field('Vehicle version', versionSelect).row,
        field('Calibration name', calName, 'a new version is added to this name').row),
      h('div', {class: 'field'}, h('label', {class: 'check', for: 'soc-dependent'}, socDependent,
        ' SOC-dependent (3-D) schedule, one layer per SOC below')),
      field('Note', note, 'optional').row),
    PARAMS.map(([legend, list]) => h('fieldset', {}, h('legend', {}, legend),
      h('div', {class: 'grid-4'}, list.map(([name, label, value, hint]) => field(label, numberInput(name, value), formHint(name, hint)).row)))),
    h('details', {}, h('summary', {}, 'Torque split'),
      h('div', {class: 'grid-4'}, field('Strategy', strategy).row,
        SPLIT.map(([name, label, value]) => field(label, numberInput(name, value), formHint(name, '')).row))),
    status, h('div', {class: 'actions'}, submit));

  // The layers follow the SOC target while they are the defaults around the previous one
  // (layers at 30–40 % for a 55 % target would all be charging maps); typed layers stay.
  const target = form.querySelector('input[name="params.soc_target_pct"]');
  const layers = form.querySelector('input[name="params.soc_pct"]');
  let lastTarget = Number(target.value);
  target.addEventListener('input', () => {
    const t = Number(target.value.trim());
    if (!target.value.trim() || !Number.isFinite(t)) return;
    if (layers.value.replace(/\s+/g, '') === layersAround(lastTarget).replace(/\s+/g, '')) layers.value = layersAround(t);
    lastTarget = t;
  });

  const stop = jobForm({form, submit, status, result, type: 'generate', label: 'Generation progress',
    body: () => {
      const body = {type: 'generate', vehicle: {name: vehicleSelect.value}, calibration: calName.value.trim(),
        soc_dependent: socDependent.checked, params: {}};
      if (versionSelect.value) body.vehicle.version = Number(versionSelect.value);
      if (note.value.trim()) body.note = note.value.trim();
      for (const input of form.querySelectorAll('input[name^="params."]')) {
        const text = input.value.trim();
        if (!text) continue;
        // Text that is not a number goes as typed: the server names the field (NaN would be null, the default).
        const number = (t) => (Number.isFinite(Number(t)) ? Number(t) : t);
        setPath(body, input.name, input.name === 'params.soc_pct' ? text.split(/[,\s]+/).filter(Boolean).map(number) : number(text));
      }
      const split = {strategy: strategy.value};
      for (const input of form.querySelectorAll(`input[name^="torque_split.${strategy.value}."]`)) {
        if (input.value.trim()) setPath({torque_split: split}, input.name, Number(input.value.trim()));
      }
      body.torque_split = split;
      return body;
    },
    onSuccess: (done) => {
      const {name, version} = done.result.calibration;
      const link = h('a', {class: 'button primary', href: `#/calibrations/${enc(name)}/${version}`, 'data-testid': 'open-calibration'},
        `Open calibration ${name} v${version}`);
      return {el: message('ok', `Generated ${name} version ${version}. `, link), focus: link};
    }});

  mount(container, h('h1', {}, 'Generate a calibration'),
    vehicles.length ? [form, result] : message('info', 'No vehicles stored yet: upload one on the Vehicles page first.'));
  await loadVersions();
  return stop;
}
