// The summary table shaped like the paper's Table 1: one row per metric, one column per
// run, and for two or more runs a "% vs <first>" column for every other run.
import {h, fmt} from './dom.js';

// [summary key, label, decimals]
export const TABLE1_ROWS = [
  ['initial_soc_pct', 'Initial SOC %', 2],
  ['final_soc_pct', 'Final SOC %', 2],
  ['engine_fuel_economy_mpg', 'Engine fuel economy mpg', 2],
  ['engine_efficiency_pct', 'Engine efficiency %', 2],
  ['motor_discharge_efficiency_pct', 'Motor discharge efficiency %', 2],
  ['motor_charge_efficiency_pct', 'Motor charge efficiency %', 2],
  ['vehicle_fuel_economy_mpgge', 'Vehicle fuel economy mpgge', 2],
  ['vehicle_efficiency_pct', 'Vehicle efficiency %', 2],
];
const MORE_ROWS = [
  ['fuel_g', 'Fuel g', 1],
  ['distance_km', 'Distance km', 3],
  ['energy_balance_error_pct', 'Energy balance error %', 3],
];
// A check that should be near zero: a % difference of it says nothing.
const NO_DIFF = new Set(['energy_balance_error_pct']);

// Which way a metric is better: +1 higher is better (economy, efficiency), -1 lower is
// better (fuel, energy per km, losses, trace misses, shifts), 0 neither (SOC, distance:
// a difference is a fact, not a verdict). The comparison colours by this, not by sign.
const HIGHER_BETTER = /(fuel_economy_mpg|mpgge|_efficiency(_pct)?)$/;
const LOWER_BETTER = /^(fuel_g|fuel_l|fuel_g_per_km|ec_.*_wh_per_km|shifts|shifts_per_km|engine_starts|trace_miss_.*|max_speed_error_mps|distance_short_m|limit_violation_steps|friction_brake_energy_j|j2951_rmsse_mps|soc_corrected_fuel_g|gap_to_dp_pct|hunting.*)$/;
export function betterDirection(key) {
  if (HIGHER_BETTER.test(key)) return 1;
  if (LOWER_BETTER.test(key)) return -1;
  return 0;
}

function label(key) {
  return key.replace(/_pct$/, ' %').replace(/_/g, ' ');
}

function metricRow(runs, [key, text, digits], cls, diffs) {
  const ref = runs[0];
  const refValue = ref.summary ? ref.summary[key] : undefined;
  const diffCells = diffs ? runs.slice(1).map((r) => {
    const value = r.summary ? r.summary[key] : undefined;
    const d = !NO_DIFF.has(key) && typeof value === 'number' && typeof refValue === 'number' && refValue !== 0
      ? ((value - refValue) / Math.abs(refValue)) * 100 : NaN;
    const verdict = Number.isFinite(d) && Math.abs(d) >= 0.005 ? Math.sign(d) * betterDirection(key) : 0;
    const tone = verdict > 0 ? ' better' : verdict < 0 ? ' worse' : '';
    return h('td', {class: `num${tone}`, title: verdict > 0 ? 'better' : verdict < 0 ? 'worse' : null},
      Number.isFinite(d) ? `${d > 0 ? '+' : ''}${fmt(d, 2)}` : '—');
  }) : [];
  return h('tr', {class: cls, 'data-metric': key}, h('th', {scope: 'row'}, text),
    runs.map((r) => h('td', {class: 'num'}, fmt(r.summary ? r.summary[key] : undefined, digits))), diffCells);
}

function metricTable(runs, rows, {caption, diffs, testid, classFor}) {
  const ref = runs[0];
  const headers = [h('th', {scope: 'col'}, 'Metric'), runs.map((r) => h('th', {scope: 'col', class: 'num'}, r.label)),
    diffs ? runs.slice(1).map((r) => h('th', {scope: 'col', class: 'num'}, `${r.label} vs ${ref.label} %`)) : []];
  const present = rows.filter(([key]) => runs.some((r) => r.summary && typeof r.summary[key] === 'number'));
  return h('div', {class: 'table-scroll'}, h('table', {class: 'summary', 'data-testid': testid},
    caption ? h('caption', {}, caption) : null,
    h('thead', {}, h('tr', {}, headers)),
    h('tbody', {}, present.map((row) => metricRow(runs, row, classFor(row[0]), diffs)))));
}

// runs: [{label, summary}]. The Table 1 rows (and fuel, distance, energy balance) first;
// every other numeric metric in a collapsed "All metrics" table. `diffs` (default: two or
// more runs) adds a "% vs the first" column per other run.
export function summaryTable(runs, {allMetrics = true, diffs = runs.length > 1} = {}) {
  const main = [...TABLE1_ROWS, ...MORE_ROWS];
  const table1 = new Set(TABLE1_ROWS.map(([k]) => k));
  const known = new Set(main.map(([k]) => k));
  const classFor = (key) => (table1.has(key) ? 'table1' : 'more');
  const caption = diffs ? `Differences relative to ${runs[0].label}` : 'Table 1 layout';
  const first = metricTable(runs, main, {caption, diffs, testid: 'summary-table', classFor});
  if (!allMetrics) return first;
  const extra = new Set();
  for (const {summary} of runs) {
    for (const [key, value] of Object.entries(summary || {})) if (!known.has(key) && typeof value === 'number') extra.add(key);
  }
  if (!extra.size) return first;
  const rest = [...extra].sort().map((key) => [key, label(key), 3]);
  return h('div', {}, first, h('details', {class: 'more-metrics'}, h('summary', {}, `All metrics (${rest.length} more)`),
    metricTable(runs, rest, {diffs, testid: 'summary-more', classFor})));
}
