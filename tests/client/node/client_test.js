// An independent gRPC implementation (npm's @grpc/grpc-js with @grpc/proto-loader) against a real
// gnbench-server on loopback: list areas, submit a job and follow it to a report equal to
// gnbench-eval's, drive a remote-agent episode, and get a bad request's status.
'use strict';
const assert = require('node:assert/strict');
const { spawn, spawnSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');

const bin = process.env.GNBENCH_BINARY_DIR;
const src = process.env.GNBENCH_SOURCE_DIR;
assert.ok(bin && src, 'GNBENCH_BINARY_DIR and GNBENCH_SOURCE_DIR must be set (CTest sets them)');

const def = protoLoader.loadSync(path.join(src, 'proto', 'gnbench.proto'), {
  keepCase: true, defaults: true, oneofs: true, longs: String, enums: String, includeDirs: [src],
});
const pkg = grpc.loadPackageDefinition(def).gnbench.proto;

function startServer() {
  return new Promise((resolve, reject) => {
    const child = spawn(path.join(bin, 'gnbench-server'), ['--port', '0', '--workers', '1'], { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on (\S+)/);
      if (m) resolve({ child, address: m[1] });
    });
    child.on('exit', (code) => reject(new Error('gnbench-server exited with ' + code)));
  });
}

const call = (client, method, request) => new Promise((resolve, reject) => {
  client[method](request, (err, response) => (err ? reject(err) : resolve(response)));
});

async function main() {
  const { child, address } = await startServer();
  const creds = grpc.credentials.createInsecure();
  const areas = new pkg.Areas(address, creds);
  const bench = new pkg.Benchmark(address, creds);
  const remote = new pkg.RemoteAgent(address, creds);
  try {
    // Areas.
    const list = await call(areas, 'ListAreas', {});
    const demo = list.areas.find((a) => a.name === 'demo');
    assert.ok(demo, 'the demo area is listed');
    assert.equal(demo.nodes, 34);
    assert.equal(demo.edges, 52);

    // A job, watched to its end, and its report.
    const submitted = await call(bench, 'Submit', {
      spec: { areas: ['demo'], agent: 'expert', seed: 2, tasks: { random: { count: 3 } } },
    });
    const id = submitted.job.id;
    assert.match(id, /^job-\d{6}-[0-9a-f]{6}$/);
    const episodes = await new Promise((resolve, reject) => {
      const seen = [];
      const stream = bench.Watch({ job: id });
      stream.on('data', (e) => { if (e.episode) seen.push(e.episode); });
      stream.on('error', reject);
      stream.on('end', () => resolve(seen));
    });
    assert.equal(episodes.length, 3);
    const report = await call(bench, 'GetReport', { job: id });
    assert.equal(report.job.state, 'JOB_DONE');
    const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'gnbench-node-'));
    const ev = spawnSync(path.join(bin, 'gnbench-eval'), ['--area', 'demo', '--tasks', 'random:3', '--seed', '2', '--no-pictures', '--out', tmp]);
    assert.equal(ev.status, 0, String(ev.stderr));
    assert.equal(report.json, fs.readFileSync(path.join(tmp, 'report.json'), 'utf8'), 'the report equals gnbench-eval\'s');
    fs.rmSync(tmp, { recursive: true });
    assert.equal(JSON.parse(report.json).summary.episodes, 3);

    // A remote-agent episode: turn in place for ten steps.
    const result = await new Promise((resolve, reject) => {
      const stream = remote.Run();
      let got = null;
      let observations = 0;
      stream.on('data', (m) => {
        if (m.observation) {
          const o = m.observation;
          assert.equal(o.depth.width, 32);
          assert.equal(o.depth.height, 24);
          assert.equal(o.depth.depth_mm.length, 32 * 24 * 2);
          const mm = o.depth.depth_mm.readUInt16LE(2 * (12 * 32 + 16));
          assert.ok(mm > 0 && mm <= 3500, 'the centre pixel is a depth in mm: ' + mm);
          observations++;
          stream.write({ action: { episode: o.episode, step: o.step, v: 0, w: 0.2 } });
        } else if (m.result) {
          got = m.result;
        } else if (m.finished) {
          assert.equal(m.finished.state, 'JOB_DONE');
          stream.end();
        }
      });
      stream.on('error', reject);
      stream.on('end', () => resolve({ got, observations }));
      stream.write({ start: { spec: { areas: ['demo'], agent: 'node-agent', seed: 1, max_steps: 10, tasks: { random: { count: 1 } } }, width: 32, height: 24 } });
    });
    assert.equal(result.observations, 10);
    assert.equal(result.got.outcome, 'step limit');
    assert.equal(result.got.steps, 10);
    assert.equal(result.got.agent, 'node-agent');

    // A bad request gets INVALID_ARGUMENT naming the field.
    await assert.rejects(call(bench, 'Submit', { spec: { areas: ['nowhere'], agent: 'expert', tasks: { authors: true } } }),
      (err) => err.code === grpc.status.INVALID_ARGUMENT && err.details.includes("areas[0]: unknown area 'nowhere'"));
    console.log('node client: ok');
  } finally {
    areas.close();
    bench.close();
    remote.close();
    child.kill('SIGTERM');
  }
}

const guard = setTimeout(() => { console.error('node client test: timed out'); process.exit(1); }, 120000);
main().then(() => clearTimeout(guard)).catch((e) => { console.error(e); process.exit(1); });
