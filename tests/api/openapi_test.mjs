// ctest api.openapi: the served OpenAPI document against an independent validator
// (@seriousme/openapi-schema-validator, the OpenAPI 3.1 schema), every operation with an
// operationId, every 2xx JSON response with a non-empty schema; then live answers of the
// real server (a map, a vehicle, a cycle, a generate and a simulate job, a calibration
// version, a run, a token, whoami, the version info of an upload, a label profile, a release, an edit,
// its signed manifest, the signing keys) checked against the
// schemas of their operations with ajv (JSON Schema draft 2020-12).
//
//   node tests/api/openapi_test.mjs --binary build/hevcal --web web --shared ../shared
import {readFileSync} from 'node:fs';
import {join} from 'node:path';
import {parseArgs} from 'node:util';
import {Validator} from '@seriousme/openapi-schema-validator';
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';
import {startServer} from '../web/server.mjs';

const {values: args} = parseArgs({options: {binary: {type: 'string'}, web: {type: 'string'}, shared: {type: 'string'}}});
let failures = 0;
let checks = 0;
const check = (ok, what) => {
  checks += 1;
  if (!ok) {
    failures += 1;
    console.log(`FAIL  ${what}`);
  }
};

const server = await startServer({binary: args.binary, web: args.web, extraArgs: ['--job-workers', '1']});
try {
  const call = async (method, path, {token = server.tokens.admin, body, type = 'application/json'} = {}) => {
    const response = await fetch(`${server.base}${path}`, {
      method,
      headers: {Authorization: `Bearer ${token}`, ...(body !== undefined ? {'Content-Type': type} : {})},
      body: body === undefined ? undefined : typeof body === 'string' ? body : JSON.stringify(body),
    });
    const text = await response.text();
    return {status: response.status, type: response.headers.get('content-type') || '', json: text ? JSON.parse(text) : null};
  };

  // 1. The document itself.
  const doc = (await call('GET', '/api/v1/openapi.json')).json;
  const validator = new Validator();
  const result = await validator.validate(doc);
  check(result.valid, `the document passes the OpenAPI ${validator.version} schema: ${JSON.stringify(result.errors)}`);
  check(Array.isArray(doc.servers) && doc.servers.length > 0, 'the document names its servers');
  const ids = new Set();
  for (const [path, item] of Object.entries(doc.paths)) {
    for (const [method, op] of Object.entries(item)) {
      check(typeof op.operationId === 'string' && op.operationId.length > 0, `${method} ${path} has an operationId`);
      check(!ids.has(op.operationId), `operationId ${op.operationId} is unique`);
      ids.add(op.operationId);
      for (const [code, response] of Object.entries(op.responses || {})) {
        if (!code.startsWith('2')) continue;
        const schema = response.content?.['application/json']?.schema;
        if (response.content && 'application/json' in response.content) {
          check(schema && Object.keys(schema).length > 0, `${method} ${path} ${code}: the JSON response has a schema`);
        }
      }
    }
  }

  // 2. Live answers against their operations' schemas.
  const ajv = new Ajv2020({strict: false, allErrors: true});
  addFormats(ajv);
  ajv.addSchema({$id: 'hevcal', components: doc.components});
  const resolveRefs = (schema) => JSON.parse(JSON.stringify(schema).replaceAll('"#/components/', '"hevcal#/components/'));
  const expect = async (method, template, path, code, options) => {
    const answer = await call(method, path, options);
    check(answer.status === code, `${method} ${path}: ${answer.status} (expected ${code}) ${JSON.stringify(answer.json).slice(0, 300)}`);
    const schema = doc.paths[template]?.[method.toLowerCase()]?.responses?.[String(code)]?.content?.['application/json']?.schema;
    check(Boolean(schema), `${method} ${template} ${code} has a schema`);
    if (schema && answer.status === code) {
      const validate = ajv.compile(resolveRefs(schema));
      check(validate(answer.json), `${method} ${path} matches its schema: ${JSON.stringify(validate.errors)}`);
    }
    return answer.json;
  };
  const shared = (file) => readFileSync(join(args.shared, file), 'utf8');

  await expect('POST', '/api/v1/maps/{kind}/{name}', '/api/v1/maps/engine/saturn-1p9l', 201,
    {body: shared('data/json/maps/engine-saturn-1p9l.json')});
  await expect('GET', '/api/v1/maps/{kind}/{name}/versions/{version}', '/api/v1/maps/engine/saturn-1p9l/versions/1', 200);
  await expect('GET', '/api/v1/maps/{kind}/{name}', '/api/v1/maps/engine/saturn-1p9l', 200);
  await expect('GET', '/api/v1/maps/{kind}', '/api/v1/maps/engine', 200);
  await expect('POST', '/api/v1/vehicles/{name}', '/api/v1/vehicles/p3-camaro-demo', 201,
    {body: shared('data/json/vehicles/p3-camaro-demo.json')});
  await expect('GET', '/api/v1/vehicles/{name}/versions/{version}', '/api/v1/vehicles/p3-camaro-demo/versions/1', 200);
  await expect('GET', '/api/v1/vehicles/{name}/versions/{version}', '/api/v1/vehicles/p3-camaro-demo/versions/1?resolve=true', 200);
  await expect('POST', '/api/v1/cycles/{name}', '/api/v1/cycles/udds', 201, {body: shared('data/cycles/udds.csv'), type: 'text/csv'});
  await expect('GET', '/api/v1/cycles/{name}/versions/{version}', '/api/v1/cycles/udds/versions/1', 200);

  const submitted = await expect('POST', '/api/v1/jobs', '/api/v1/jobs', 202,
    {body: {type: 'generate', vehicle: 'p3-camaro-demo', calibration: 'cal', params: {app_step_pct: 10, speed_step_kph: 10}}});
  const wait = async (id) => {
    for (let i = 0; i < 1200; i++) {
      const job = (await call('GET', `/api/v1/jobs/${id}`)).json;
      if (['succeeded', 'failed', 'cancelled'].includes(job.status)) return job;
      await new Promise((r) => setTimeout(r, 100));
    }
    throw new Error(`job ${id} did not finish`);
  };
  check((await wait(submitted.id)).status === 'succeeded', 'the generate job succeeds');
  await expect('GET', '/api/v1/jobs/{id}', `/api/v1/jobs/${submitted.id}`, 200);
  const simulate = await expect('POST', '/api/v1/jobs', '/api/v1/jobs', 202,
    {body: {type: 'simulate', calibration: 'cal', cycle: 'udds', initial_soc_pct: 35}});
  const simulated = await wait(simulate.id);
  check(simulated.status === 'succeeded', `the simulate job succeeds: ${JSON.stringify(simulated.error)}`);
  await expect('GET', '/api/v1/jobs/{id}', `/api/v1/jobs/${simulate.id}`, 200);
  await expect('GET', '/api/v1/jobs', '/api/v1/jobs', 200);
  // The release gate's evidence over the default checklist (it needs hwfet and us06 too).
  for (const name of ['hwfet', 'us06']) {
    await expect('POST', '/api/v1/cycles/{name}', `/api/v1/cycles/${name}`, 201, {body: shared(`data/cycles/${name}.csv`), type: 'text/csv'});
  }
  const validate = await expect('POST', '/api/v1/jobs', '/api/v1/jobs', 202, {body: {type: 'validate', calibration: 'cal'}});
  const validated = await wait(validate.id);
  check(validated.status === 'succeeded' && validated.result.cases.length === 6,
    `the validate job succeeds with six cases: ${JSON.stringify(validated.error)}`);
  await expect('GET', '/api/v1/jobs/{id}', `/api/v1/jobs/${validate.id}`, 200);
  await expect('GET', '/api/v1/runs/{id}', validated.result.cases[0].run, 200);
  await expect('GET', '/api/v1/calibrations/{name}/versions/{version}', '/api/v1/calibrations/cal/versions/1', 200);
  await expect('GET', '/api/v1/calibrations/{name}', '/api/v1/calibrations/cal', 200);
  await expect('GET', '/api/v1/calibrations', '/api/v1/calibrations', 200);
  await expect('GET', '/api/v1/calibrations/{name}/versions/{version}/export', '/api/v1/calibrations/cal/versions/1/export?format=json', 200);
  await expect('GET', '/api/v1/runs/{id}', `/api/v1/runs/${simulated.result.run_id}`, 200);
  await expect('GET', '/api/v1/runs', '/api/v1/runs', 200);
  const series = await expect('GET', '/api/v1/runs/{id}/timeseries', `/api/v1/runs/${simulated.result.run_id}/timeseries`, 200);
  // The simulated run back as a measured test run (JSON columns), and its comparison job.
  const columns = {};
  series.signals.forEach((s, i) => { if (s.name !== 'mode') columns[s.name] = series.data[i].map((v) => (typeof v === 'boolean' ? Number(v) : v)); });
  await expect('POST', '/api/v1/testruns/{name}', '/api/v1/testruns/cell', 201,
    {body: {meta: {vehicle: 'p3-camaro-demo', cycle: 'udds', calibration: 'cal'}, columns}});
  await expect('GET', '/api/v1/testruns', '/api/v1/testruns', 200);
  await expect('GET', '/api/v1/testruns/{name}', '/api/v1/testruns/cell', 200);
  await expect('GET', '/api/v1/testruns/{name}/versions/{version}', '/api/v1/testruns/cell/versions/1', 200);
  await expect('GET', '/api/v1/testruns/{name}/versions/{version}/timeseries', '/api/v1/testruns/cell/versions/1/timeseries', 200);
  const compare = await expect('POST', '/api/v1/jobs', '/api/v1/jobs', 202, {body: {type: 'testrun', testrun: 'cell'}});
  const compared = await wait(compare.id);
  check(compared.status === 'succeeded', `the testrun job succeeds: ${JSON.stringify(compared.error)}`);
  await expect('GET', '/api/v1/jobs/{id}', `/api/v1/jobs/${compare.id}`, 200);
  // Label profiles, a release through one, its signed manifest and the signing keys (issue 15).
  await expect('POST', '/api/v1/profiles/{name}', '/api/v1/profiles/tcu', 201,
    {body: {kind: 'label_profile', axes: {app: {shared: true, label: 'TCU_AppAx'}, speed: {shared: true, label: 'TCU_SpdAx'}}}});
  await expect('GET', '/api/v1/profiles/{name}/versions/{version}', '/api/v1/profiles/tcu/versions/1', 200);
  await expect('GET', '/api/v1/profiles/{name}', '/api/v1/profiles/tcu', 200);
  await expect('GET', '/api/v1/profiles', '/api/v1/profiles', 200);
  await expect('POST', '/api/v1/calibrations/{name}/versions/{version}/release', '/api/v1/calibrations/cal/versions/1/release', 200,
    {body: {note: 'schema check', profile: 'tcu', override_reason: 'schema check'}});
  // A hand edit (a cell set to the gear it has: always allowed) makes the next draft (issue 12 item 6).
  const generated = await call('GET', '/api/v1/calibrations/cal/versions/1');
  await expect('POST', '/api/v1/calibrations/{name}/versions/{version}/edits', '/api/v1/calibrations/cal/versions/1/edits', 201,
    {body: {note: 'schema check', edits: [{kind: 'gear_cells', soc_pct: generated.json.calibration.schedule.soc_pct[0],
      app_pct: [0, 0], speed_kph: [0, 0], gear: generated.json.calibration.schedule.gear_map[0][0][0]}]}});
  await expect('GET', '/api/v1/calibrations/{name}/released/manifest', '/api/v1/calibrations/cal/released/manifest', 200,
    {token: server.tokens.vehicle});
  await expect('GET', '/api/v1/calibrations/{name}/versions/{version}/manifest', '/api/v1/calibrations/cal/versions/1/manifest', 200);
  await expect('GET', '/api/v1/signing-keys', '/api/v1/signing-keys', 200, {token: server.tokens.vehicle});
  await expect('POST', '/api/v1/tokens', '/api/v1/tokens', 201, {body: {role: 'viewer', name: 'schema-check'}});
  await expect('GET', '/api/v1/tokens', '/api/v1/tokens', 200);
  await expect('GET', '/api/v1/whoami', '/api/v1/whoami', 200, {token: server.tokens.vehicle});
  await expect('GET', '/api/v1/signals', '/api/v1/signals', 200);
  await expect('GET', '/healthz', '/healthz', 200);
} catch (err) {
  failures += 1;
  console.log(`FAIL  ${err.stack || err}\n${server.log()}`);
} finally {
  await server.stop();
}
console.log(`${checks - failures} passed, ${failures} failed`);
process.exit(failures > 0 ? 1 : 0);
