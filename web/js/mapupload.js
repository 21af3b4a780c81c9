// The map upload panel: drop a map JSON, or the grid CSVs of one map (the layout of
// ../shared/data/README.md), check which file fills which table, fill in the scalars, and
// POST it. The server's validation errors (problem+json errors[{pointer}]) are shown next
// to the table row or scalar input they name.
import {request, ApiError, enc} from './api.js';
import {h, field, setFieldError, clearFieldErrors, message, uid} from './dom.js';

// The tables (file parts) of each kind and how a file name suggests them.
const TABLES = {
  engine: [
    {name: 'fuel_gps', label: 'Fuel rate grid (g/s)', guess: /fuel/i},
    {name: 'efficiency', label: 'or efficiency grid (0–1)', guess: null, optional: true},
    {name: 'max_torque_nm', label: 'WOT torque curve (N·m)', guess: /max_torque/i},
  ],
  motor: [
    {name: 'efficiency', label: 'Efficiency grid (0–1)', guess: /effic/i},
    {name: 'max_torque_nm', label: 'Maximum torque curve', guess: /max_torque/i},
    {name: 'min_torque_nm', label: 'Minimum (regen) torque curve', guess: /max_torque|min_torque|regen/i, optional: true},
  ],
  battery: [
    {name: 'ocv_v', label: 'Open-circuit voltage (V)', guess: /open_circuit|ocv/i},
    {name: 'r_discharge_ohm', label: 'Discharge resistance (Ω)', guess: /discharge/i},
    {name: 'r_charge_ohm', label: 'Charge resistance (Ω)', guess: /(^|[^s])charge_res|^charge/i},
  ],
};

// Scalar form fields of each kind: [name, label, hint].
const SCALARS = {
  engine: [
    ['idle_rpm', 'Idle speed (rpm)', 'not in ADVISOR data; at most the minimum speed (e.g. 800 with a minimum of 1000)'],
    ['min_rpm', 'Minimum speed (rpm)', 'defaults to the first grid speed; at least the idle speed'],
    ['max_rpm', 'Maximum speed (rpm)', 'defaults to the last grid speed'],
    ['fuel.name', 'Fuel', ''],
    ['fuel.lhv_j_per_g', 'Fuel LHV (J/g)', ''],
    ['fuel.density_g_per_l', 'Fuel density (g/L)', ''],
    ['fuel.carbon_mass_fraction', 'Fuel carbon mass fraction', 'gasoline 0.866'],
  ],
  motor: [
    ['max_rpm', 'Maximum speed (rpm)', 'optional'],
    ['columns.max_torque_nm', 'Column of the maximum torque', 'e.g. peak_torque_Nm'],
    ['columns.min_torque_nm', 'Column of the minimum torque', 'e.g. peak_regen_torque_Nm'],
  ],
  battery: [
    ['temperature_c', 'Temperature column (°C)', 'which column of the SOC × temperature grids'],
    ['capacity_ah', 'Capacity (Ah)', ''],
    ['nominal_v', 'Nominal voltage (V)', ''],
    ['soc_min_pct', 'SOC minimum (%)', ''],
    ['soc_max_pct', 'SOC maximum (%)', ''],
    ['max_discharge_a', 'Maximum discharge current (A)', ''],
    ['max_charge_a', 'Maximum charge current (A)', ''],
  ],
};

const CARBON = {gasoline: 0.866, diesel: 0.87, E85: 0.57};

function parseCsvRows(text) {
  return text.replace(/^\ufeff/, '').split(/\r?\n/)
    .filter((line) => line.trim() && !line.startsWith('#'))
    .map((line) => line.split(',').map((cell) => cell.trim().replace(/^"|"$/g, '')));
}

// properties.csv (name,value,unit,note) -> scalar defaults.
function propertiesDefaults(kind, text) {
  const props = Object.fromEntries(parseCsvRows(text).slice(1).map((row) => [row[0], row[1]]));
  const out = {};
  if (props.description) out.description = props.description;
  if (kind === 'engine') {
    if (props.fuel) out['fuel.name'] = props.fuel;
    if (props.fuel_lhv) out['fuel.lhv_j_per_g'] = props.fuel_lhv;
    if (props.fuel_density) out['fuel.density_g_per_l'] = props.fuel_density;
    if (props.fuel && CARBON[props.fuel]) out['fuel.carbon_mass_fraction'] = String(CARBON[props.fuel]);
  }
  return out;
}

// The first and last row breakpoints of a grid CSV, in rpm (for engine min/max defaults).
function gridSpeedRangeRpm(text) {
  const rows = parseCsvRows(text);
  if (rows.length < 2 || !rows[0][0].includes('\\')) return null;
  const axis = rows[0][0].split('\\')[0].toLowerCase();
  const scale = axis === 'speed_rad_s' ? 30 / Math.PI : axis === 'speed_rpm' ? 1 : 0;
  if (!scale) return null;
  const first = Number(rows[1][0]) * scale;
  const last = Number(rows[rows.length - 1][0]) * scale;
  if (!Number.isFinite(first) || !Number.isFinite(last)) return null;
  const round = (v) => String(Math.round(v * 1000) / 1000);
  return {min: round(first), max: round(last)};
}

