// The JS library against c3dtool on every sample file: the same numbers
// from the same C code, one through WebAssembly, one natively.
//   C3DTOOL=build/c3dtool C3D_SAMPLES=../shared/c3d-samples \
//   C3D_JS=build/viewer/package/c3d.js node --test viewer/test/api.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const tool = process.env.C3DTOOL;
const samples = process.env.C3D_SAMPLES;
const lib = await import(pathToFileURL(process.env.C3D_JS).href);

function c3dFiles(dir) {
  const out = [];
  for (const name of readdirSync(dir).sort()) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) out.push(...c3dFiles(p));
    else if (/\.c3d$/i.test(name)) out.push(p);
  }
  return out;
}

function run(args) {
  try {
    return { ok: true, out: execFileSync(tool, args, { encoding: 'latin1', maxBuffer: 1 << 30, stdio: ['ignore', 'pipe', 'pipe'] }) };
  } catch (e) {
    return { ok: false, out: e.stdout || '', err: String(e.stderr || '') };
  }
}

function csv(text) {
  const lines = text.trimEnd().split('\n');
  return { head: lines[0].split(','), rows: lines.slice(1).map((l) => l.split(',')) };
}

// c3dtool prints the shortest text that reads back to the same float32;
// an empty cell is an invalid value (NaN here).
function sameNumber(cell, value, what) {
  if (cell === '') {
    assert.ok(Number.isNaN(value), `${what}: c3dtool empty, JS ${value}`);
    return;
  }
  // === : JSON numbers from c3dtool write -0 as 0
  assert.ok(Math.fround(value) === Math.fround(Number(cell)), `${what}: c3dtool ${cell}, JS ${value}`);
}

const files = c3dFiles(samples);
assert.ok(files.length > 0, `no .c3d file under ${samples}`);

