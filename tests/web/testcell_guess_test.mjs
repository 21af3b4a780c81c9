// The page's channel guessing (web/js/testcell.js) against the server's rules: the signal
// names and aliases of server/testcell/measured_file.cc Keys() and the unit suffixes of
// server/codec/unit_text.cc SplitUnitSuffix, read from the sources (a rule changed on one
// side only fails here), and the header reader on the file shapes the server reads.
//
//   node tests/web/testcell_guess_test.mjs REPOSITORY_ROOT
import {readFileSync} from 'node:fs';
import {join, resolve} from 'node:path';
import {pathToFileURL} from 'node:url';

const root = resolve(process.argv[2] || '.');
const {SIGNALS, readHeader, guessChannels, splitUnitSuffix, unitOf} = await import(pathToFileURL(join(root, 'web/js/testcell.js')));

let failures = 0;
function check(condition, what) {
  if (!condition) {
    failures += 1;
    console.log(`FAIL  ${what}`);
  }
}
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// The server's Keys(): {"key", Quantity::..., "unit", min, max, {"alias", ...}}.
const keysSource = readFileSync(join(root, 'server/testcell/measured_file.cc'), 'utf8');
const keysBlock = keysSource.slice(keysSource.indexOf('kKeys = {'), keysSource.indexOf('return kKeys;'));
const server = [...keysBlock.matchAll(/\{"(\w+)",\s*(?:Quantity::\w+|std::nullopt),[^{]*\{([^}]*)\}\}/g)]
  .map((m) => [m[1], [...m[2].matchAll(/"([^"]*)"/g)].map((a) => a[1])]);
check(server.length === 15, `the server's key table was read (${server.length} keys)`);
const page = [['time', SIGNALS[0][2]], ...SIGNALS.slice(1).map(([k, , a]) => [k, a])];
check(same(server.map(([k]) => k), page.map(([k]) => k)), `the same signals in the same order (server ${server.map(([k]) => k)})`);
for (const [key, aliases] of server) {
  const mine = page.find(([k]) => k === key);
  check(mine && same(mine[1], aliases), `${key}: the same aliases as the server (${aliases})`);
}
check(SIGNALS.length === server.length, 'time is a signal of the mapping too');

// The server's unit suffixes, in order.
const unitSource = readFileSync(join(root, 'server/codec/unit_text.cc'), 'utf8');
const suffixBlock = unitSource.slice(unitSource.indexOf('kSuffixes[] = {'), unitSource.indexOf('for (const Suffix& s : kSuffixes)'));
const suffixes = [...suffixBlock.matchAll(/\{"(_\w+)",\s*"([^"]*)"\}/g)].map((m) => [m[1], m[2]]);
check(suffixes.length > 15, `the server's suffixes were read (${suffixes.length})`);
for (const [suffix, unit] of suffixes) {
  const got = splitUnitSuffix(`x${suffix}`);
  check(got.base === 'x' && got.unit === unit, `suffix ${suffix} -> ${unit} (${JSON.stringify(got)})`);
}

// hevcal's own time-series CSV: every canonical column is guessed.
const own = readHeader('time_s,target_speed_kph,speed_kph,app_pct,gear,engine_on,engine_speed_rpm,engine_torque_nm,fuel_gps,'
  + 'motor_speed_rpm,motor_torque_nm,battery_current_a,battery_voltage_v,soc_pct,friction_brake_w,mode\n0,0,0,0,1,0,0,0,0,0,0,0,300,35,0,stop\n');
check(own && own.columns.length === 16, 'the run CSV header has 16 columns');
const g = guessChannels(own.columns);
check(same(g, {time: 'time_s', speed: 'speed_kph', app: 'app_pct', gear: 'gear', engine_speed: 'engine_speed_rpm',
  engine_torque: 'engine_torque_nm', fuel_rate: 'fuel_gps', motor_speed: 'motor_speed_rpm', motor_torque: 'motor_torque_nm',
  battery_current: 'battery_current_a', battery_voltage: 'battery_voltage_v', soc: 'soc_pct'}), `run CSV guesses ${JSON.stringify(g)}`);
check(unitOf(own.columns[2]) === 'km/h' && unitOf(own.columns[8]) === 'g/s', 'units from the name suffixes');

// A test-cell export: BOM, comment, title line, ';' with decimal commas, units in brackets.
const cell = readHeader('\ufeff# VETL 4WD\nRun 12 UDDS\nZeit [s];VehSpd (km/h);nmot [1/min];HvSoc [%];FuelFlow [L/h]\n0,0;0,0;800;35,2;0,4\n');
check(cell && cell.separator === ';' && cell.headerLine === 3, `semicolons, header on line 3 (${JSON.stringify(cell)})`);
check(same(cell.columns.map((c) => [c.name, c.unit]), [['Zeit', 's'], ['VehSpd', 'km/h'], ['nmot', '1/min'], ['HvSoc', '%'],
  ['FuelFlow', 'L/h']]), `names and bracketed units (${JSON.stringify(cell.columns)})`);
check(same(guessChannels(cell.columns), {time: 'Zeit', speed: 'VehSpd', engine_speed: 'nmot'}),
  `VehSpd, nmot and Zeit guessed, HvSoc and FuelFlow left to the mapping (${JSON.stringify(guessChannels(cell.columns))})`);

// Tabs and a units row under the header.
const tsv = readHeader('t\tvehicle speed\tgear\n[s]\t[mph]\t\n0\t0\t1\n');
check(tsv && tsv.separator === '\t' && same(tsv.columns.map((c) => c.unit), ['s', 'mph', '']), `units row (${JSON.stringify(tsv)})`);
check(same(guessChannels(tsv.columns), {time: 't', speed: 'vehicle speed', gear: 'gear'}), 'tab-separated guesses');
check(readHeader('1,2\n3,4\n') === null, 'no header line: null');

console.log(failures ? `${failures} failed` : 'ok: the page guesses channels as the server does');
process.exit(failures ? 1 : 0);
