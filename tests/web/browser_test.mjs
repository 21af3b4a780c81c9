// The browser test of the web page: playwright-core drives Debian's /usr/bin/chromium
// (headless, a new empty user-data dir, the flags of the machine notes) against the real
// `hevcal serve` with a temporary database (server.mjs).
//
//   node tests/web/browser_test.mjs --binary build/hevcal --web web --shared ../shared \
//        --out build/tests/web/output
//
// Steps: sign in (keyboard) and see the role; upload the ADVISOR engine map's grid CSVs by
// drag and drop and see it listed; upload a broken one and see the error next to the
// field; view the map; upload the vehicle and cycles; generate a calibration and watch the
// progress reach 100 %; see one shift line per gear pair and direction; move the SOC
// slider; download a DCM; release; simulate eec2 and see the summary; the run's traces;
// compare two runs; upload a test run (a simulated run's CSV), compare it with the simulation
// (overlay, Table 2 with about 0 % fuel difference), a bad upload's errors at the fields, two test
// runs compared, an MDF4 test run; the jobs list and cancelling a job; the study forms (compare
// strategies against the DP, calibrate an adaptive ECMS); the layout at laptop size. Any
// console error not expected by a step fails the test. A screenshot of every step goes to
// --out; the timings (performance.now() in the page) are printed and written to
// --out/perf.json.
import {chromium} from 'playwright-core';
import {mkdtempSync, mkdirSync, readFileSync, readdirSync, writeFileSync, rmSync, existsSync} from 'node:fs';
import {tmpdir} from 'node:os';
import {join, resolve, basename} from 'node:path';
import {startServer} from './server.mjs';

function args() {
  const out = {binary: 'build/hevcal', web: 'web', shared: '../shared', out: 'build/tests/web/output',
    chromium: process.env.HEVCAL_CHROMIUM || '/usr/bin/chromium'};
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i += 2) out[argv[i].replace(/^--/, '')] = argv[i + 1];
  for (const key of ['binary', 'web', 'shared', 'out']) out[key] = resolve(out[key]);
  return out;
}

const opt = args();
const data = join(opt.shared, 'data');
const engineDir = join(data, 'maps/engine/advisor_fc_si95_saturn_1p9l');
mkdirSync(opt.out, {recursive: true});
for (const f of readdirSync(opt.out)) if (/\.(png|dcm)$/.test(f)) rmSync(join(opt.out, f));

// Chromium flags of .library/env/machines/cpp.md (headless is Playwright's option).
const CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

const results = [];
const consoleErrors = [];
let allowedConsole = [];  // regexes a step expects (e.g. the 400 of a refused upload)
let currentStep = '';
let shot = 0;
const perf = {};

function check(condition, what) {
  if (!condition) throw new Error(`check failed: ${what}`);
}

async function screenshot(page, name) {
  shot += 1;
  const file = join(opt.out, `${String(shot).padStart(2, '0')}-${name}.png`);
  await page.screenshot({path: file, fullPage: true});
  return file;
}

async function step(page, name, fn) {
  currentStep = name;
  const started = Date.now();
  try {
    await fn();
    results.push({name, ok: true, ms: Date.now() - started});
    console.log(`ok    ${name} (${Date.now() - started} ms)`);
    return true;
  } catch (err) {
    results.push({name, ok: false, error: err.message});
    console.log(`FAIL  ${name}: ${err.stack || err.message}`);
    try { await screenshot(page, `FAILED-${name.replace(/[^a-z0-9]+/gi, '-')}`); } catch { /* page gone */ }
    return false;
  } finally {
    allowedConsole = [];
  }
}

// Drops `files` ([{name, text}]) on the element `selector` as a real drag and drop would.
async function dropFiles(page, selector, files) {
  await page.evaluate(({selector, files}) => {
    const dt = new DataTransfer();
    for (const f of files) dt.items.add(new File([f.text], f.name, {type: f.name.endsWith('.json') ? 'application/json' : 'text/csv'}));
    const target = document.querySelector(selector);
    for (const type of ['dragenter', 'dragover', 'drop']) {
      target.dispatchEvent(new DragEvent(type, {dataTransfer: dt, bubbles: true, cancelable: true}));
    }
  }, {selector, files});
}

const fileOf = (path) => ({name: basename(path), text: readFileSync(path, 'utf8')});