for (const path of files) {
  const name = path.slice(samples.length + 1);
  const info = run(['info', '--json', '--no-warnings', path]);
  let trial = null, openError = null;
  try {
    trial = await lib.open(readFileSync(path));
  } catch (e) {
    openError = e;
  }

  test(`${name}: opens when c3dtool opens it`, () => {
    assert.equal(openError === null, info.ok, `c3dtool ${info.ok ? 'reads' : 'refuses'} it, JS: ${openError}`);
  });
  if (!info.ok || !trial) continue;
  const ref = JSON.parse(info.out);

  test(`${name}: info`, () => {
    const i = trial.info;
    const pairs = [['frames', 'frames'], ['frames_declared', 'framesDeclared'], ['first_frame', 'firstFrame'],
      ['last_frame', 'lastFrame'], ['points', 'points'], ['analog_channels', 'analogChannels'],
      ['samples_per_frame', 'samplesPerFrame'], ['events', 'events'], ['force_plates', 'forcePlates'],
      ['processor', 'processor'], ['analog_format', 'analogFormat']];
    for (const [k, j] of pairs) assert.equal(i[j], ref[k], k);
    assert.equal(i.storage, ref.storage === 'integer' ? 'integer' : 'float');
    for (const [k, j] of [['point_rate', 'pointRate'], ['analog_rate', 'analogRate'], ['point_scale', 'pointScale'], ['gen_scale', 'genScale']]) {
      sameNumber(String(ref[k]), i[j], k);
    }
    assert.equal(trial.points.unit, ref.point_units ?? '');
    assert.deepEqual(trial.diagnostics.map((d) => [d.name.toLowerCase(), d.message]),
      ref.diagnostics.map((d) => [String(d.name ?? d.code).toLowerCase(), d.message]));
    assert.equal(trial.plates.length, ref.force_plates);
    for (const p of ref.plates || []) {
      const js = trial.plates[p.plate - 1];
      if (p.error) { assert.ok(js.error, `plate ${p.plate} error`); continue; }
      assert.deepEqual(js.channels.map((c) => c + 1), p.channels);
      p.corners.forEach((c, k) => c.forEach((v, a) => sameNumber(String(v), js.corners[k][a], `plate ${p.plate} corner`)));
    }
  });

  test(`${name}: parameters`, () => {
    const r = run(['params', '--json', '--no-warnings', path]);
    assert.ok(r.ok);
    const ref2 = JSON.parse(r.out);
    assert.deepEqual(trial.groups.map((g) => [g.name, g.id, g.description]),
      ref2.groups.map((g) => [g.name, g.id, g.description]));
    assert.equal(trial.parameters.length, ref2.parameters.length);
    ref2.parameters.forEach((p, k) => {
      const js = trial.parameters[k];
      assert.equal(js.name, p.parameter);
      assert.equal(js.groupId, p.group_id);
      assert.equal(js.type, p.type);
      assert.deepEqual(js.dims, p.dimensions);
      assert.equal(js.locked, p.locked);
      if (p.type === 'char') assert.deepEqual(js.values, p.values, p.name);
      else p.values.forEach((v, e) => sameNumber(String(v), js.values[e], `${p.name}[${e}]`));
    });
  });

  test(`${name}: points`, () => {
    const r = run(['points', '--no-warnings', path]);
    if (trial.info.points === 0 || trial.info.frames === 0) return;
    assert.ok(r.ok, r.err);
    const t = csv(r.out);
    const n = trial.info.points;
    assert.deepEqual(t.head.slice(2).filter((_, k) => k % 3 === 0).map((h) => h.slice(0, -2)), trial.points.labels);
    assert.equal(t.rows.length, trial.info.frames);
    t.rows.forEach((row, f) => {
      assert.equal(Number(row[0]), trial.info.firstFrame + f);
      sameNumber(row[1], trial.timeOrigin.capture + f / trial.info.pointRate, `time of frame ${f}`);
      for (let k = 0; k < n * 3; k++) sameNumber(row[2 + k], trial.points.data[f * n * 3 + k], `frame ${f} ${t.head[2 + k]}`);
    });
  });

  test(`${name}: analog`, () => {
    if (trial.info.analogChannels === 0 || trial.analog.samples === 0) return;
    const r = run(['analog', '--no-warnings', path]);
    assert.ok(r.ok, r.err);
    const t = csv(r.out);
    const c = trial.info.analogChannels;
    assert.deepEqual(t.head.slice(2), trial.analog.labels);
    assert.equal(t.rows.length, trial.analog.samples);
    t.rows.forEach((row, s) => {
      for (let k = 0; k < c; k++) sameNumber(row[2 + k], trial.analog.physical[s * c + k], `sample ${s} ${t.head[2 + k]}`);
    });
    const raw = csv(run(['analog', '--raw', '--no-warnings', path]).out);
    raw.rows.forEach((row, s) => {
      for (let k = 0; k < c; k++) sameNumber(row[2 + k], trial.analog.raw[s * c + k], `raw sample ${s}`);
    });
  });

  test(`${name}: events`, () => {
    const r = run(['events', '--no-warnings', path]);
    assert.ok(r.ok, r.err);
    const t = csv(r.out);
    assert.equal(t.rows.length, trial.events.length);
    t.rows.forEach((row, k) => {
      const e = trial.events[k];
      assert.equal(row[1], e.label.replace(/,/g, ''));
      sameNumber(row[3], e.captureTime, `event ${k} time`);
      assert.equal(Number(row[4]), e.frame, `event ${k} frame`);
    });
  });

  test(`${name}: force plates`, () => {
    const good = trial.plates.filter((p) => p.forces);
    if (!good.length) return;
    const r = run(['forces', '--no-warnings', '--plate', good.map((p) => p.plate).join(','), path]);
    assert.ok(r.ok, r.err);
    const t = csv(r.out);
    t.rows.forEach((row, s) => {
      good.forEach((p, k) => {
        const o = 2 + k * 10;
        for (let a = 0; a < 3; a++) {
          sameNumber(row[o + a], p.forces.force[s * 3 + a], `plate ${p.plate} sample ${s} force`);
          sameNumber(row[o + 3 + a], p.forces.moment[s * 3 + a], `plate ${p.plate} sample ${s} moment`);
          sameNumber(row[o + 6 + a], p.forces.cop[s * 3 + a], `plate ${p.plate} sample ${s} cop`);
        }
        sameNumber(row[o + 9], p.forces.freeMoment[s], `plate ${p.plate} sample ${s} free moment`);
      });
    });
  });
}

test('a file that is not C3D throws a C3DError', async () => {
  await assert.rejects(lib.open(new Uint8Array(100)), (e) => e.name === 'C3DError' && typeof e.message === 'string');
});

test('open(bytes) accepts an ArrayBuffer and a Buffer alike', async () => {
  const bytes = readFileSync(files[0]);
  const a = await lib.open(bytes);
  const b = await lib.open(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length));
  assert.deepEqual(a.points.data, b.points.data);
});

test('open(bytes, {residuals: false, analogRaw: false}) leaves those two empty only', async () => {
  const path = files.find((f) => /Eb015pi/.test(f)) || files[0];
  const full = await lib.open(readFileSync(path));
  const lean = await lib.open(readFileSync(path), { residuals: false, analogRaw: false });
  assert.equal(lean.points.residuals.length, 0);
  assert.equal(lean.analog.raw.length, 0);
  assert.ok(full.points.residuals.length > 0 && full.analog.raw.length > 0);
  assert.deepEqual(lean.points.data, full.points.data);
  assert.deepEqual(lean.analog.physical, full.analog.physical);
});

