// Test-cell files in the browser: the header of a CSV/TSV read as the server's tolerant
// reader reads it (server/codec/delimited_text.h: BOM, '#' comments, title lines above
// the header, tab / ';' / ',' separators, units in the header or in a units row), and the
// canonical signals guessed from the column names as the server guesses them
// (server/testcell/measured_file.cc Keys(), GuessChannels; codec/unit_text.cc
// SplitUnitSuffix). No DOM here: tests/web/testcell_guess_test.mjs runs it under Node.

// [signal, label, names it is guessed from (normalized)] in the server's order; the first
// signal whose alias matches a column (name, or name without its unit suffix) takes it.
export const SIGNALS = [
  ['time', 'Time', ['time', 'time_s', 't', 't_s', 'zeit', 'timestamp', 'time_stamp', 'elapsed_time', 'test_time',
    'cycsecs', 'secs', 'seconds']],
  ['speed', 'Vehicle speed', ['speed', 'vehicle_speed', 'veh_spd', 'vehspd', 'vspd', 'v_veh', 'vehiclespeed', 'velocity',
    'dyno_speed', 'roll_speed', 'actual_speed', 'speed_actual', 'cycmps']],
  ['app', 'Accelerator pedal', ['app', 'accel_pedal', 'accelerator_pedal', 'accelerator_pedal_position', 'pedal',
    'pedal_position', 'aped', 'acc_pedal', 'throttle']],
  ['gear', 'Gear', ['gear', 'current_gear', 'actual_gear', 'gear_actual', 'trans_gear', 'gear_position', 'gang']],
  ['engine_speed', 'Engine speed', ['engine_speed', 'eng_spd', 'engspd', 'engine_rpm', 'nmot', 'n_eng', 'n_mot', 'rpm']],
  ['engine_torque', 'Engine torque', ['engine_torque', 'eng_trq', 'engtrq', 'engine_trq', 'trq_eng', 'torque_engine']],
  ['fuel_rate', 'Fuel rate', ['fuel_rate', 'fuel', 'fuel_flow', 'fuel_mass_flow', 'fuel_flow_rate', 'fuelrate']],
  ['motor_speed', 'Motor speed', ['motor_speed', 'mot_spd', 'em_speed', 'motor_rpm', 'n_em']],
  ['motor_torque', 'Motor torque', ['motor_torque', 'mot_trq', 'em_torque', 'motor_trq']],
  ['battery_current', 'Battery current (+ discharge)', ['battery_current', 'ess_current', 'hv_current', 'bat_current',
    'batt_current', 'i_batt', 'pack_current']],
  ['battery_voltage', 'Battery voltage', ['battery_voltage', 'ess_voltage', 'hv_voltage', 'bat_voltage', 'batt_voltage',
    'u_batt', 'pack_voltage']],
  ['soc', 'State of charge', ['soc', 'ess_soc', 'hv_soc', 'battery_soc', 'bat_soc', 'state_of_charge']],
  ['hc', 'HC (modal)', ['hc', 'thc', 'hc_rate', 'thc_rate']],
  ['co', 'CO (modal)', ['co', 'co_rate']],
  ['co2', 'CO₂ (modal)', ['co2', 'co2_rate']],
];

// Lower case; spaces, '-' and '.' as '_'; no repeated, leading-repeated or trailing '_'.
export function normalize(name) {
  let out = '';
  for (const ch of String(name).toLowerCase()) {
    const c = ch === ' ' || ch === '-' || ch === '.' ? '_' : ch;
    if (c === '_' && (out === '' || out.endsWith('_'))) continue;
    out += c;
  }
  return out.replace(/_+$/, '');
}

const SUFFIXES = [['_mps', 'm/s'], ['_m_s', 'm/s'], ['_kph', 'km/h'], ['_kmh', 'km/h'], ['_km_h', 'km/h'], ['_mph', 'mph'],
  ['_rpm', 'rpm'], ['_radps', 'rad/s'], ['_rad_s', 'rad/s'], ['_nm', 'N·m'], ['_gps', 'g/s'], ['_g_s', 'g/s'],
  ['_kgph', 'kg/h'], ['_kg_h', 'kg/h'], ['_lph', 'L/h'], ['_l_h', 'L/h'], ['_pct', '%'], ['_ms', 'ms'], ['_s', 's'],
  ['_a', 'A'], ['_v', 'V'], ['_frac', '1']];

