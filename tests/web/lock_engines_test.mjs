// Every package pinned in package-lock.json must run on Debian 12's own Node.js (18.19),
// the one deploy/install-deps.sh installs on a new machine. A development machine with a
// newer Node.js would not notice a bump that drops it (playwright-core 1.62 did: it exits
// with "Playwright requires Node.js 20 or higher"), so the lock file is checked here.
//
//   node tests/web/lock_engines_test.mjs [package-lock.json] [NODE_VERSION=18.19.0]
import {readFileSync} from 'node:fs';

const lockPath = process.argv[2] ?? new URL('../../package-lock.json', import.meta.url);
const target = (process.argv[3] ?? '18.19.0').split('.').map(Number);

// Compares dotted versions; missing parts count as 0.
function compare(a, b) {
  for (let i = 0; i < Math.max(a.length, b.length); ++i) {
    const d = (a[i] ?? 0) - (b[i] ?? 0);
    if (d !== 0) return d;
  }
  return 0;
}

// Whether `version` satisfies one comparator set of an engines range ("<op>X.Y.Z" terms
// joined by spaces; "||" separates alternatives). Throws on a form it does not know, so
// that an unchecked range fails loudly instead of passing.
export function satisfies(range, version) {
  return range.split('||').some(alternative => alternative.trim().split(/\s+/).every(term => {
    if (term === '*' || term === '') return true;
    const m = /^(>=|<=|>|<|=|\^|~)?v?(\d+(?:\.\d+){0,2})(?:\.x)?$/.exec(term);
    if (!m) throw new Error(`engines range "${range}": cannot read "${term}"`);
    const bound = m[2].split('.').map(Number);
    const c = compare(version, bound);
    switch (m[1] ?? '=') {
      case '>=': return c >= 0;
      case '>': return c > 0;
      case '<=': return c <= 0;
      case '<': return c < 0;
      case '^': return c >= 0 && version[0] === bound[0];
      case '~': return c >= 0 && version[0] === bound[0] && version[1] === (bound[1] ?? version[1]);
      default: return bound.every((part, i) => part === version[i]);
    }
  }));
}

const selfCheck = [['>=18', true], ['>=20', false], ['>=18.20.0', false], ['^18.12.0', true], ['>=14 <17', false],
                   ['>= 16', null], ['>=16 || >=20', true]];
let failures = 0;
for (const [range, expected] of selfCheck) {
  let got;
  try { got = satisfies(range, [18, 19, 0]); } catch { got = null; }
  if (got !== expected) { console.log(`FAIL  self-check: "${range}" on 18.19.0 gave ${got}, expected ${expected}`); ++failures; }
}

const lock = JSON.parse(readFileSync(lockPath, 'utf8'));
let checked = 0;
for (const [path, entry] of Object.entries(lock.packages ?? {})) {
  const range = entry.engines?.node;
  if (path === '' || !range) continue;
  ++checked;
  let ok;
  try { ok = satisfies(range, target); } catch (e) { console.log(`FAIL  ${path}: ${e.message}`); ++failures; continue; }
  if (!ok) {
    console.log(`FAIL  ${path}@${entry.version} needs node ${range}, Debian 12 has ${target.join('.')}`);
    ++failures;
  }
}
console.log(`${checked} packages with an engines.node range checked against node ${target.join('.')}, ${failures} failures`);
process.exit(failures === 0 && checked > 0 ? 0 : 1);