// the npm pack tarball make viewer wrote, installed offline (it has no
// dependency) into a new folder and used from there
test('the npm tarball installs and opens a file', { skip: !process.env.C3D_TARBALL && 'no C3D_TARBALL' }, async () => {
  const { mkdtempSync, writeFileSync, rmSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const dir = mkdtempSync(join(tmpdir(), 'c3d-npm-'));
  try {
    writeFileSync(join(dir, 'package.json'), '{"name":"t","version":"1.0.0","type":"module"}');
    execFileSync('npm', ['install', '--offline', '--no-audit', '--no-fund', process.env.C3D_TARBALL], { cwd: dir, stdio: 'ignore' });
    writeFileSync(join(dir, 't.mjs'), `import { open } from 'libc3d';\nimport { readFileSync } from 'node:fs';\n` +
      `const t = await open(readFileSync(process.argv[2]));\nconsole.log(JSON.stringify([t.info.frames, t.points.labels.length]));\n`);
    const out = JSON.parse(execFileSync('node', ['t.mjs', files[0]], { cwd: dir, encoding: 'utf8' }));
    const ref = JSON.parse(run(['info', '--json', '--no-warnings', files[0]]).out);
    assert.deepEqual(out, [ref.frames, ref.points]);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

// c3dtool view without -o: a new folder in $TMPDIR, the path on stdout,
// the trial's exact bytes inside the page; a file the library cannot
// read gives the error line and no page.
test('c3dtool view writes the trial into a temporary page', async () => {
  const { mkdtempSync, readdirSync: ls, rmSync, writeFileSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const dir = mkdtempSync(join(tmpdir(), 'c3d-view-'));
  try {
    const env = { ...process.env, TMPDIR: dir, C3D_NO_BROWSER: '1' };
    const out = execFileSync(tool, ['view', files[0], '--no-warnings'], { env, encoding: 'utf8' }).trim();
    assert.ok(out.startsWith(dir + '/c3dtool-view-') && out.endsWith('.html'), out);
    const page = readFileSync(out, 'latin1');
    const m = /<script id="c3d-trial" type="application\/x-c3d-base64" data-name="([^"]*)">([^<]*)<\/script>/.exec(page);
    assert.ok(m, 'the trial element');
    assert.equal(m[1], files[0].split('/').pop());
    assert.deepEqual(Buffer.from(m[2].replace(/\s+/g, ''), 'base64'), readFileSync(files[0]));
    // base64 padding: sizes of 3k + 1 and 3k + 2 bytes (bytes after the data are ignored by readers)
    for (const extra of [1, 2]) {
      const copy = join(dir, `pad${extra}.c3d`);
      const original = readFileSync(files[0]);
      const bytes = Buffer.concat([original, Buffer.alloc((3 - (original.length % 3)) % 3 + extra, 7)]);
      assert.equal(bytes.length % 3, extra);
      writeFileSync(copy, bytes);
      const html = join(dir, `pad${extra}.html`);
      execFileSync(tool, ['view', copy, '-o', html, '--no-warnings'], { env, stdio: 'pipe' });
      const b64 = /data-name="[^"]*">([^<]*)<\/script>/.exec(readFileSync(html, 'latin1'))[1];
      assert.deepEqual(Buffer.from(b64.replace(/\s+/g, ''), 'base64'), bytes, `${bytes.length} bytes`);
    }
    const bad = join(dir, 'not.c3d');
    writeFileSync(bad, Buffer.alloc(600));
    const before = ls(dir).length;
    assert.throws(() => execFileSync(tool, ['view', bad], { env, stdio: 'pipe' }), (e) => e.status === 1 && /c3dtool: /.test(String(e.stderr)));
    assert.equal(ls(dir).length, before, 'no page for a file that cannot be read');
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

// the TypeScript types: a typical use (test/types/use.ts) compiles under --strict
test('c3d.d.ts: a typed use compiles', async () => {
  const { fileURLToPath } = await import('node:url');
  const here = fileURLToPath(new URL('.', import.meta.url));
  const tsc = join(here, '..', 'node_modules', '.bin', 'tsc');
  const { existsSync } = await import('node:fs');
  if (!existsSync(tsc)) {
    console.log('SKIP: typescript not installed (make viewer runs npm ci)');
    return;
  }
  execFileSync(tsc, ['--noEmit', '--strict', '--target', 'es2020', '--module', 'nodenext',
    '--moduleResolution', 'nodenext', join(here, 'types', 'use.ts')], { stdio: 'pipe' });
});