// GET `path` with the signed-in page's token; the parsed JSON.
async function getJson(page, path) {
  return page.evaluate(async (p) => (await fetch(p, {headers: {Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`}})).json(), path);
}

async function waitJob(page, timeoutMs) {
  const panel = page.locator('[data-testid=job-panel]').last();
  await panel.waitFor({timeout: 15000});
  const seen = new Set();
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const status = await panel.getAttribute('data-status');
    const pct = await panel.locator('.progress').getAttribute('data-progress');
    seen.add(Number(pct));
    if (['succeeded', 'failed', 'cancelled', 'interrupted'].includes(status)) return {status, pct: Number(pct), seen};
    if (Date.now() > deadline) throw new Error(`the job did not finish in ${timeoutMs} ms (status ${status}, ${pct} %)`);
    await page.waitForTimeout(100);
  }
}

// Any console error (a failed request included) of `page` not expected by the step fails the test.
function watchConsole(page) {
  page.on('console', (msg) => {
    if (msg.type() !== 'error') return;
    const text = msg.text();
    if (allowedConsole.some((re) => re.test(text))) return;
    consoleErrors.push(`[${currentStep}] ${text} ${msg.location() ? msg.location().url : ''}`);
  });
  page.on('pageerror', (err) => consoleErrors.push(`[${currentStep}] page error: ${err.message}`));
}

async function main() {
  for (const path of [opt.binary, join(opt.web, 'index.html'), join(opt.web, 'vendor/plotly.min.js'), engineDir, opt.chromium]) {
    if (!existsSync(path)) throw new Error(`missing ${path} (run deploy/web-setup.sh for web/vendor; install chromium)`);
  }
  const server = await startServer({binary: opt.binary, web: opt.web});
  const profile = mkdtempSync(join(tmpdir(), 'hevcal-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: opt.chromium, headless: true, args: CHROMIUM_ARGS,
    viewport: {width: 1280, height: 800}, acceptDownloads: true});
  const page = context.pages()[0] || await context.newPage();
  page.setDefaultTimeout(20000);
  watchConsole(page);
  // The page runs under the server's Content-Security-Policy: every violation is recorded
  // (it is also a console error).
  await page.addInitScript(() => {
    window.hevcalCspViolations = [];
    document.addEventListener('securitypolicyviolation',
      (e) => window.hevcalCspViolations.push(`${e.violatedDirective} ${e.blockedURI}`));
  });

  const base = server.base;
  let ok = true;
  const run = async (name, fn) => { if (ok) ok = await step(page, name, fn); else results.push({name, ok: false, error: 'not run'}); };

  await run('sign in with the keyboard and see the role', async () => {
    await page.goto(`${base}/`);
    await page.waitForURL(/#\/signin$/);
    await screenshot(page, 'signin');
    check(await page.evaluate(() => document.activeElement && document.activeElement.name === 'token'), 'the token field has the focus');
    allowedConsole = [/status of 401/];
    await page.keyboard.type('not-a-token');
    await page.keyboard.press('Enter');
    await page.locator('.field.has-error .field-error', {hasText: 'not valid'}).waitFor();
    await screenshot(page, 'signin-refused');
    await page.keyboard.press('Control+A');
    await page.keyboard.type(server.tokens.releaser);
    await page.keyboard.press('Enter');
    await page.waitForURL(/#\/maps$/);
    await page.locator('[data-testid=role]').filter({hasText: 'releaser'}).waitFor();
    check(await page.evaluate(() => sessionStorage.getItem('hevcal.token')) === server.tokens.releaser, 'token in sessionStorage');
    check(await page.evaluate(() => localStorage.length) === 0, 'nothing in localStorage');
    await screenshot(page, 'maps-empty');
  });

  await run('upload the ADVISOR engine map grid CSVs by drag and drop and see it listed', async () => {
    const files = ['fuel_rate_g_per_s.csv', 'efficiency.csv', 'bsfc_g_per_kWh.csv', 'max_torque.csv', 'properties.csv']
      .map((f) => fileOf(join(engineDir, f)));
    await dropFiles(page, '[data-testid=map-drop]', files);
    await page.locator('select[data-table=fuel_gps]').waitFor();
    check(await page.locator('select[data-table=fuel_gps]').inputValue() === 'fuel_rate_g_per_s.csv', 'fuel_gps guessed from the file name');
    check(await page.locator('select[data-table=max_torque_nm]').inputValue() === 'max_torque.csv', 'max_torque_nm guessed');
    check(await page.locator('input[name="fuel.lhv_j_per_g"]').inputValue() === '42600.0', 'LHV from properties.csv');
    await page.getByLabel('Name', {exact: true}).fill('saturn-1p9l');
    check(await page.locator('input[name=min_rpm]').inputValue() === '500', 'min_rpm defaults to the first grid speed');
    const idleHint = await page.locator('input[name=idle_rpm]').evaluate((el) => el.closest('.field').querySelector('.hint').textContent);
    check(/at most the minimum speed/.test(idleHint), `the idle hint says it must not exceed the minimum speed (${idleHint})`);
    await page.locator('input[name=idle_rpm]').fill('800');
    await page.locator('input[name=min_rpm]').fill('1000');
    await screenshot(page, 'engine-upload-form');
    await page.getByRole('button', {name: 'Upload map'}).click();
    await page.locator('.msg-ok').filter({hasText: 'Stored engine saturn-1p9l version 1'}).waitFor();
    await page.locator('[data-testid=maps-engine] tr[data-name="saturn-1p9l"]').waitFor();
    await screenshot(page, 'engine-listed');
  });

  await run('upload a broken engine map and see the error next to the field', async () => {
    allowedConsole = [/status of 400/];
    await page.reload();
    await page.locator('[data-testid=map-files]').waitFor({state: 'attached'});
    const broken = readFileSync(join(engineDir, 'fuel_rate_g_per_s.csv'), 'utf8').split('\n');
    broken[3] = broken[3].replace(/,[^,]+,/, ',not-a-number,');
    const dir = mkdtempSync(join(tmpdir(), 'hevcal-broken-'));
    writeFileSync(join(dir, 'fuel_rate_g_per_s.csv'), broken.join('\n'));
    writeFileSync(join(dir, 'max_torque.csv'), readFileSync(join(engineDir, 'max_torque.csv')));
    await page.locator('[data-testid=map-files]').setInputFiles([join(dir, 'fuel_rate_g_per_s.csv'), join(dir, 'max_torque.csv')]);
    await page.getByLabel('Name', {exact: true}).fill('broken-engine');
    await page.locator('input[name=idle_rpm]').fill('800');
    await page.locator('input[name=min_rpm]').fill('1000');
    await page.getByRole('button', {name: 'Upload map'}).click();
    const row = page.locator('.file-row[data-field="/fuel_gps"]');
    await row.locator('.field-error').filter({hasText: 'not a number'}).waitFor();
    check(await row.evaluate((el) => el.classList.contains('has-error')), 'the fuel_gps row is marked');
    check(await page.locator('.has-error').count() === 1, 'only the offending field is marked');
    await screenshot(page, 'engine-broken-error');
    rmSync(dir, {recursive: true, force: true});
  });

  await run('upload a map JSON by drag and drop', async () => {
    await page.reload();
    await page.locator('[data-testid=map-drop]').waitFor();
    await dropFiles(page, '[data-testid=map-drop]', [fileOf(join(data, 'json/maps/motor-uqm-pm100.json'))]);
    await page.locator('.file-row', {hasText: 'Map JSON: motor-uqm-pm100.json'}).waitFor();
    check(await page.getByLabel('Kind').inputValue() === 'motor', 'the kind comes from the JSON');
    check(await page.getByLabel('Name', {exact: true}).inputValue() === 'uqm-pm100', 'the name comes from the JSON');
    await page.getByRole('button', {name: 'Upload map'}).click();
    await page.locator('.msg-ok', {hasText: 'motor uqm-pm100 version 1'}).waitFor();
    await page.locator('[data-testid=maps-motor] tr[data-name="uqm-pm100"]').waitFor();
  });

  await run('view the engine map as an efficiency contour with the WOT curve', async () => {
    await page.goto(`${base}/#/maps/engine/saturn-1p9l`);
    await page.locator('#map-plot .contour').first().waitFor({state: 'attached'});
    const traces = await page.evaluate(() => document.getElementById('map-plot').data.map((t) => t.type + ':' + t.name));
    check(traces.includes('contour:efficiency') && traces.includes('scatter:WOT torque'), `contour and WOT traces (${traces})`);
    await screenshot(page, 'engine-map');
  });

  await run('upload the vehicle and the cycles', async () => {
    await page.goto(`${base}/#/vehicles`);
    await page.locator('[data-testid=vehicle-upload-file]').setInputFiles(join(data, 'json/vehicles/p3-camaro-demo.json'));
    await page.getByRole('button', {name: 'Upload vehicle'}).click();
    await page.locator('[data-testid=vehicles] tr[data-name="p3-camaro-demo"]').waitFor();
    await page.locator('[data-testid=vehicles] a', {hasText: 'p3-camaro-demo'}).click();
    await page.locator('[data-testid=vehicle-maps] tr[data-kind=engine]').waitFor();
    await screenshot(page, 'vehicle');
    await page.goto(`${base}/#/cycles`);
    for (const cycle of ['udds', 'hwfet', 'us06']) {
      await page.getByLabel('Name', {exact: true}).fill('');
      await page.locator('[data-testid=cycle-upload-file]').setInputFiles(join(data, `cycles/${cycle}.csv`));
      await page.getByRole('button', {name: 'Upload cycle'}).click();
      await page.locator(`[data-testid=cycles] tr[data-name="${cycle}"]`).waitFor();
    }
    // The list says how long, how far and how fast each cycle is (UDDS: 1369 s, 11.99 km, 91.2 km/h).
    const udds = page.locator('[data-testid=cycles] tr[data-name="udds"] td');
    await page.waitForFunction(() => !document.querySelector('[data-testid=cycles] tr[data-name="udds"]').textContent.includes('…'));
    const cells = await udds.allTextContents();
    check(cells[3] === '1,369' && cells[4] === '11.99' && cells[5] === '91.2', `udds duration, distance, top speed (${cells})`);
    await screenshot(page, 'cycles');
  });

  await run('view the motor map and the battery curves the vehicle brought', async () => {
    await page.goto(`${base}/#/maps`);
    await page.locator('[data-testid=maps-motor] a').first().click();
    await page.locator('#map-plot .contour').first().waitFor({state: 'attached'});
    const motor = await page.evaluate(() => document.getElementById('map-plot').data.map((t) => t.name));
    check(motor.includes('maximum torque') && motor.includes('minimum (regen) torque'), `motor torque limits (${motor})`);
    await screenshot(page, 'motor-map');
    await page.goto(`${base}/#/maps`);
    await page.locator('[data-testid=maps-battery] a').first().click();
    await page.locator('#map-plot .scatterlayer .trace').nth(2).waitFor({state: 'attached'});
    const battery = await page.evaluate(() => document.getElementById('map-plot').data.map((t) => t.name));
    check(battery.join() === 'OCV (V),R discharge (mΩ),R charge (mΩ)', `battery curves (${battery})`);
    await screenshot(page, 'battery-map');
  });

  {
    let gears = 0;
    await run('Generate shows every invalid field at once', async () => {
      allowedConsole = [/status of 400/];
      await page.goto(`${base}/#/generate?vehicle=p3-camaro-demo`);
      await page.locator('[data-testid=generate-form]').waitFor();
      // The paper's symbols come with words and their equation.
      const hint = await page.locator('input[name="params.weight_efficiency"]').evaluate((el) => el.closest('.field').querySelector('.hint').textContent);
      check(/efficiency/.test(hint) && /Eq 11/.test(hint), `W_η explained in its hint (${hint})`);
      await page.getByLabel('Calibration name').fill('p3-refused');
      await page.locator('input[name="params.weight_efficiency"]').fill('lots');
      await page.locator('input[name="params.hysteresis_kph"]').fill('500');
      await page.getByRole('button', {name: 'Generate'}).click();
      await page.locator('.field.has-error').nth(1).waitFor();
      const marked = await page.locator('.field.has-error input').evaluateAll((els) => els.map((e) => e.name).sort());
      check(marked.join() === 'params.hysteresis_kph,params.weight_efficiency', `both fields marked (${marked})`);
      check(await page.locator('[data-testid=job-panel]').count() === 0, 'no job was started');
      await screenshot(page, 'generate-two-errors');
      await page.goto(`${base}/#/maps`);  // the next step opens a fresh form
    });

    await run('Generate: the SOC layers follow the SOC target until they are typed', async () => {
      await page.goto(`${base}/#/generate?vehicle=p3-camaro-demo`);
      await page.locator('[data-testid=generate-form]').waitFor();
      const layers = page.locator('input[name="params.soc_pct"]');
      const target = page.locator('input[name="params.soc_target_pct"]');
      await target.fill('55');
      check(await layers.inputValue() === '50, 52, 54, 55, 56, 58, 60', `layers around 55 % (${await layers.inputValue()})`);
      await layers.fill('45, 55, 65');
      await target.fill('50');
      check(await layers.inputValue() === '45, 55, 65', `typed layers kept (${await layers.inputValue()})`);
      await page.goto(`${base}/#/maps`);  // the next step opens a fresh form
    });

    await run('generate a calibration and watch the progress reach 100 %', async () => {
      await page.goto(`${base}/#/generate?vehicle=p3-camaro-demo`);
      await page.locator('[data-testid=generate-form]').waitFor();
      await page.getByLabel('Calibration name').fill('p3-web');
      await page.getByRole('button', {name: 'Generate'}).click();
      await page.locator('[data-testid=job-panel]').waitFor();
      await screenshot(page, 'generate-running');
      const job = await waitJob(page, 600000);
      check(job.status === 'succeeded', `the generate job succeeded (${job.status})`);
      check(job.pct === 100, `progress reached 100 % (${job.pct})`);
      console.log(`      progress values seen: ${[...job.seen].sort((a, b) => a - b).join(', ')}`);
      await page.locator('[data-testid=open-calibration]').waitFor();
      await screenshot(page, 'generate-done');
    });

    await run('see one shift line per gear pair and direction, move the SOC slider', async () => {
      await page.locator('[data-testid=open-calibration]').click();
      await page.locator('#shift-lines .scatterlayer .trace').first().waitFor({state: 'attached'});
      const info = await page.evaluate(() => {
        const gd = document.getElementById('shift-lines');
        return {up: gd.data.filter((t) => t.meta.direction === 'up'), down: gd.data.filter((t) => t.meta.direction === 'down'),
          paths: gd.querySelectorAll('.scatterlayer .trace').length, layers: Number(document.getElementById('soc-layer').max) + 1};
      });
      const heading = await page.locator('h1').textContent();
      gears = info.up.length + 1;
      check(info.up.length >= 1 && info.up.length === info.down.length, `as many upshift as downshift lines (${info.up.length}, ${info.down.length})`);
      check(info.paths === info.up.length + info.down.length, `one drawn trace per line (${info.paths})`);
      check(info.up.every((t) => t.line.dash === 'solid') && info.down.every((t) => t.line.dash === 'dash'), 'upshift solid, downshift dashed');
      check(new Set(info.up.map((t) => t.meta.pair)).size === gears - 1, 'one upshift line per gear pair');
      check(info.layers > 1, `a 3-D schedule (${info.layers} layers)`);
      console.log(`      ${heading}: ${gears} gears, ${info.up.length} upshift + ${info.down.length} downshift lines, ${info.layers} SOC layers`);
      await page.locator('#gear-map .heatmaplayer, #gear-map .hm').first().waitFor({state: 'attached'});
      await screenshot(page, 'calibration');
      const slider = page.locator('#soc-layer');
      await slider.focus();
      const before = await page.locator('#shift-lines').getAttribute('data-soc-pct');
      // Step across every layer and back, one key press at a time as a user would.
      for (const key of ['Home', ...Array(info.layers - 1).fill('ArrowRight'), ...Array(info.layers - 1).fill('ArrowLeft')]) {
        const count = await page.evaluate(() => (window.hevcalPerf.soc_slider_redraw_ms || []).length);
        await page.keyboard.press(key);
        await page.waitForFunction((n) => (window.hevcalPerf.soc_slider_redraw_ms || []).length > n, count);
        await page.waitForTimeout(50);
      }
      await page.waitForFunction(() => document.getElementById('shift-lines').dataset.layer === '0');
      await page.waitForTimeout(200);
      const after = await page.locator('#shift-lines').getAttribute('data-soc-pct');
      check(before !== after, `the slider changed the layer (${before} -> ${after})`);
      await screenshot(page, 'calibration-soc-low');
      // The parameters panel says what each parameter does, its unit and its equation.
      await page.locator('summary', {hasText: 'Every parameter'}).click();
      const weight = await page.locator('[data-testid=params] tr[data-param="generation.weight_efficiency"] td').allTextContents();
      check(weight[2].includes('efficiency') && weight[3].includes('Eq 11'), `W_η explained (${weight})`);
      const sigma = await page.locator('[data-testid=params] tr[data-param="generation.soc_sigma_pct"] td').allTextContents();
      check(sigma[1] === '% SOC' && /tanh/.test(sigma[3]), `σ explained with unit and equation (${sigma})`);
      const undocumented = await page.locator('[data-testid=params] tr[data-param^="generation."], [data-testid=params] tr[data-param^="torque_split."], [data-testid=params] tr[data-param^="shift_logic."]')
        .evaluateAll((rows) => rows.filter((r) => !r.cells[3].textContent).map((r) => r.dataset.param));
      check(undocumented.length === 0, `every parameter explained (missing: ${undocumented})`);
      await screenshot(page, 'calibration-parameters');
      Object.assign(perf, await page.evaluate(() => window.hevcalPerf));
    });

    await run('diff against another version', async () => {
      await page.goto(`${base}/#/generate?vehicle=p3-camaro-demo`);
      await page.getByLabel('Calibration name').fill('p3-web');
      await page.locator('input[name="params.weight_efficiency"]').fill('0.8');
      await page.locator('input[name="params.weight_power_loss"]').fill('0.2');
      await page.getByRole('button', {name: 'Generate'}).click();
      const job = await waitJob(page, 600000);
      check(job.status === 'succeeded', 'second generation succeeded');
      await page.locator('[data-testid=open-calibration]').click();
      await page.locator('#shift-lines .scatterlayer .trace').first().waitFor({state: 'attached'});
      await page.getByLabel('Against', {exact: true}).selectOption({label: 'v1 (draft)'});
      await page.locator('h3', {hasText: 'v2 against v1'}).waitFor();
      await screenshot(page, 'calibration-diff');
    });

    await run('download a DCM and release (releaser role)', async () => {
      const [download] = await Promise.all([page.waitForEvent('download'), page.locator('button[data-format=dcm]').click()]);
      const target = join(opt.out, download.suggestedFilename());
      await download.saveAs(target);
      const dcm = readFileSync(target, 'utf8');
      check(/KONSERVIERUNG_FORMAT/.test(dcm), 'a DCM file (KONSERVIERUNG_FORMAT header)');
      console.log(`      downloaded ${download.suggestedFilename()} (${dcm.length} bytes)`);
      // The release gate: validate first; the checklist shows every case with its checks.
      check((await page.locator('[data-testid=validation-state]').textContent()).startsWith('Not validated'), 'not validated yet');
      await page.getByRole('button', {name: 'Validate', exact: true}).click();
      await page.locator('[data-testid=checklist] tbody tr').nth(5).waitFor({timeout: 60000});
      const cases = await page.locator('[data-testid=checklist] tbody tr').evaluateAll((rows) => rows.map((r) => r.dataset.case));
      check(cases.join(' ') === 'eec2@30 eec2@35 eec2@40 udds@35 hwfet@35 us06@35', `the default checklist (${cases})`);
      const passed = (await page.locator('[data-testid=validation-state]').textContent()).startsWith('Passed');
      check(await page.locator('[data-testid=checklist] td[data-check=charge_sustaining]').count() === 6, 'a charge-sustaining check per case');
      await screenshot(page, 'calibration-validation');
      await page.getByLabel('Release note').fill('browser test release');
      if (!passed) {
        // A failed checklist asks for an override reason, and every release for a confirmation.
        await page.getByRole('button', {name: /^Release v/}).click();
        await page.locator('text=An override reason is required.').waitFor();
        await page.getByLabel('Override reason').fill('browser test: checked on the dyno');
      }
      await page.getByRole('button', {name: /^Release v/}).click();
      await page.locator('text=Confirm the release first.').waitFor();
      await page.locator('#release-confirm').check();
      await page.getByRole('button', {name: /^Release v/}).click();
      await page.locator('[data-testid=cal-state]', {hasText: 'released'}).waitFor();
      if (!passed) await page.locator('text=Released without a passed validation. Reason: browser test: checked on the dyno').waitFor();
      await screenshot(page, 'calibration-released');
    });

    let runIds = [];
    await run('simulate eec2 and see the summary', async () => {
      await page.goto(`${base}/#/simulate?calibration=p3-web&version=2`);
      await page.locator('[data-testid=simulate-form]').waitFor();
      // The vehicle is the calibration's own version; another one is warned about.
      const vehicle = page.getByLabel('Vehicle', {exact: true});
      await page.locator('select[name=vehicle] option[value=""]', {hasText: 'p3-camaro-demo v1 (the calibration\'s)'}).waitFor({state: 'attached'});
      check(await vehicle.inputValue() === '', 'the calibration\'s vehicle is preselected');
      check(await page.locator('[data-testid=vehicle-warning] .msg').count() === 0, 'no warning on its own vehicle');
      // A second vehicle (the demo 50 kg heavier), stored over the API, then the page again.
      const heavy = JSON.parse(readFileSync(join(data, 'json/vehicles/p3-camaro-demo.json'), 'utf8'));
      heavy.name = 'p3-heavy';
      heavy.mass_kg += 50;
      const stored = await page.evaluate(async (body) => (await fetch('/api/v1/vehicles/p3-heavy', {method: 'POST',
        headers: {'Content-Type': 'application/json', Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`},
        body: JSON.stringify(body)})).status, heavy);
      check(stored === 201, `a second vehicle stored (${stored})`);
      await page.reload();
      await page.locator('select[name=vehicle] option[value="p3-heavy"]').waitFor({state: 'attached'});
      await vehicle.selectOption('p3-heavy');
      await page.locator('[data-testid=vehicle-warning]', {hasText: 'Vehicle mismatch: the calibration was made for p3-camaro-demo v1; this run uses p3-heavy'}).waitFor();
      await screenshot(page, 'simulate-vehicle-mismatch');
      await vehicle.selectOption('');
      check(await page.locator('[data-testid=vehicle-warning] .msg').count() === 0, 'the warning goes with the mismatch');
      await page.getByLabel('Cycle').selectOption('eec2');
      await page.getByLabel('Initial SOC (%)').fill('35');
      await page.getByRole('button', {name: 'Simulate'}).click();
      const job = await waitJob(page, 600000);
      check(job.status === 'succeeded', `the simulate job succeeded (${job.status})`);
      check((await page.locator('[data-testid=sim-summary] h2').textContent()).endsWith('p3-web v2 on p3-camaro-demo v1'), 'the run title names the vehicle');
      const summary = page.locator('[data-testid=sim-summary] [data-testid=summary-table]');
      await summary.waitFor();
      const rows = await summary.locator('tbody tr.table1 th').allTextContents();
      check(rows[0] === 'Initial SOC %' && rows.includes('Vehicle fuel economy mpgge'), `Table 1 rows (${rows})`);
      await screenshot(page, 'simulate-summary');
      runIds.push(Number((await page.locator('[data-testid=open-run]').getAttribute('href')).split('/').pop()));
    });

    await run('see the run traces (zoomable) and time the render', async () => {
      await page.locator('[data-testid=open-run]').click();
      const charts = page.locator('[data-testid=run-charts][data-points]');
      await charts.waitFor({state: 'attached'});
      const points = Number(await charts.getAttribute('data-points'));
      const signals = Number(await charts.getAttribute('data-signals'));
      check(points >= 3740, `the eec2 run has its 3 740 points (${points})`);
      check(await page.locator('.uplot').count() >= 4, 'speed, gear, SOC and torque charts');
      console.log(`      run ${runIds[0]}: ${points} points × ${signals} signals`);
      // Gear as steps with one tick per gear, engine on/off and mode as bands, full width.
      const gearTicks = (await page.locator('[data-chart=Gear]').getAttribute('data-gear-ticks')).split(',').map(Number);
      check(gearTicks.length >= 5 && gearTicks.every((g, i) => i === 0 || g === gearTicks[i - 1] + 1),
        `one tick per gear (${gearTicks})`);
      const bands = page.locator('[data-chart="Engine and mode"]');
      check(Number(await bands.getAttribute('data-engine-runs')) > 0, 'engine-on bands');
      const modes = (await bands.getAttribute('data-modes')).split(' ');
      check(modes.length >= 3 && modes.includes('engine'), `mode bands (${modes})`);
      const widths = await page.evaluate(() => ({charts: document.querySelector('[data-testid=run-charts]').getBoundingClientRect().width,
        main: document.querySelector('main').clientWidth}));
      check(widths.charts > 0.9 * widths.main, `the charts use the full width (${Math.round(widths.charts)} of ${widths.main} px)`);
      // Every logged signal is selectable: fuel rate (not drawn by default) gets a chart.
      await page.locator('[data-testid=signal-chooser] summary').click();
      const choices = await page.locator('[data-testid=signal-chooser] input[type=checkbox]').count();
      check(choices >= 14, `every logged signal offered (${choices})`);
      check(await page.locator('[data-signals~=fuel_gps]').count() === 0, 'fuel rate not drawn at first');
      await page.locator('#signal-fuel_gps').check();
      await page.locator('[data-signals~=fuel_gps]').waitFor();
      await page.locator('#signal-app_pct').uncheck();
      await page.waitForFunction(() => !document.querySelector('[data-signals~=app_pct]'));
      // The shift-event table, hunting highlighted.
      const shifts = page.locator('[data-testid=shift-events]');
      const shiftCount = Number(await shifts.getAttribute('data-shifts'));
      const hunting = Number(await shifts.getAttribute('data-hunting'));
      check(shiftCount > 10 && (await shifts.locator('tbody tr').count()) === shiftCount, `one row per shift (${shiftCount})`);
      const highlighted = await shifts.locator('tbody tr.hunting').count();
      check(hunting === 0 ? highlighted === 0 : highlighted >= hunting + 1, `hunting rows highlighted (${highlighted} rows, ${hunting} events)`);
      const run = await getJson(page, `/api/v1/runs/${runIds[0]}`);
      // The summary counts gears changed (a two-gear jump counts two).
      const gearsChanged = await shifts.locator('tbody tr').evaluateAll((rows) => rows.reduce((n, r) => n + Math.abs(Number(r.cells[2].textContent) - Number(r.cells[1].textContent)), 0));
      check(run.summary.shifts === undefined || run.summary.shifts === gearsChanged, `the summary's shifts (${run.summary.shifts}) = the table's gear changes (${gearsChanged})`);
      if (typeof run.summary.hunting_events === 'number') check(run.summary.hunting_events === hunting, `hunting events as the summary (${run.summary.hunting_events})`);
      console.log(`      ${shiftCount} shifts, ${hunting} hunting events, gears ${gearTicks.join('')}, modes ${modes.join(' ')}`);
      await screenshot(page, 'run-signals');
      if (hunting > 0) {
        await page.locator('#hunting-only').check();
        check(await shifts.locator('tbody tr').count() === highlighted, 'the filter shows the hunting rows only');
        await shifts.locator('tbody tr.hunting button').first().click();
        await screenshot(page, 'run-hunting');
      }
      perf.run_points = points;
      perf.run_signals = signals;
      await screenshot(page, 'run');
      // The first render above is cold (uPlot's code not yet compiled); two more, warm.
      for (let i = 0; i < 2; i += 1) {
        await page.goto(`${base}/#/runs`);
        await page.locator('[data-testid=runs] tr[data-run]').first().waitFor();
        await page.goto(`${base}/#/runs/${runIds[0]}`);
        await page.locator('[data-testid=run-charts][data-points]').waitFor({state: 'attached'});
      }
      Object.assign(perf, await page.evaluate(() => window.hevcalPerf));
      await page.getByRole('button', {name: 'Zoom in'}).click();
      await page.getByRole('button', {name: 'Zoom in'}).click();
      const range = await page.evaluate(() => {
        const u = document.querySelector('.uplot');
        return u ? u.querySelector('.u-over') !== null : false;
      });
      check(range, 'the charts are interactive');
      await screenshot(page, 'run-zoomed');
    });

    await run('see where the run operated on the engine (efficiency and BSFC) and motor maps', async () => {
      await page.goto(`${base}/#/runs/${runIds[0]}`);
      await page.locator('[data-testid=points-engine]').click();
      await page.waitForURL(new RegExp(`#/maps/engine/[^?]+\\?run=${runIds[0]}$`));
      await page.waitForFunction((id) => {
        const gd = document.getElementById('map-plot');
        return gd && gd.data && gd.data.some((t) => t.name === `run #${id}`);
      }, runIds[0]);
      const engine = await page.evaluate((id) => {
        const gd = document.getElementById('map-plot');
        const points = gd.data.find((t) => t.name === `run #${id}`);
        const contour = gd.data.find((t) => t.type === 'contour');
        const wot = gd.data.find((t) => t.name === 'WOT torque');
        // For every speed, the fill reaches the WOT torque (a drawn cell at or above it).
        const short = contour.x.filter((x, i) => !contour.y.some((y, j) => y >= wot.y[i] * 0.999 && contour.z[j][i] !== null));
        return {meta: points.meta, share: points.customdata.reduce((a, b) => a + b, 0), short, contour: contour.name,
          segments: Number(gd.dataset.segments)};
      }, runIds[0]);
      check(engine.meta.points > 100 && engine.meta.cells > 5, `operating points drawn (${JSON.stringify(engine.meta)})`);
      check(Math.abs(engine.share - 100) < 1e-6, `time shares add up to 100 % (${engine.share})`);
      check(engine.short.length === 0, `the efficiency fill reaches the WOT line at every speed (short at ${engine.short})`);
      await screenshot(page, 'engine-map-points');
      await page.getByLabel('Show', {exact: true}).selectOption('bsfc');
      await page.waitForFunction(() => document.getElementById('map-plot').data.some((t) => t.type === 'contour' && t.name === 'BSFC'));
      const bsfc = await page.evaluate(() => {
        const z = document.getElementById('map-plot').data.find((t) => t.name === 'BSFC').z.flat().filter((v) => v !== null);
        return {min: Math.min(...z), points: document.getElementById('map-plot').data.some((t) => t.name.startsWith('run #'))};
      });
      check(bsfc.min > 200 && bsfc.min < 300 && bsfc.points, `BSFC in g/kWh (best ${bsfc.min.toFixed(0)}) with the points kept`);
      await screenshot(page, 'engine-map-bsfc');
      if (engine.segments > 1) {
        await page.getByLabel('segment', {exact: true}).selectOption({index: 2});
        await page.waitForFunction(() => document.getElementById('map-plot').data.some((t) => / segment 2$/.test(t.name)));
        const part = await page.evaluate(() => document.getElementById('map-plot').data.find((t) => / segment 2$/.test(t.name)).meta);
        check(part.time_s < engine.meta.time_s, `one segment is a part of the run (${part.time_s} of ${engine.meta.time_s} s)`);
      }
      await page.goto(`${base}/#/runs/${runIds[0]}`);
      await page.locator('[data-testid=points-motor]').click();
      await page.waitForFunction((id) => {
        const gd = document.getElementById('map-plot');
        return gd && gd.data && gd.data.some((t) => t.name === `run #${id}`);
      }, runIds[0]);
      const motor = await page.evaluate(() => document.getElementById('map-plot').data.find((t) => t.name.startsWith('run #')).meta);
      check(motor.points > 100, `motor operating points (${JSON.stringify(motor)})`);
      await screenshot(page, 'motor-map-points');
    });

    await run('compare two runs side by side with % differences', async () => {
      await page.goto(`${base}/#/simulate?calibration=p3-web&version=1`);
      await page.locator('[data-testid=simulate-form]').waitFor();
      await page.getByLabel('Cycle').selectOption('eec2');
      await page.getByRole('button', {name: 'Simulate'}).click();
      const job = await waitJob(page, 600000);
      check(job.status === 'succeeded', 'second simulation succeeded');
      await page.goto(`${base}/#/runs`);
      const boxes = page.locator('[data-testid=runs] input[type=checkbox]');
      await boxes.first().waitFor();
      await boxes.nth(0).check();
      await boxes.nth(1).check();
      await page.getByRole('button', {name: 'Compare selected'}).click();
      const table = page.locator('[data-testid=compare] [data-testid=summary-table]');
      await table.waitFor();
      const headers = await table.locator('thead th').allTextContents();
      check(headers.some((t) => / vs .* %$/.test(t)), `a % difference column (${headers})`);
      // Coloured by better/worse per metric, not by sign: less fuel is better, more mpgge is
      // better, a different final SOC is neither.
      const tones = await table.evaluate((el) => Object.fromEntries([...el.querySelectorAll('tbody tr[data-metric]')].map((tr) => {
        const cell = tr.querySelector('td:last-child');
        return [tr.dataset.metric, {d: Number(cell.textContent.replace(/[^0-9.+-]/g, '')), cls: cell.className}];
      })));
      const verdict = (t) => (/better/.test(t.cls) ? 1 : /worse/.test(t.cls) ? -1 : 0);
      for (const [key, direction] of [['fuel_g', -1], ['vehicle_fuel_economy_mpgge', 1], ['engine_efficiency_pct', 1]]) {
        const t = tones[key];
        check(t && (Math.abs(t.d) < 0.005 ? verdict(t) === 0 : verdict(t) === Math.sign(t.d) * direction),
          `${key} ${t && t.d} % coloured ${t && t.cls}`);
      }
      check(verdict(tones.final_soc_pct) === 0 && verdict(tones.initial_soc_pct) === 0, 'SOC differences are not coloured');
      console.log(`      fuel ${tones.fuel_g.d} % (${tones.fuel_g.cls}), mpgge ${tones.vehicle_fuel_economy_mpgge.d} % (${tones.vehicle_fuel_economy_mpgge.cls})`);
      await page.locator('[data-testid=compare] ~ .plots-2 .plotly, .plots-2 .plotly').first().waitFor({state: 'attached'});
      await screenshot(page, 'compare');
    });

    // A test run built from the first simulated run's CSV time series: measured = simulated,
    // so the comparison's fuel difference is about 0 %.
    const csvOfRun = (id) => page.evaluate(async (runId) => (await fetch(`/api/v1/runs/${runId}/timeseries?format=csv`,
      {headers: {Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`}})).text(), id);
    await run('upload a test run (a simulated run\'s CSV) with its channels guessed, see it listed and open it', async () => {
      const csv = await csvOfRun(runIds[0]);
      await page.goto(`${base}/#/testruns`);
      await page.locator('[data-testid=testrun-drop]').waitFor();
      await dropFiles(page, '[data-testid=testrun-drop]', [{name: 'cell3-eec2.csv', text: csv}]);
      const mapped = page.locator('[data-testid=channel-mapping] select[data-signal]');
      await mapped.first().waitFor();
      const guesses = Object.fromEntries(await mapped.evaluateAll((els) => els.map((e) => [e.dataset.signal, e.value])));
      for (const [signal, column] of [['time', 'time_s'], ['speed', 'speed_kph'], ['gear', 'gear'], ['soc', 'soc_pct'],
        ['engine_speed', 'engine_speed_rpm'], ['fuel_rate', 'fuel_gps'], ['battery_current', 'battery_current_a'], ['hc', '']]) {
        check(guesses[signal] === column, `${signal} guessed as '${column}' (${guesses[signal]})`);
      }
      check(await page.getByLabel('Name', {exact: true}).inputValue() === 'cell3-eec2', 'the name comes from the file');
      await page.locator('select[name="meta.vehicle"]').selectOption('p3-camaro-demo');
      await page.locator('select[name="meta.cycle"]').selectOption('eec2');
      await page.locator('select[name="meta.calibration"]').selectOption('p3-web');
      await page.locator('select[name="meta.calibration.version"] option[value="2"]').waitFor({state: 'attached'});
      await page.locator('select[name="meta.calibration.version"]').selectOption('2');
      await page.getByLabel('Test cell').fill('web cell 3');
      await screenshot(page, 'testrun-upload-form');
      await page.getByRole('button', {name: 'Upload test run'}).click();
      await page.locator('.msg-ok', {hasText: 'Stored test run cell3-eec2 version 1'}).waitFor();
      const row = page.locator('[data-testid=testruns] tr[data-name="cell3-eec2"]');
      await row.waitFor();
      const cells = await row.locator('td').allTextContents();
      check(cells.includes('p3-camaro-demo v1') && cells.includes('p3-web v2') && cells.includes('web cell 3'),
        `the list shows vehicle, calibration and test cell (${cells})`);
      await row.locator('a').click();
      await page.locator('h1', {hasText: 'Test run cell3-eec2 v1'}).waitFor();
      const summary = page.locator('[data-testid=measured-summary] [data-testid=summary-table]');
      await summary.waitFor();
      const keys = await summary.locator('tbody tr[data-metric]').evaluateAll((els) => els.map((e) => e.dataset.metric));
      check(keys.includes('initial_soc_pct') && keys.includes('engine_fuel_economy_mpg') && keys.includes('fuel_g'),
        `the measured summary has the Table 1 keys (${keys})`);
      await screenshot(page, 'testrun');
    });

    await run('compare the test run with the simulation: overlay, comparison and a Table-2 fuel difference of about 0 %', async () => {
      await page.getByRole('button', {name: 'Compare with simulation'}).click();
      const job = await waitJob(page, 600000);
      check(job.status === 'succeeded', `the testrun job succeeded (${job.status})`);
      const table2 = page.locator('[data-testid=table2]');
      await table2.waitFor();
      const fuel = await table2.evaluate((el) => {
        const tr = [...el.querySelectorAll('tbody tr[data-metric]')].find((r) => /^fuel_g$|fuel/.test(r.dataset.metric));
        return tr ? {metric: tr.dataset.metric, text: tr.querySelector('td:last-child').textContent, cls: tr.querySelector('td:last-child').className} : null;
      });
      check(fuel, 'a fuel row in the Table-2 view');
      const d = Number(fuel.text.replace(/[^0-9.+-]/g, ''));
      check(Number.isFinite(d) && Math.abs(d) < 0.5, `${fuel.metric} measured vs simulated about 0 % (${fuel.text})`);
      const whole = await page.locator('[data-testid=comparison] tr[data-figure=fuel_diff_pct] td').first().textContent();
      check(Math.abs(Number(whole)) < 0.5, `comparison fuel_diff_pct about 0 (${whole})`);
      await page.waitForFunction(() => {
        const gd = document.getElementById('overlay-plot');
        return gd && gd.data && gd.data.length >= 4;
      }, null, {timeout: 600000});
      const traces = await page.evaluate(() => document.getElementById('overlay-plot').data.map((t) => t.name));
      check(traces.includes('measured vehicle speed') && traces.includes('simulated vehicle speed')
        && traces.includes('measured soc') && traces.includes('simulated soc'), `measured and simulated traces overlaid (${traces})`);
      console.log(`      ${fuel.metric} ${fuel.text} %; overlaid: ${traces.join(', ')}`);
      await screenshot(page, 'testrun-comparison');
    });

    await run('a bad test-run upload shows the error at the field, nothing stored', async () => {
      allowedConsole = [/status of 400/];
      const csv = (await csvOfRun(runIds[0])).split('\n');
      await page.goto(`${base}/#/testruns`);
      await page.locator('[data-testid=testrun-drop]').waitFor();
      // Speed marked as not logged: the server refuses the mapping at /meta/channels/speed.
      await dropFiles(page, '[data-testid=testrun-drop]', [{name: 'bad-run.csv', text: csv.join('\n')}]);
      await page.locator('select[data-signal=speed]').selectOption('-');
      await page.getByRole('button', {name: 'Upload test run'}).click();
      const speedRow = page.locator('[data-testid=channel-mapping] tr[data-field="/meta/channels/speed"]');
      await speedRow.locator('.field-error:not([hidden])').waitFor();
      check(await page.locator('.has-error').count() === 1, 'only the speed mapping is marked');
      await screenshot(page, 'testrun-bad-mapping');
      // A speed of 9999 km/h in one row: the server names the file's line, at the file.
      const header = csv[0].split(',');
      const cells = csv[5].split(',');
      cells[header.indexOf('speed_kph')] = '9999';
      csv[5] = cells.join(',');
      await dropFiles(page, '[data-testid=testrun-drop]', [{name: 'bad-run.csv', text: csv.join('\n')}]);
      await page.locator('select[data-signal=speed]').waitFor();
      check(await page.locator('select[data-signal=speed]').inputValue() === 'speed_kph', 'speed guessed again');
      await page.getByRole('button', {name: 'Upload test run'}).click();
      const fileError = page.locator('[data-testid=testrun-drop] .field-error:not([hidden])');
      await fileError.waitFor();
      const text = await fileError.textContent();
      check(/line 6/.test(text) && /speed/.test(text) && /\(\/file\)/.test(text), `the error names the line and the channel at /file (${text})`);
      await page.reload();
      await page.locator('[data-testid=testruns] tr[data-name="cell3-eec2"]').waitFor();
      check(await page.locator('[data-testid=testruns] tr[data-name="bad-run"]').count() === 0, 'nothing stored');
      await screenshot(page, 'testrun-bad-file');
    });

    await run('compare two test runs Table-2 style: % differences coloured better/worse', async () => {
      // The second eec2 run (calibration v1) as a second test run, uploaded over the API.
      const other = await page.evaluate(async (first) => {
        const auth = {Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`};
        const runs = (await (await fetch('/api/v1/runs?limit=100', {headers: auth})).json()).runs;
        const run = runs.find((r) => r.id !== first && r.calibration && r.calibration.version === 1);
        const csv = await (await fetch(`/api/v1/runs/${run.id}/timeseries?format=csv`, {headers: auth})).text();
        const body = new FormData();
        body.append('file', new Blob([csv], {type: 'text/csv'}), 'cell3-stock.csv');
        body.append('meta', JSON.stringify({vehicle: 'p3-camaro-demo', cycle: 'eec2', calibration: {name: 'p3-web', version: 1}}));
        const response = await fetch('/api/v1/testruns/cell3-stock', {method: 'POST', headers: auth, body});
        const firstRun = await (await fetch(`/api/v1/runs/${first}`, {headers: auth})).json();
        return {status: response.status, fuel: [firstRun.summary.fuel_g, run.summary.fuel_g]};
      }, runIds[0]);
      check(other.status === 201, `second test run stored (${other.status})`);
      await page.reload();  // the list is the page already shown
      for (const name of ['cell3-eec2', 'cell3-stock']) {
        await page.locator(`[data-testid=testruns] tr[data-name="${name}"] input[type=checkbox]`).check();
      }
      await page.getByRole('button', {name: 'Compare selected'}).click();
      const table = page.locator('[data-testid=testrun-compare-table] [data-testid=summary-table]');
      await table.waitFor();
      const headers = await table.locator('thead th').allTextContents();
      check(headers.includes('cell3-stock v1 vs cell3-eec2 v1 %'), `a % difference column (${headers})`);
      const fuel = await table.locator('tr[data-metric=fuel_g] td:last-child').evaluate((el) => ({text: el.textContent, cls: el.className}));
      const d = Number(fuel.text.replace(/[^0-9.+-]/g, ''));
      const expected = ((other.fuel[1] - other.fuel[0]) / other.fuel[0]) * 100;
      check(Math.abs(d - expected) < 0.2, `measured fuel difference ${d} % is the simulated runs' ${expected.toFixed(2)} %`);
      check(Math.abs(d) < 0.005 || /better|worse/.test(fuel.cls) === true && (/better/.test(fuel.cls) === d < 0),
        `less fuel is better (${d} %, ${fuel.cls})`);
      await screenshot(page, 'testrun-compare');
    });

    await run('upload an MDF4 test run: the mapping stays empty and the server guesses the channels', async () => {
      const response = await page.request.get(`${base}/api/v1/runs/${runIds[0]}/timeseries?format=mf4`,
        {headers: {Authorization: `Bearer ${server.tokens.releaser}`}});
      check(response.ok(), `MDF4 time series (${response.status()})`);
      await page.goto(`${base}/#/maps`);
      await page.goto(`${base}/#/testruns`);
      await page.locator('[data-testid=testrun-file]').setInputFiles({name: 'cell3-eec2-mdf.mf4', mimeType: 'application/octet-stream',
        buffer: await response.body()});
      const speed = page.locator('[data-testid=channel-mapping] input[data-signal=speed]');
      await speed.waitFor();
      check(await speed.inputValue() === '', 'no mapping for an MDF4 file');
      await page.locator('select[name="meta.cycle"]').selectOption('eec2');
      await page.getByRole('button', {name: 'Upload test run'}).click();
      await page.locator('.msg-ok', {hasText: 'Stored test run cell3-eec2-mdf version 1'}).waitFor();
      await page.locator('[data-testid=open-testrun]').click();
      const row = page.locator('tr[data-signal=speed] td');
      await row.first().waitFor();
      const cells = await row.allTextContents();
      check(cells[1] === 'speed_kph' && cells[3] === 'guessed', `speed guessed from the MDF4 channels (${cells})`);
      await screenshot(page, 'testrun-mdf4');
    });

    await run('a run on another vehicle is marked in the runs list and on its page', async () => {
      const runId = await page.evaluate(async () => {
        const headers = {'Content-Type': 'application/json', Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`};
        const submitted = await (await fetch('/api/v1/jobs', {method: 'POST', headers, body: JSON.stringify({type: 'simulate',
          calibration: {name: 'p3-web', version: 1}, vehicle: 'p3-heavy', allow_other_vehicle: true, cycle: 'udds'})})).json();
        for (;;) {
          const job = await (await fetch(`/api/v1/jobs/${submitted.id}`, {headers})).json();
          if (job.status === 'succeeded') return job.result.run_id;
          if (['failed', 'cancelled'].includes(job.status)) return `job ${job.status}: ${JSON.stringify(job.error)}`;
          await new Promise((r) => setTimeout(r, 100));
        }
      });
      check(Number.isInteger(runId), `the run on p3-heavy (${runId})`);
      await page.goto(`${base}/#/runs`);
      const cell = page.locator(`[data-testid=runs] tr[data-run="${runId}"] td[data-mismatch]`);
      await cell.waitFor();
      check((await cell.textContent()).startsWith('p3-heavy v1 ⚠'), 'the vehicle cell is marked');
      check(await page.locator('[data-testid=runs] td[data-mismatch]').count() === 1, 'only that run is marked');
      await page.goto(`${base}/#/runs/${runId}`);
      await page.locator('text=Vehicle mismatch: calibration \'p3-web\' v1 was made for p3-camaro-demo v1; run on p3-heavy v1.').waitFor();
    });

    await run('jobs list with status and progress; cancel a job', async () => {
      // A sweep of 6 000 runs (about 10 s; 303 runs took under half a second, a race with the
      // clicks below) is long enough to be cancelled; the page has no sweep form,
      // so it is submitted with the signed-in token, then cancelled on the Jobs page.
      await page.goto(`${base}/#/jobs`);
      await page.locator('[data-testid=jobs] tr[data-job]').first().waitFor();
      const sweep = await page.evaluate(async () => {
        const response = await fetch('/api/v1/jobs', {method: 'POST', headers: {'Content-Type': 'application/json',
          Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`}, body: JSON.stringify({type: 'sweep',
          vehicle: {name: 'p3-camaro-demo'}, calibrations: [{name: 'p3-web', version: 1}], cycles: ['eec2', 'eec', 'udds'],
          initial_soc_pct: Array.from({length: 2000}, (_, i) => 30 + i * 0.005), reference: 0})});
        return {status: response.status, body: await response.json()};
      });
      check(sweep.status === 202, `sweep accepted (${sweep.status} ${JSON.stringify(sweep.body)})`);
      await page.getByRole('button', {name: 'Refresh'}).click();
      const cancel = page.locator(`[data-testid=jobs] button[data-cancel="${sweep.body.id}"]`);
      await cancel.waitFor();
      await screenshot(page, 'jobs-running');
      await cancel.click();
      await page.locator(`[data-testid=jobs] tr[data-job="${sweep.body.id}"][data-status=cancelled]`).waitFor({timeout: 15000});
      check(await page.locator('[data-testid=jobs] tr[data-status=succeeded]').count() >= 4, 'the earlier jobs are listed as succeeded');
      await page.locator('[data-testid=jobs] a', {hasText: 'p3-web v1'}).first().waitFor();
      await screenshot(page, 'jobs');
    });

    await run('studies: compare strategies against the DP and calibrate an adaptive ECMS from the page', async () => {
      await page.goto(`${base}/#/jobs`);
      await page.locator('[data-testid=new-study]').click();
      await page.waitForURL(/#\/studies$/);
      const form = page.locator('[data-testid=compare-form]');
      await form.waitFor();
      // One schedule, one cycle: three rows (cost, ECMS, adaptive ECMS) against the DP.
      for (const label of ['Eq 12, 3-D (SOC-dependent)', 'DP-derived 2-D', 'eec2 (two passes)', 'hwfet', 'us06']) {
        await form.getByLabel(label, {exact: true}).uncheck();
      }
      allowedConsole = [/status of 400/];
      await form.locator('input[name=initial_soc_pct]').fill('95');
      await form.getByRole('button', {name: 'Start compare'}).click();
      await form.locator('.field.has-error .field-error', {hasText: '/initial_soc_pct/0'}).waitFor();
      await screenshot(page, 'study-refused');
      allowedConsole = [];
      await form.locator('input[name=initial_soc_pct]').fill('35');
      await form.locator('input[name=dp_min_engine_on_s]').fill('5');
      await form.getByRole('button', {name: 'Start compare'}).click();
      const compared = await waitJob(page, 120000);
      check(compared.status === 'succeeded', `the compare job succeeded (${compared.status})`);
      const compareId = await page.locator('[data-testid=job-panel]').last().getAttribute('data-job');
      const heldTo = (await getJson(page, `/api/v1/jobs/${compareId}`)).result.table.dp_min_engine_on_s;
      check(heldTo === 5, `the rows' optimum keeps the form's 5-s engine-on line (${heldTo})`);
      await page.locator('[data-testid=study-result] .msg', {hasText: 'at least 5.0 s'}).first().waitFor();
      const gaps = page.locator('[data-testid=gap-per-cycle] tbody tr');
      await gaps.first().waitFor();
      check(await gaps.count() === 3, `one row per strategy (${await gaps.count()})`);
      const gap = async (entry) => Number((await page.locator(`[data-testid=gap-per-cycle] tr[data-entry="${entry}"] td`).first().textContent()).replace(/[^\d.-]/g, ''));
      const cost = await gap('cost_function · eq12-2d');
      const aecms = await gap('adaptive_ecms · eq12-2d');
      check(cost > aecms && aecms >= 0, `the paper's controller is further from the DP than the adaptive ECMS on udds (${cost} vs ${aecms} %)`);
      await screenshot(page, 'study-compare');

      await page.getByRole('link', {name: 'Calibrate a strategy'}).click();
      const cal = page.locator('[data-testid=calibrate-form]');
      await cal.waitFor();
      for (const label of ['Eq 12, 3-D (SOC-dependent)', 'DP-derived 2-D', 'eec2 (two passes)', 'hwfet', 'us06']) {
        await cal.getByLabel(label, {exact: true}).uncheck();
      }
      await cal.locator('input[name=initial_soc_pct]').fill('35');
      await cal.locator('input[name=max_evaluations]').fill('12');
      await cal.locator('input[name=min_engine_off_s]').fill('1.5');
      await cal.locator('input[name=seed]').fill('2');
      await cal.locator('input[name=restarts]').fill('1');
      await cal.locator('input[name=target]').fill('p3-web-aecms');
      await cal.getByRole('button', {name: 'Start calibrate'}).click();
      const calibrated = await waitJob(page, 180000);
      check(calibrated.status === 'succeeded', `the calibrate job succeeded (${calibrated.status})`);
      await page.locator('[data-testid=study-result] [data-testid=gap-per-cycle]').waitFor();
      await screenshot(page, 'study-calibrate');
      await page.locator('[data-testid=open-calibration]').click();
      await page.waitForURL(/#\/calibrations\/p3-web-aecms\/1$/);
      const stored = await getJson(page, '/api/v1/calibrations/p3-web-aecms/versions/1');
      const offDwell = stored.calibration.torque_split.adaptive_ecms.min_engine_off_s;
      check(offDwell === 1.5, `the form's engine-off dwell is the calibration's (${offDwell})`);
      check(stored.calibration.source.seed === 2, `the form's seed is the calibration's (${stored.calibration.source.seed})`);
      const evaluations = stored.calibration.source.evaluations;
      check(evaluations <= 12, `the form's one restart of 12 evaluations (${evaluations} evaluated)`);
      // The adaptive ECMS's parameters are explained like the cost function's.
      await page.locator('summary', {hasText: 'Every parameter'}).click();
      const kp = await page.locator('[data-testid=params] tr[data-param="torque_split.adaptive_ecms.kp_per_pct"] td').allTextContents();
      check(kp[1] === '1/% SOC' && kp[3].includes('K_p'), `K_p explained (${kp})`);
      const unexplained = await page.locator('[data-testid=params] tr[data-param^="generation."], [data-testid=params] tr[data-param^="torque_split."], [data-testid=params] tr[data-param^="shift_logic."]')
        .evaluateAll((rows) => rows.filter((r) => !r.cells[3].textContent).map((r) => r.dataset.param));
      check(unexplained.length === 0, `every parameter of the calibrated version explained (missing: ${unexplained})`);
      await screenshot(page, 'study-calibrated-version');

      // Where the calibrated version's gap comes from: the dp study split into the schedule's
      // share and the torque split's, drawn as one bar.
      await page.goto(`${base}/#/studies`);
      await page.getByRole('link', {name: 'DP optimum'}).click();
      const dpForm = page.locator('[data-testid=dp-form]');
      await dpForm.waitFor();
      await dpForm.locator('select[name=calibration]').selectOption('p3-web-aecms');
      await dpForm.locator('select[name=cycle]').selectOption('hwfet');
      await dpForm.locator('input[name="params.soc_step_pct"]').fill('0.5');
      await dpForm.locator('input[name="params.min_engine_on_s"]').fill('5');
      await dpForm.getByLabel('Split it into the schedule\'s share and the torque split\'s').check();
      await dpForm.getByRole('button', {name: 'Start dp'}).click();
      const split = await waitJob(page, 120000);
      check(split.status === 'succeeded', `the dp job succeeded (${split.status})`);
      const jobId = await page.locator('[data-testid=job-panel]').last().getAttribute('data-job');
      const splitJob = await getJson(page, `/api/v1/jobs/${jobId}`);
      const d = splitJob.result.calibration.decomposition;
      check(d && d.valid === true, `the job split the gap (${JSON.stringify(d)})`);
      const held = splitJob.result.summary;
      check(held.dp.min_engine_on_s === 5 && held.short_engine_on_events === 0,
        `the optimum kept the form's 5-s engine-on line (${held.dp.min_engine_on_s} s, ${held.short_engine_on_events} short events)`);
      await page.locator('[data-testid=study-result] h2', {hasText: 'engine-on events ≥ 5.0 s'}).waitFor();
      const bar = page.locator('[data-testid=study-result] [data-testid=gap-decomposition]');
      await bar.waitFor();
      const widths = await bar.locator('[data-share]').evaluateAll((els) => els.map((e) => parseFloat(e.style.width)));
      check(widths.length === 2 && Math.abs(widths[0] + widths[1] - 100) < 0.01, `two shares filling the bar (${widths})`);
      const expected = (100 * Math.max(0, d.schedule_share_pct)) / (Math.max(0, d.schedule_share_pct) + Math.max(0, d.torque_split_share_pct));
      check(Math.abs(widths[0] - expected) < 0.01, `the schedule's width is its share of the gap (${widths[0]} vs ${expected})`);
      check((await bar.textContent()).includes(`= schedule ${d.schedule_share_pct.toFixed(2)} %`), 'the shares in words');
      await screenshot(page, 'study-dp-gap-decomposition');
    });

    // opmaps (issue 17): which map is which. saturn-1p9l v1 came from the grid CSVs dropped
    // above; the demo vehicle's inline engine (the contract JSON, fuel rounded to 6 decimals)
    // became v2, the version the vehicles use.
    await run('the maps list says where each map came from and which vehicles use it', async () => {
      await page.goto(`${base}/#/maps`);
      const row = page.locator('[data-testid=maps-engine] tr[data-name="saturn-1p9l"]');
      await row.waitFor();
      await page.waitForFunction(() => !document.querySelector('[data-testid=maps-engine] tr[data-name="saturn-1p9l"]').textContent.includes('…'));
      const cells = await row.locator('td').allTextContents();
      check(cells[1] === '2', `saturn-1p9l latest version 2 (${cells})`);
      check(cells[3] === "inline in vehicle 'p3-camaro-demo'", `the latest version's source (${cells[3]})`);
      check(/^p3-camaro-demo v1 \(map v2\)/.test(cells[4]) && !cells[4].includes('(map v1)'), `used by (${cells[4]})`);
      const motor = await page.locator('[data-testid=maps-motor] tr[data-name="uqm-pm100"] td').allTextContents();
      check(/^JSON upload by releaser$/.test(motor[3]) && motor[4].startsWith('p3-camaro-demo v1 (map v1)'), `motor provenance (${motor})`);
      await screenshot(page, 'maps-provenance');
      await page.goto(`${base}/#/maps/engine/saturn-1p9l/1`);
      const v1 = await page.locator('[data-testid=map-provenance]').textContent();
      check(v1 === 'Source: grid CSV upload by releaser (fuel_gps: fuel_rate_g_per_s.csv, max_torque_nm: max_torque.csv). '
        + 'Used by: no vehicle.', `v1's provenance (${v1})`);
      const options = await page.locator('#map-version option').allTextContents();
      check(options.some((o) => o.startsWith('v2') && o.includes('used by p3-camaro-demo v1')), `the version list (${options})`);
      await screenshot(page, 'map-provenance');
    });

    // opmaps (issue 17): a calibration upload in the page. p3-web v1 exported as JSON, broken
    // in three places: every error at its field, nothing stored; then uploaded as p3-upload,
    // which opens the new version.
    await run('upload a calibration JSON on the calibrations list: errors at their fields, then the new version opens', async () => {
      allowedConsole = [/status of 400/];
      const exported = await page.evaluate(async () => {
        const response = await fetch('/api/v1/calibrations/p3-web/versions/1/export?format=json',
          {headers: {Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`}});
        return response.json();
      });
      const dir = mkdtempSync(join(tmpdir(), 'hevcal-cal-'));
      const broken = structuredClone(exported);
      broken.name = 'other';
      broken.shift_logic = {...broken.shift_logic, min_time_in_gear_s: -1, upshift_torque_reserve: 99};
      writeFileSync(join(dir, 'broken.json'), JSON.stringify(broken));
      await page.goto(`${base}/#/calibrations`);
      await page.locator('[data-testid=calibration-upload]').waitFor();
      await page.locator('[data-testid=calibration-upload-file]').setInputFiles(join(dir, 'broken.json'));
      await page.locator('[data-testid=calibration-sections] .file-row[data-field="/shift_logic"]').waitFor();
      check(await page.getByLabel('Name', {exact: true}).inputValue() === 'other', 'the name comes from the file');
      await page.getByLabel('Name', {exact: true}).fill('p3-upload');
      await page.getByLabel('Note').fill('from the page');
      await page.getByRole('button', {name: 'Upload calibration'}).click();
      const logic = page.locator('[data-testid=calibration-sections] .file-row[data-field="/shift_logic"]');
      await logic.locator('.field-error').filter({hasText: '/shift_logic/min_time_in_gear_s'}).waitFor();
      const logicText = await logic.locator('.field-error').textContent();
      check(logicText.includes('/shift_logic/upshift_torque_reserve'), `both shift-logic errors at the row (${logicText})`);
      const nameError = await page.getByLabel('Name', {exact: true}).evaluate((el) => el.closest('.field').querySelector('.field-error').textContent);
      check(/the document names 'other'; must equal the name in the URL \('p3-upload'\)/.test(nameError), `the name error at the name (${nameError})`);
      check(await page.locator('[data-testid=calibration-upload] .has-error').count() === 2, 'two fields marked (name, shift_logic)');
      await screenshot(page, 'calibration-upload-errors');
      const names = (await getJson(page, '/api/v1/calibrations')).calibrations.map((c) => c.name);
      check(!names.includes('p3-upload'), `nothing stored (${names})`);
      const good = structuredClone(exported);
      good.name = 'p3-upload';
      good.shift_logic = {...good.shift_logic, min_time_in_gear_s: 3};
      writeFileSync(join(dir, 'p3-upload.json'), JSON.stringify(good));
      await dropFiles(page, '[data-testid=calibration-drop]', [fileOf(join(dir, 'p3-upload.json'))]);
      await page.locator('[data-testid=calibration-upload] .chosen', {hasText: 'p3-upload.json'}).waitFor();
      check(await page.locator('[data-testid=calibration-upload] .has-error').count() === 0, 'a new file clears the errors');
      await page.getByRole('button', {name: 'Upload calibration'}).click();
      await page.waitForURL(/#\/calibrations\/p3-upload\/1$/);
      await page.locator('h1', {hasText: 'Calibration p3-upload v1'}).waitFor();
      await screenshot(page, 'calibration-uploaded');
      rmSync(dir, {recursive: true, force: true});
    });

    // opmaps (issue 17): the calibrations overview's latest validation and gap to DP. Here
    // p3-web was validated (the default checklist, 6 cases); p3-upload never was. The gap
    // needs a deployment that sets gap_to_dp: a second server with a one-case checklist.
    await run('the calibrations list shows each version\'s latest validation and the gap to the DP optimum', async () => {
      await page.goto(`${base}/#/calibrations`);
      const web = page.locator('[data-testid=calibrations] tr[data-name="p3-web"]');
      await web.waitFor();
      const listed = (await getJson(page, '/api/v1/calibrations')).calibrations;
      const p3web = listed.find((c) => c.name === 'p3-web');
      const cell = web.locator('td[data-validation]');
      if (p3web.validation) {
        const text = await cell.textContent();
        const want = p3web.validation.passed ? 'passed (6 cases)' : `failed (${p3web.validation.failed_cases} of 6 cases)`;
        check(text.startsWith(want), `p3-web's validation (${text}; API ${JSON.stringify(p3web.validation)})`);
      } else {
        check(await cell.getAttribute('data-validation') === 'none', 'p3-web v2 never validated');
      }
      check(await page.locator('[data-testid=calibrations] tr[data-name="p3-upload"] td[data-validation]').textContent() === 'never validated',
        'p3-upload never validated');
      check(await web.locator('td[data-gap]').textContent() === '—', 'no gap without gap_to_dp');

      const dir = mkdtempSync(join(tmpdir(), 'hevcal-gap-'));
      writeFileSync(join(dir, 'config.json'), JSON.stringify({validation: {checklist: [{cycle: 'udds'}], gap_to_dp: true,
        charge_sustaining_pct: 100}}));
      const gapServer = await startServer({binary: opt.binary, web: opt.web, extraArgs: ['--config', join(dir, 'config.json')]});
      const tab = await context.newPage();
      try {
        const api = async (method, path, body, type = 'application/json') => {
          const response = await fetch(`${gapServer.base}${path}`, {method, body,
            headers: {Authorization: `Bearer ${gapServer.tokens.engineer}`, ...(body ? {'Content-Type': type} : {})}});
          return {status: response.status, body: await response.json()};
        };
        const waitFor = async (id) => {
          for (let i = 0; i < 600; i += 1) {
            const job = (await api('GET', `/api/v1/jobs/${id}`)).body;
            if (!['queued', 'running'].includes(job.status)) return job;
            await new Promise((r) => setTimeout(r, 100));
          }
          throw new Error(`job ${id} did not end`);
        };
        check((await api('POST', '/api/v1/vehicles/p3-camaro-demo', readFileSync(join(data, 'json/vehicles/p3-camaro-demo.json')))).status === 201, 'vehicle');
        check((await api('POST', '/api/v1/cycles/udds', readFileSync(join(data, 'cycles/udds.csv')), 'text/csv')).status === 201, 'udds');
        const generate = await api('POST', '/api/v1/jobs', JSON.stringify({type: 'generate', vehicle: 'p3-camaro-demo', calibration: 'gapcal'}));
        check((await waitFor(generate.body.id)).status === 'succeeded', 'generated gapcal');
        const validate = await api('POST', '/api/v1/jobs', JSON.stringify({type: 'validate', calibration: 'gapcal', timeseries: false}));
        const job = await waitFor(validate.body.id);
        check(job.status === 'succeeded', `validated (${JSON.stringify(job.error)})`);
        const gap = job.result.cases[0].gap_to_dp_pct;
        check(gap > 0, `a gap to DP (${gap})`);
        await tab.goto(`${gapServer.base}/`);
        await tab.getByLabel('API token').fill(gapServer.tokens.engineer);
        await tab.keyboard.press('Enter');
        await tab.locator('[data-testid=role]').filter({hasText: 'engineer'}).waitFor();
        await tab.goto(`${gapServer.base}/#/calibrations`);
        const row = tab.locator('[data-testid=calibrations] tr[data-name="gapcal"]');
        await row.waitFor();
        const validation = await row.locator('td[data-validation]').textContent();
        check(validation.startsWith(job.result.passed ? 'passed (1 case)' : 'failed (1 of 1 case)'), `gapcal's validation (${validation})`);
        check(await row.locator('td[data-gap]').getAttribute('data-gap') === String(gap), 'the gap cell holds the API\'s gap');
        const gapText = await row.locator('td[data-gap]').textContent();
        check(gapText === `udds from 35 %: ${gap.toFixed(1)} %`, `the gap in words (${gapText})`);
        await row.locator('td[data-validation] a').click();
        await tab.waitForURL(/#\/calibrations\/gapcal\/1$/);
        await tab.locator('[data-testid=checklist] tbody tr').first().waitFor();
        await screenshot(tab, 'calibrations-gap-to-dp');
      } finally {
        await tab.close();
        await gapServer.stop();
        rmSync(dir, {recursive: true, force: true});
      }
    });

    // opmaps (issue 17): the DP optimum's operating points on the maps, selectable beside
    // the runs, as a run's are (whole cycle and one segment, efficiency and BSFC, motor).
    await run('see where the DP optimum operates on the engine and motor maps, beside the runs', async () => {
      const dp = await page.evaluate(async () => {
        const headers = {'Content-Type': 'application/json', Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`};
        const submitted = await (await fetch('/api/v1/jobs', {method: 'POST', headers, body: JSON.stringify({type: 'dp',
          vehicle: 'p3-camaro-demo', cycle: 'eec2', initial_soc_pct: 35, params: {soc_step_pct: 0.2, soc_window_pct: 6}})})).json();
        for (let i = 0; i < 1200; i += 1) {
          const job = await (await fetch(`/api/v1/jobs/${submitted.id}`, {headers})).json();
          if (!['queued', 'running'].includes(job.status)) return job;
          await new Promise((r) => setTimeout(r, 100));
        }
        return submitted;
      });
      check(dp.status === 'succeeded', `the dp job succeeded (${dp.status} ${JSON.stringify(dp.error)})`);
      const label = `DP optimum, eec2 from 35 % (job ${dp.id})`;
      await page.goto(`${base}/#/maps/engine/saturn-1p9l`);
      await page.locator('#points-run').waitFor();
      const groups = await page.locator('#points-run optgroup').evaluateAll((gs) => gs.map((g) => `${g.label}:${g.children.length}`));
      check(/^DP optimum:[1-9]/.test(groups[0]) && /^Runs:[1-9]/.test(groups[1]), `the optimum listed beside the runs (${groups})`);
      await page.locator('#points-run').selectOption(`dp:${dp.id}`);
      const traceOf = (name) => page.evaluate((n) => {
        const gd = document.getElementById('map-plot');
        const t = gd && gd.data && gd.data.find((x) => x.name === n);
        return t ? {meta: t.meta, share: t.customdata.reduce((a, b) => a + b, 0), segments: Number(gd.dataset.segments)} : null;
      }, name);
      await page.waitForFunction((n) => document.getElementById('map-plot').data.some((t) => t.name === n), label);
      const engine = await traceOf(label);
      check(engine.meta.points > 100 && engine.meta.cells > 5, `the optimum's engine points (${JSON.stringify(engine.meta)})`);
      check(Math.abs(engine.share - 100) < 1e-6, `time shares add up to 100 % (${engine.share})`);
      check(engine.segments > 1, `the optimum's segments (${engine.segments})`);
      const note = await page.locator('[data-testid=points-note]').textContent();
      check(note.startsWith(`${label} (the optimum of p3-camaro-demo)`), `the note names the optimum (${note})`);
      await screenshot(page, 'engine-map-dp-points');
      await page.getByLabel('segment', {exact: true}).selectOption({index: 1});
      await page.waitForFunction((n) => document.getElementById('map-plot').data.some((t) => t.name === `${n}, segment 1`), label);
      const part = await traceOf(`${label}, segment 1`);
      check(part.meta.time_s < engine.meta.time_s, `one segment of the optimum (${part.meta.time_s} of ${engine.meta.time_s} s)`);
      await page.getByLabel('Show', {exact: true}).selectOption('bsfc');
      await page.waitForFunction(() => document.getElementById('map-plot').data.some((t) => t.type === 'contour' && t.name === 'BSFC'));
      check(Boolean(await traceOf(`${label}, segment 1`)), 'the BSFC view keeps the optimum\'s points');
      // Switching to a run and back: the run's points replace the optimum's.
      const runValue = await page.locator('#points-run optgroup[label=Runs] option').first().getAttribute('value');
      await page.locator('#points-run').selectOption(runValue);
      await page.waitForFunction((id) => document.getElementById('map-plot').data.some((t) => t.name === `run #${id}`), runValue);
      check(!(await traceOf(label)), 'the optimum\'s points are gone with a run chosen');
      await page.goto(`${base}/#/maps/motor/uqm-pm100?dp=${dp.id}`);
      await page.waitForFunction((n) => {
        const gd = document.getElementById('map-plot');
        return gd && gd.data && gd.data.some((t) => t.name === n);
      }, label);
      const motor = await traceOf(label);
      check(motor.meta.points > 100 && Math.abs(motor.share - 100) < 1e-6, `the optimum's motor points (${JSON.stringify(motor.meta)})`);
      await screenshot(page, 'motor-map-dp-points');
      // The same as server-side SVG, for reports.
      const svg = await page.evaluate(async (id) => {
        const response = await fetch(`/api/v1/jobs/${id}/plots/operating-points.svg?view=bsfc`,
          {headers: {Authorization: `Bearer ${sessionStorage.getItem('hevcal.token')}`}});
        const text = await response.text();
        return {status: response.status, share: [...text.matchAll(/data-share-pct="([^"]+)"/g)].reduce((a, m) => a + Number(m[1]), 0)};
      }, dp.id);
      check(svg.status === 200 && Math.abs(svg.share - 100) < 0.05, `the optimum's SVG (${JSON.stringify(svg)})`);
    });
  }

  await run('a viewer signs in, sees the role and no upload or release controls', async () => {
    await page.goto(`${base}/#/maps`);
    await page.getByRole('button', {name: 'Sign out'}).click();
    await page.waitForURL(/#\/signin$/);
    check(await page.evaluate(() => sessionStorage.getItem('hevcal.token')) === null, 'signing out forgets the token');
    await page.getByLabel('API token').fill(server.tokens.viewer);
    await page.getByRole('button', {name: 'Sign in'}).click();
    await page.locator('[data-testid=role]').filter({hasText: 'viewer'}).waitFor();
    await page.locator('[data-testid=maps-engine] tr[data-name="saturn-1p9l"]').waitFor();
    check(await page.getByRole('button', {name: 'Upload map'}).count() === 0, 'no upload form for a viewer');
    await page.goto(`${base}/#/testruns`);
    await page.locator('[data-testid=testruns] tr[data-name="cell3-eec2"]').waitFor();
    check(await page.getByRole('button', {name: 'Upload test run'}).count() === 0, 'no test-run upload for a viewer');
    await page.goto(`${base}/#/testruns/cell3-eec2`);
    await page.locator('[data-testid=measured-summary] [data-testid=summary-table]').waitFor();
    check(await page.getByRole('button', {name: 'Compare with simulation'}).count() === 0, 'no comparison job for a viewer');
    await page.goto(`${base}/#/calibrations`);
    const listed = page.locator('[data-testid=calibrations] tr[data-name="p3-web"]');
    await listed.waitFor();
    const cells = await listed.locator('td').allTextContents();
    check(cells.includes('p3-camaro-demo v1') && cells.includes('3-D (SOC)') && cells.includes('released'),
      `the list shows vehicle, 3-D and state (${cells})`);
    check(await page.getByRole('button', {name: 'Upload calibration'}).count() === 0, 'no calibration upload for a viewer');
    {
      await page.goto(`${base}/#/calibrations/p3-web/1`);
      await page.locator('#shift-lines .scatterlayer .trace').first().waitFor({state: 'attached'});
      check(await page.getByRole('button', {name: /^Release v/}).count() === 0, 'no release button for a viewer');
      await page.locator('text=Releasing needs a releaser token').waitFor();
    }
    await screenshot(page, 'viewer');
  });

  await run('fits 1024×768, 1280×800 and a 1366×768 laptop screen: one header row, nothing clipped, no sideways scrolling', async () => {
    for (const viewport of [{width: 1024, height: 768}, {width: 1280, height: 800}, {width: 1366, height: 768}]) {
      await page.setViewportSize(viewport);
      for (const hash of ['#/maps', '#/runs/1', '#/calibrations/p3-web/2', '#/testruns/cell3-eec2']) {
        await page.goto(`${base}/${hash}`);
        await page.waitForLoadState('networkidle');
        await page.waitForTimeout(300);
        const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
        check(overflow <= 0, `no horizontal overflow at ${viewport.width}×${viewport.height} on ${hash} (${overflow} px)`);
        // Timings are for the test and the console (window.hevcalPerf), not for users.
        const timing = (await page.locator('#view').innerText()).match(/[^\n]*\d\s*ms\b[^\n]*/);
        check(!timing, `no timing readout on ${hash} (${timing && timing[0]})`);
      }
      // Every menu entry, the role and the sign-out button lie inside the header and the
      // window, on one row.
      const header = await page.evaluate(() => {
        const box = document.querySelector('header.top').getBoundingClientRect();
        const items = [...document.querySelectorAll('header.top .brand, #nav li:not([hidden]) a, #user-role, #sign-out')];
        const boxes = items.map((el) => ({text: el.textContent.trim(), ...el.getBoundingClientRect().toJSON()}));
        return {height: box.height, bottom: box.bottom, width: window.innerWidth, boxes,
          nav: [...document.querySelectorAll('#nav li:not([hidden]) a')].map((a) => a.getBoundingClientRect().top)};
      });
      check(header.boxes.length === 12, `brand, 9 menu entries, role and sign-out (${header.boxes.map((b) => b.text)})`);
      for (const b of header.boxes) {
        check(b.top >= 0 && b.bottom <= header.bottom && b.left >= 0 && b.right <= header.width && b.width > 0,
          `"${b.text}" is inside the header at ${viewport.width}×${viewport.height} (${JSON.stringify(b)}, header bottom ${header.bottom})`);
      }
      check(new Set(header.nav.map(Math.round)).size === 1, `the menu is one row at ${viewport.width} px (${header.nav})`);
      check(header.height <= 56, `the header stays one row high (${header.height} px)`);
      await screenshot(page, `laptop-${viewport.width}x${viewport.height}`);
    }
    await page.setViewportSize({width: 1280, height: 800});
  });

  {
    await run('a vehicle token signing in from a fresh tab lands on its released calibrations, no error', async () => {
      // A new tab has its own (empty) sessionStorage: the first sign-in of a vehicle.
      const tab = await context.newPage();
      watchConsole(tab);
      tab.setDefaultTimeout(20000);
      try {
        await tab.goto(`${base}/`);
        await tab.waitForURL(/#\/signin$/);
        await tab.getByLabel('API token').fill(server.tokens.vehicle);
        await tab.keyboard.press('Enter');
        await tab.waitForURL(/#\/released$/);
        await tab.locator('[data-testid=released-list] tr[data-name="p3-web"]').waitFor();
        check(await tab.locator('.msg-error').count() === 0, 'no error box');
        check(await tab.locator('#nav li:not([hidden])').count() === 1, 'one menu entry for a vehicle token');
        check((await tab.locator('[data-testid=released-list] tr[data-name="p3-web"] td.num').textContent()) === '2',
          'the list shows the released version (v2)');
        await screenshot(tab, 'vehicle-first-sign-in');
        await tab.locator('[data-testid=released-list] a', {hasText: 'p3-web'}).click();
        await tab.locator('#shift-lines .scatterlayer .trace').first().waitFor({state: 'attached'});
        check((await tab.locator('h1').textContent()) === 'Calibration p3-web v2', 'the released version (v2)');
        const [download] = await Promise.all([tab.waitForEvent('download'), tab.locator('button[data-format=cdfx]').click()]);
        check(download.suggestedFilename() === 'p3-web_v2.cdfx', `CDFX download (${download.suggestedFilename()})`);
        await screenshot(tab, 'vehicle-role');
        // Typed by name, as before.
        await tab.goto(`${base}/#/released`);
        await tab.getByLabel('Calibration name').fill('p3-web');
        await tab.keyboard.press('Enter');
        await tab.waitForURL(/#\/calibrations\/p3-web$/);
        await tab.locator('#shift-lines .scatterlayer .trace').first().waitFor({state: 'attached'});
      } finally {
        await tab.close();
      }
    });
  }

  await run('edit a calibration: drag a shift-line point, set a range of gear-map cells, save a draft; a refused edit shows its message at its field', async () => {
    await page.goto(`${base}/#/maps`);
    await page.getByRole('button', {name: 'Sign out'}).click();
    await page.waitForURL(/#\/signin$/);
    await page.getByLabel('API token').fill(server.tokens.engineer);
    await page.getByRole('button', {name: 'Sign in'}).click();
    await page.locator('[data-testid=role]').filter({hasText: 'engineer'}).waitFor();
    await page.goto(`${base}/#/calibrations/p3-web/2`);
    await page.locator('#shift-lines .scatterlayer .trace').first().waitFor({state: 'attached'});
    await page.locator('[data-testid=edit]').waitFor();
    const before = (await (await page.request.get(`${base}/api/v1/calibrations/p3-web`,
      {headers: {Authorization: `Bearer ${server.tokens.engineer}`}})).json()).versions.length;
    // A downshift point with room below it (the APP point below, the pair below and its
    // upshift clear of the line's lowest point by 5 km/h), and a cell where 2nd gear starts
    // that can go to 1st (the next APP row's 1→2 upshift not below the new crossing), in the
    // layer on the slider (35 %).
    const doc = await (await page.request.get(`${base}/api/v1/calibrations/p3-web/versions/2`,
      {headers: {Authorization: `Bearer ${server.tokens.engineer}`}})).json();
    const s = doc.calibration.schedule;
    const layer = s.soc_pct.indexOf(35);
    const dn = s.downshift_kph[layer];
    const up = s.upshift_kph[layer];
    let point = null;
    for (let k = 0; k < dn.length && !point; k += 1) {
      for (let j = 1; j < dn[k].length && !point; j += 1) {
        const x = dn[k][j];
        if (x === null || dn[k][j - 1] === null || dn[k][j - 1] > x - 5) continue;
        if (k > 0 && dn[k - 1][j] !== null && dn[k - 1][j] > x - 5) continue;
        if (!(up[k][j] > up[k][0] + 6)) continue;
        point = {k, j, x};
      }
    }
    check(point, 'a downshift point with room to move');
    let cell = null;
    for (let j = 1; j + 1 < s.app_pct.length && !cell; j += 1) {
      const row = s.gear_map[layer][j];
      const c = row.findIndex((g) => g >= 2);
      if (c < 0 || c + 1 >= row.length || row[c] !== 2 || row[c + 1] !== 2) continue;
      const next = up[0][j + 1];
      if (next !== null && next < s.speed_kph[c + 1]) continue;
      if (point.k === 0 && point.j === j) continue;
      cell = {j, c};
    }
    check(cell, 'a cell where 2nd gear starts');
    // Pick the point in the chooser, then drag its ring to the left with the mouse.
    await page.getByLabel('Line', {exact: true}).selectOption('down');
    await page.getByLabel('Pair', {exact: true}).selectOption(String(point.k));
    await page.getByLabel('At', {exact: true}).selectOption(String(point.j));
    await page.getByRole('button', {name: 'Pick this point'}).click();
    await page.waitForFunction(() => (document.getElementById('shift-lines').layout.shapes || []).length === 1);
    // The ring's centre in viewport pixels (the plot scrolled into view), and the speed
    // axis' scale.
    const ringCentre = async () => {
      await page.locator('#shift-lines').scrollIntoViewIfNeeded();
      return page.evaluate(() => {
        const gd = document.getElementById('shift-lines');
        const sh = gd.layout.shapes[0];
        const xa = gd._fullLayout.xaxis;
        const ya = gd._fullLayout.yaxis;
        const box = gd.getBoundingClientRect();
        return {x: box.left + xa._offset + xa.l2p((sh.x0 + sh.x1) / 2), y: box.top + ya._offset + ya.l2p((sh.y0 + sh.y1) / 2),
          kphPerPx: 1 / (xa.l2p(1) - xa.l2p(0))};
      });
    };
    const ring = await ringCentre();
    // Grab the ring in its middle and move it 8 px left.
    const grabY = ring.y;
    await page.mouse.move(ring.x, grabY);
    await page.mouse.down();
    for (let i = 1; i <= 8; i += 1) await page.mouse.move(ring.x - i, grabY);
    await page.mouse.up();
    const dragged = page.locator('input[name="edits.0.speed_kph"]');
    await dragged.waitFor();
    const draggedKph = Number(await dragged.inputValue());
    check(draggedKph < point.x && draggedKph > point.x - 4, `the drag moved the point lower (${point.x} -> ${draggedKph} km/h, ${ring.kphPerPx} km/h per px)`);
    await screenshot(page, 'edit-dragged');
    // A range of cells: the one cell where 2nd gear starts, to 1st.
    await page.getByLabel('APP from').selectOption(String(cell.j));
    await page.getByLabel('APP to').selectOption(String(cell.j));
    await page.getByLabel('Speed from').selectOption(String(cell.c));
    await page.getByLabel('Speed to').selectOption(String(cell.c));
    await page.getByLabel('Gear', {exact: true}).fill('1');
    await page.getByRole('button', {name: 'Add cell edit'}).click();
    await page.locator('input[name="edits.1.gear"]').waitFor();
    await page.getByLabel('Edit note').fill('browser test edit');
    await page.getByRole('button', {name: 'Save as new draft'}).click();
    const next = before + 1;
    await page.waitForURL(new RegExp(`#/calibrations/p3-web/${next}$`));
    await page.locator('h1', {hasText: `Calibration p3-web v${next}`}).waitFor();
    check((await page.locator('[data-testid=cal-state]').textContent()) === 'draft', 'the new version is a draft');
    const listed = await page.locator('[data-testid=edited] [data-testid=edit-list] tbody tr').allTextContents();
    check(listed.length === 2 && /downshift/.test(listed[0]) && /gears 2 → 1/.test(listed[1]), `the edits are listed (${listed})`);
    // The diff against the edited-from version opens by itself and lists the edits.
    await page.locator('h3', {hasText: `v${next} against v2`}).waitFor();
    const diffEdits = await page.locator('[data-testid=diff-edits] tbody tr').count();
    check(diffEdits === 2, `the diff lists the 2 edits (${diffEdits})`);
    const marks = await page.evaluate(() => ({
      points: document.getElementById('shift-lines').data.filter((t) => t.meta && t.meta.direction === 'edited').map((t) => t.x.length),
      cells: (document.getElementById('gear-map').layout.shapes || []).length}));
    check(marks.points.length === 1 && marks.points[0] >= 2 && marks.cells === 1, `edited points and cells highlighted (${JSON.stringify(marks)})`);
    await screenshot(page, 'edit-saved-diff');

    // A refused edit: the picked downshift typed above its upshift; the message appears at
    // that edit's field, and nothing is stored.
    allowedConsole = [/status of 400/];
    await page.getByLabel('Line', {exact: true}).selectOption('down');
    await page.getByLabel('Pair', {exact: true}).selectOption(String(point.k));
    await page.getByLabel('At', {exact: true}).selectOption(String(point.j));
    await page.getByRole('button', {name: 'Pick this point'}).click();
    await page.waitForFunction(() => (document.getElementById('shift-lines').layout.shapes || []).length === 1);
    const ringNow = await ringCentre();
    await page.mouse.move(ringNow.x, ringNow.y);
    await page.mouse.down();
    for (let i = 1; i <= 8; i += 1) await page.mouse.move(ringNow.x + i, ringNow.y);
    await page.mouse.up();
    const refusedInput = page.locator('input[name="edits.0.speed_kph"]');
    await refusedInput.waitFor();
    await refusedInput.fill(String(up[point.k][point.j] + 1));
    await refusedInput.dispatchEvent('change');
    await page.getByRole('button', {name: 'Save as new draft'}).click();
    const error = page.locator('.field.has-error .field-error', {hasText: 'would be only'});
    await error.waitFor();
    const text = await error.textContent();
    check(text.includes('/edits/0/speed_kph') && /downshift \d→\d at \d+ % APP/.test(text), `the message names the line and APP at its field (${text})`);
    check(await page.locator('text=nothing was stored').count() === 1, 'the page says nothing was stored');
    const after = (await (await page.request.get(`${base}/api/v1/calibrations/p3-web`,
      {headers: {Authorization: `Bearer ${server.tokens.engineer}`}})).json()).versions.length;
    check(after === next, `no version stored by the refused edit (${after})`);
    await screenshot(page, 'edit-refused');
  });

  await run('the page works under its Content-Security-Policy', async () => {
    const response = await page.request.get(`${base}/`);
    const csp = response.headers()['content-security-policy'] || '';
    check(csp.includes("script-src 'self'") && csp.includes("frame-ancestors 'none'"), `CSP header: ${csp}`);
    check(response.headers()['x-frame-options'] === 'DENY', 'X-Frame-Options');
    const violations = await page.evaluate(() => window.hevcalCspViolations || []);
    check(violations.length === 0, `CSP violations: ${violations.join(', ')}`);
  });

  await run('no console errors', async () => {
    check(consoleErrors.length === 0, `console errors:\n  ${consoleErrors.join('\n  ')}`);
  });

  await context.close();
  rmSync(profile, {recursive: true, force: true});
  if (!results.every((r) => r.ok)) console.log(`server log:\n${server.log().slice(-4000)}`);
  await server.stop();

  const summary = {};
  for (const [key, values] of Object.entries(perf)) {
    if (!Array.isArray(values)) { summary[key] = values; continue; }
    const sorted = [...values].sort((a, b) => a - b);
    summary[key] = {n: values.length, median_ms: sorted[Math.floor(sorted.length / 2)], max_ms: sorted.at(-1), all_ms: values};
  }
  writeFileSync(join(opt.out, 'perf.json'), `${JSON.stringify(summary, null, 2)}\n`);
  console.log('performance (performance.now() in the page; reported, not asserted):');
  for (const [key, value] of Object.entries(summary)) console.log(`  ${key}: ${JSON.stringify(value)}`);
  console.log(`screenshots: ${opt.out}`);
  const passed = results.filter((r) => r.ok).length;
  console.log(`${passed} passed, ${results.length - passed} failed`);
  return passed === results.length ? 0 : 1;
}

main().then((code) => process.exit(code), (err) => {
  console.error(err.stack || err.message);
  process.exit(1);
});