// {base, unit} of a name with a unit suffix (speed_kph -> speed, km/h); unit '' when none.
export function splitUnitSuffix(name) {
  const n = normalize(name);
  if (n === 'cycsecs' || n === 'secs') return {base: name, unit: 's'};
  if (n === 'cycmps') return {base: name, unit: 'm/s'};
  for (const [suffix, unit] of SUFFIXES) {
    if (n.endsWith(suffix)) return {base: name.slice(0, name.length - suffix.length), unit};
  }
  return {base: name, unit: ''};
}

// "speed [km/h]", "speed (km/h)", "speed / km/h" -> {name, unit}.
export function splitHeaderUnit(header) {
  const text = header.trim();
  let m = text.match(/^(.*?)\s*[[(]\s*([^\])]*?)\s*[\])]$/);
  if (m && m[1]) return {name: m[1], unit: m[2]};
  m = text.match(/^(.*?)\s+\/\s+(\S.*)$/);
  if (m && m[1]) return {name: m[1], unit: m[2]};
  return {name: text, unit: ''};
}

const KNOWN_UNITS = new Set(['s', 'ms', 'min', 'h', 'km/h', 'kph', 'm/s', 'mph', 'rpm', '1/min', 'rad/s', 'nm', 'n·m', 'n.m',
  'g/s', 'g/h', 'kg/h', 'l/h', 'ml/s', 'gal/h', 'a', 'ma', 'v', '%', '-', '1']);

function splitLine(line, sep) {
  const cells = [];
  let cell = '';
  let quoted = false;
  for (let i = 0; i < line.length; i += 1) {
    const c = line[i];
    if (quoted) {
      if (c === '"' && line[i + 1] === '"') { cell += '"'; i += 1; } else if (c === '"') quoted = false; else cell += c;
    } else if (c === '"' && cell.trim() === '') {
      quoted = true;
    } else if (c === sep) {
      cells.push(cell.trim());
      cell = '';
    } else {
      cell += c;
    }
  }
  cells.push(cell.trim());
  return cells;
}

function isNumber(cell, decimalComma) {
  const text = decimalComma ? cell.replace(',', '.') : cell;
  return text !== '' && Number.isFinite(Number(text));
}

// The columns of a CSV/TSV text: [{name, header, unit}] (unit '' when the file gives none),
// the separator and the header's line (1-based); null when no header line is found.
export function readHeader(text) {
  const lines = text.replace(/^\ufeff/, '').split(/\r\n|\n|\r/);
  const content = lines.map((line, i) => ({line, n: i + 1})).filter(({line}) => line.trim() && !line.trimStart().startsWith('#'));
  const sample = content.slice(0, 40).map((l) => l.line).join('\n');
  const sep = sample.includes('\t') ? '\t' : sample.includes(';') ? ';' : ',';
  const decimalComma = sep !== ',';
  const numeric = (cells) => {
    const filled = cells.filter((c) => c !== '');
    return filled.length > 0 && filled.filter((c) => isNumber(c, decimalComma)).length * 2 > filled.length;
  };
  const rows = content.map(({line, n}) => ({cells: splitLine(line, sep), n}));
  const first = rows.findIndex((r) => numeric(r.cells));
  if (first <= 0) return null;
  // The header is the last text line before the numbers, or the one above a units row.
  let header = first - 1;
  let unitsRow = null;
  const isUnitsRow = (cells) => cells.every((c) => c === '' || /^[[(].*[\])]$/.test(c) || KNOWN_UNITS.has(c.toLowerCase()));
  if (header > 0 && isUnitsRow(rows[header].cells)) {
    unitsRow = rows[header].cells;
    header -= 1;
  }
  const columns = rows[header].cells.map((cell, i) => {
    const {name, unit} = splitHeaderUnit(cell);
    const fromRow = unitsRow && unitsRow[i] ? unitsRow[i].replace(/^[[(]\s*|\s*[\])]$/g, '') : '';
    return {name, header: cell, unit: unit || fromRow};
  });
  return {columns, separator: sep, headerLine: rows[header].n};
}

// {signal: column name} for the signals a column is named like (the server's rules).
export function guessChannels(columns) {
  const keys = columns.map((c) => {
    const name = c.name.split('\\')[0];
    return [normalize(name), normalize(splitUnitSuffix(name).base)];
  });
  const out = {};
  for (const [signal, , aliases] of SIGNALS) {
    for (const alias of aliases) {
      const i = keys.findIndex(([full, base]) => full === alias || base === alias);
      if (i >= 0) {
        out[signal] = columns[i].name;
        break;
      }
    }
  }
  return out;
}

// The unit a column is read in: the file's, else its name's suffix ('' when neither).
export function unitOf(column) {
  return column.unit || splitUnitSuffix(column.name).unit;
}