function defaultName(files) {
  const path = files[0] && (files[0].webkitRelativePath || '');
  const folder = path.includes('/') ? path.split('/').slice(-2, -1)[0] : '';
  return folder.replace(/[^A-Za-z0-9._-]/g, '-');
}

// The <section> element of the uploader. `onStored(info)` runs after a successful upload.
export function mapUploader({onStored, initialKind = 'engine'}) {
  let files = [];        // File objects of the current drop
  let texts = new Map(); // file name -> text
  let jsonDoc = null;    // a dropped map JSON

  const kindSelect = h('select', {name: 'kind'},
    ['engine', 'motor', 'battery'].map((k) => h('option', {value: k, selected: k === initialKind}, k)));
  const nameInput = h('input', {type: 'text', name: 'name', required: true, pattern: '[A-Za-z0-9._-]+',
    autocomplete: 'off', placeholder: 'e.g. saturn-1p9l'});
  const fileInput = h('input', {type: 'file', multiple: true, accept: '.csv,.json,text/csv,application/json',
    class: 'visually-hidden', id: uid('files'), 'data-testid': 'map-files', 'aria-label': 'Choose the map files'});
  const dropZone = h('div', {class: 'drop-zone', 'data-testid': 'map-drop'},
    h('p', {}, 'Drop a map JSON or the grid CSVs of one map here, or '),
    h('label', {for: fileInput.id, class: 'button'}, 'choose files…'),
    fileInput,
    h('p', {class: 'hint'}, 'CSV layout: corner cell rowaxis\\colaxis (speed_rad_s\\torque_Nm), '
      + 'as in shared/data/maps; properties.csv fills the scalars.'));
  const fileList = h('div', {class: 'file-list', 'aria-live': 'polite'});
  const details = h('div', {class: 'upload-details'});
  const formStatus = h('div', {class: 'form-status'});
  const submit = h('button', {type: 'submit', class: 'primary', disabled: true}, 'Upload map');

  const form = h('form', {class: 'card upload', 'aria-labelledby': 'upload-title', novalidate: true},
    h('h2', {id: 'upload-title'}, 'Upload a map'),
    h('div', {class: 'grid-2'},
      field('Kind', kindSelect).row,
      field('Name', nameInput, 'letters, digits, . _ -').row),
    dropZone, fileList, details, formStatus,
    h('div', {class: 'actions'}, submit));

  function renderDetails() {
    const kind = kindSelect.value;
    details.replaceChildren();
    fileList.replaceChildren();
    submit.disabled = !(jsonDoc || files.length);
    if (jsonDoc) {
      fileList.append(h('div', {class: 'file-row', 'data-field': '/'},
        h('span', {}, 'Map JSON: ', h('strong', {}, files[0].name)),
        h('span', {class: 'field-error', role: 'alert', hidden: true})));
      return;
    }
    if (!files.length) return;
    const csvFiles = files.filter((f) => /\.csv$/i.test(f.name) && !/^properties\.csv$/i.test(f.name));
    const table = h('table', {class: 'tables'},
      h('caption', {}, 'Which file fills which table'),
      h('thead', {}, h('tr', {}, h('th', {scope: 'col'}, 'Table'), h('th', {scope: 'col'}, 'File'))));
    const body = h('tbody', {});
    for (const t of TABLES[kind]) {
      const guess = t.guess ? csvFiles.find((f) => t.guess.test(f.name)) : null;
      const select = h('select', {name: `file:${t.name}`, id: uid('tbl'), 'data-table': t.name},
        h('option', {value: ''}, t.optional ? '— none —' : '— choose —'),
        csvFiles.map((f) => h('option', {value: f.name, selected: guess === f}, f.name)));
      body.append(h('tr', {class: 'file-row', 'data-field': `/${t.name}`},
        h('th', {scope: 'row'}, h('label', {for: select.id}, t.label), h('code', {}, t.name)),
        h('td', {}, select, h('span', {class: 'field-error', role: 'alert', hidden: true}))));
    }
    table.append(body);
    fileList.append(table);

    const props = files.find((f) => /^properties\.csv$/i.test(f.name));
    const defaults = props ? propertiesDefaults(kind, texts.get(props.name)) : {};
    if (kind === 'engine') {
      const fuel = csvFiles.find((f) => /fuel/i.test(f.name));
      const range = fuel ? gridSpeedRangeRpm(texts.get(fuel.name)) : null;
      if (range) Object.assign(defaults, {min_rpm: range.min, max_rpm: range.max});
    }
    if (kind === 'motor') {
      Object.assign(defaults, {'columns.max_torque_nm': 'peak_torque_Nm', 'columns.min_torque_nm': 'peak_regen_torque_Nm'});
    }
    if (kind === 'battery') defaults.temperature_c = '25';
    const scalarRows = SCALARS[kind].map(([name, label, hint]) => {
      const input = h('input', {type: 'text', name, value: defaults[name] || '', autocomplete: 'off',
        inputmode: name.startsWith('columns.') || name === 'fuel.name' ? 'text' : 'decimal'});
      return field(label, input, hint).row;
    });
    const description = h('input', {type: 'text', name: 'description', value: defaults.description || '', class: 'wide'});
    details.append(h('fieldset', {}, h('legend', {}, 'Scalars'),
      h('div', {class: 'grid-3'}, scalarRows), field('Description', description).row));
  }

  async function takeFiles(list) {
    submit.disabled = true;  // until the new files are read
    files = Array.from(list);
    texts = new Map();
    jsonDoc = null;
    formStatus.replaceChildren();
    clearFieldErrors(form);
    for (const f of files) texts.set(f.name, await f.text());
    if (files.length === 1 && /\.json$/i.test(files[0].name)) {
      try {
        jsonDoc = JSON.parse(texts.get(files[0].name));
      } catch (err) {
        formStatus.append(message('error', `${files[0].name} is not valid JSON: ${err.message}`));
        files = [];
      }
      if (jsonDoc && ['engine', 'motor', 'battery'].includes(jsonDoc.kind)) kindSelect.value = jsonDoc.kind;
      if (jsonDoc && typeof jsonDoc.name === 'string' && !nameInput.value) nameInput.value = jsonDoc.name;
    } else if (!nameInput.value) {
      nameInput.value = defaultName(files);
    }
    renderDetails();
  }

  dropZone.addEventListener('dragover', (event) => {
    event.preventDefault();
    dropZone.classList.add('over');
  });
  dropZone.addEventListener('dragleave', () => dropZone.classList.remove('over'));
  dropZone.addEventListener('drop', (event) => {
    event.preventDefault();
    dropZone.classList.remove('over');
    if (event.dataTransfer && event.dataTransfer.files.length) takeFiles(event.dataTransfer.files);
  });
  fileInput.addEventListener('change', () => takeFiles(fileInput.files));
  kindSelect.addEventListener('change', renderDetails);

  // The form control (or table row) a JSON pointer names, or null.
  function targetOf(pointer) {
    if (jsonDoc) return fileList.querySelector('.file-row');
    const parts = pointer.replace(/^\//, '').split('/');
    for (let n = parts.length; n > 0; n -= 1) {
      const key = parts.slice(0, n).join('.');
      const input = form.querySelector(`[name="${CSS.escape(key)}"]`);
      if (input) return input;
      const row = fileList.querySelector(`[data-field="/${CSS.escape(parts.slice(0, n).join('/'))}"]`);
      if (row) return row;
    }
    // The axes come from the grid files.
    const axisOwner = {speed_rpm: ['fuel_gps', 'efficiency'], torque_nm: ['fuel_gps', 'efficiency'], soc_pct: ['ocv_v']}[parts[0]];
    for (const owner of axisOwner || []) {
      const select = fileList.querySelector(`[data-table="${owner}"]`);
      if (select && select.value) return select;
    }
    return null;
  }

  function showProblem(err) {
    const fieldErrors = err instanceof ApiError ? err.fieldErrors : [];
    let placed = false;
    for (const {pointer, detail} of fieldErrors) {
      const target = targetOf(pointer);
      if (target) placed = setFieldError(target, `${pointer}: ${detail}`) || placed;
    }
    formStatus.append(message('error', placed ? `The server refused the map: ${err.message}` : err.message));
  }

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    formStatus.replaceChildren();
    clearFieldErrors(form);
    const kind = kindSelect.value;
    const name = nameInput.value.trim();
    if (!/^[A-Za-z0-9._-]+$/.test(name)) {
      setFieldError(nameInput, 'A name of letters, digits, dot, underscore or dash is needed.');
      nameInput.focus();
      return;
    }
    let body;
    if (jsonDoc) {
      body = texts.get(files[0].name);
    } else {
      body = new FormData();
      for (const select of fileList.querySelectorAll('select[data-table]')) {
        if (!select.value) continue;
        const file = files.find((f) => f.name === select.value);
        body.append(select.dataset.table, new Blob([texts.get(file.name)], {type: 'text/csv'}), file.name);
      }
      for (const input of details.querySelectorAll('input[name]')) {
        if (input.value.trim() !== '') body.append(input.name, input.value.trim());
      }
    }
    submit.disabled = true;
    try {
      const response = await request('POST', `/api/v1/maps/${enc(kind)}/${enc(name)}`, {
        body, headers: jsonDoc ? {'Content-Type': 'application/json'} : {}});
      const info = await response.json();
      const verb = response.status === 201 ? 'Stored' : 'Unchanged: already stored as';
      formStatus.append(message('ok', `${verb} ${kind} ${info.name} version ${info.version}.`));
      if (onStored) onStored(info, kind);
    } catch (err) {
      showProblem(err);
    } finally {
      submit.disabled = false;
    }
  });

  return form;
}
