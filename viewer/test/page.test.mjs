// c3dtool view's page in headless Chromium (SwiftShader WebGL), for
// several sample files: the c3d-state summary against c3dtool info and
// points, marker pixels drawn where c3dtool's coordinates project with
// the page's camera, #frame=N honoured, no network request and no
// console error.
//   C3DTOOL=build/c3dtool C3D_SAMPLES=../shared/c3d-samples \
//   CHROMIUM=/usr/bin/chromium node --test viewer/test/page.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { pathToFileURL } from 'node:url';
import { launch } from './browser.mjs';

const tool = process.env.C3DTOOL;
const samples = process.env.C3D_SAMPLES;

// [sample file, frame to show (file numbering; null: the middle frame)]
const TRIALS = [
  ['sample_01/Eb015pi.c3d', 137],        // Z up, 2 plates, header events
  ['sample_03/gait-pig.c3d', null],      // Plug-in Gait, model outputs, EVENT group
  ['sample_02/sgi_real.c3d', 20],        // big-endian floats
  ['sample_13/Dance.c3d', null],         // Y up (POINT:Y_SCREEN), no plates
  ['sample_10/TYPE-4.C3D', null],        // type-4 plates
];

function c3dtool(args) {
  return execFileSync(tool, args, { encoding: 'utf8', maxBuffer: 1 << 28, env: { ...process.env, C3D_NO_BROWSER: '1' } });
}

function csvRows(text) {
  return text.trimEnd().split('\n').map((l) => l.split(','));
}

let browser, work;
before(async () => {
  work = mkdtempSync(join(tmpdir(), 'c3d-viewer-test-'));
  browser = await launch();
});
after(async () => {
  await browser?.close();
  if (work) rmSync(work, { recursive: true, force: true });
});

// Opens the page and collects requests, console errors and page errors.
async function openPage(html, frame) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 800 });
  const seen = { requests: [], errors: [] };
  page.on('request', (r) => seen.requests.push(r.url()));
  page.on('console', (m) => { if (m.type() === 'error') seen.errors.push(m.text()); });
  page.on('pageerror', (e) => seen.errors.push(String(e)));
  const url = pathToFileURL(html).href + (frame !== null ? `#frame=${frame}` : '');
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.c3dViewer && window.c3dViewer.ready, { timeout: 60000 });
  return { page, seen, url };
}

function project(vp, w, h, p) {
  const [x, y, z] = p;
  const cx = vp[0] * x + vp[4] * y + vp[8] * z + vp[12];
  const cy = vp[1] * x + vp[5] * y + vp[9] * z + vp[13];
  const cw = vp[3] * x + vp[7] * y + vp[11] * z + vp[15];
  if (!(cw > 0)) return null;
  return [((cx / cw + 1) / 2) * w, ((1 - cy / cw) / 2) * h];
}

for (const [rel, wanted] of TRIALS) {
  const path = join(samples, rel);
  test(rel, { skip: !existsSync(path) && `${path} absent` }, async () => {
    const info = JSON.parse(c3dtool(['info', '--json', '--no-warnings', path]));
    const html = join(work, rel.replace(/\//g, '_') + '.html');
    c3dtool(['view', path, '-o', html, '--no-warnings']);
    const frame = wanted ?? info.first_frame + Math.floor(info.frames / 2);
    const { page, seen, url } = await openPage(html, frame);

    // the summary element against c3dtool info and points' header
    const state = JSON.parse(await page.$eval('#c3d-state', (e) => e.textContent));
    const head = csvRows(c3dtool(['points', path, '--frames', String(frame), '--no-warnings']));
    const labels = head[0].slice(2).filter((_, k) => k % 3 === 0).map((h) => h.slice(0, -2));
    assert.equal(state.frames, info.frames);
    assert.equal(state.first_frame, info.first_frame);
    assert.equal(state.points, info.points);
    assert.equal(state.plates, info.force_plates);
    assert.equal(state.events, info.events);
    assert.deepEqual(state.labels, labels);
    assert.equal(state.frame, frame, '#frame=N shows frame N');

    // marker pixels: c3dtool's coordinates of that frame through the page's camera
    const markers = csvRows(c3dtool(['points', path, '--frames', String(frame), '--kind', 'marker', '--no-warnings']));
    const row = markers[1].slice(2);
    const xyz = [];
    for (let k = 0; k + 2 < row.length; k += 3) {
      if (row[k] !== '') xyz.push([Number(row[k]), Number(row[k + 1]), Number(row[k + 2])]);
    }
    const probe = await page.evaluate(() => {
      const c = document.querySelector('#scene canvas');
      return { vp: window.c3dViewer.viewProjection(), w: c.clientWidth, h: c.clientHeight };
    });
    const at = xyz.map((p) => project(probe.vp, probe.w, probe.h, p))
      .filter((q) => q && q[0] >= 2 && q[1] >= 2 && q[0] < probe.w - 2 && q[1] < probe.h - 2)
      .map((q) => [Math.round(q[0]), Math.round(q[1])]);
    assert.ok(at.length >= Math.min(3, xyz.length), `${at.length} of ${xyz.length} markers in view`);
    const pixels = await page.evaluate((points) => {
      const c = document.querySelector('#scene canvas');
      const off = document.createElement('canvas');
      off.width = c.width;
      off.height = c.height;
      const ctx = off.getContext('2d');
      window.c3dViewer.scene.render(); // the drawing buffer is kept only until composited
      ctx.drawImage(c, 0, 0);
      const sx = c.width / c.clientWidth, sy = c.height / c.clientHeight;
      return points.map(([x, y]) => Array.from(ctx.getImageData(Math.floor(x * sx), Math.floor(y * sy), 1, 1).data));
    }, at);
    // the marker colour of viewer/src/scene.js (unlit), #ff8c1a
    const isMarker = ([r, g, b]) => Math.abs(r - 0xff) < 40 && Math.abs(g - 0x8c) < 40 && Math.abs(b - 0x1a) < 40;
    const hits = pixels.filter(isMarker).length;
    assert.ok(hits >= 0.8 * at.length, `marker colour at ${hits} of ${at.length} projected markers (${JSON.stringify(pixels.slice(0, 5))})`);
    // and not everywhere: a corner of the view is background
    const corner = await page.evaluate(() => {
      const c = document.querySelector('#scene canvas');
      const off = document.createElement('canvas');
      off.width = c.width;
      off.height = c.height;
      const ctx = off.getContext('2d');
      window.c3dViewer.scene.render(); // the drawing buffer is kept only until composited
      ctx.drawImage(c, 0, 0);
      return Array.from(ctx.getImageData(1, 1, 1, 1).data);
    });
    assert.ok(!isMarker(corner), `background at the corner: ${corner}`);

    // the chart's time cursor at the frame's capture time ((n - 1) / rate, c3dtool's base)
    const cursor = await page.evaluate((t) => {
      const ch = window.c3dViewer.charts.charts[0];
      if (!ch) return null;
      return { x: ch.cursor.getBoundingClientRect().left - ch.plot.over.getBoundingClientRect().left, want: ch.plot.valToPos(t, 'x') };
    }, (frame - 1) / info.point_rate);
    assert.ok(cursor, 'a chart is shown');
    assert.ok(Math.abs(cursor.x - cursor.want) < 1.5, `chart cursor at ${cursor.x}px, the frame's time at ${cursor.want}px`);

    // the state follows the frame
    await page.evaluate(() => window.c3dViewer.setFrame(0));
    const moved = JSON.parse(await page.$eval('#c3d-state', (e) => e.textContent));
    assert.equal(moved.frame, info.first_frame);

    const foreign = seen.requests.filter((u) => u !== url && u !== url.split('#')[0] && !u.startsWith('data:') && !u.startsWith('blob:'));
    assert.deepEqual(foreign, [], 'no request beyond the page itself');
    assert.deepEqual(seen.errors, [], 'no console error');
    await page.close();
  });
}

// the page opens another file from its file picker (read locally)
test('the file picker opens another trial', { skip: !existsSync(join(samples, 'sample_01/Eb015pi.c3d')) && 'samples absent' }, async () => {
  const first = join(samples, 'sample_01/Eb015pi.c3d');
  const second = join(samples, 'sample_03/gait-pig.c3d');
  const html = join(work, 'picker.html');
  c3dtool(['view', first, '-o', html, '--no-warnings']);
  const { page, seen, url } = await openPage(html, null);
  const input = await page.$('#file-input');
  await input.uploadFile(second);
  await page.waitForFunction(() => document.getElementById('file-name').textContent === 'gait-pig.c3d', { timeout: 60000 });
  const state = JSON.parse(await page.$eval('#c3d-state', (e) => e.textContent));
  const info = JSON.parse(c3dtool(['info', '--json', '--no-warnings', second]));
  assert.deepEqual([state.frames, state.points, state.plates, state.events, state.frame],
    [info.frames, info.points, info.force_plates, info.events, info.first_frame]);
  assert.deepEqual(seen.requests.filter((u) => !u.startsWith(url.split('#')[0]) && !u.startsWith('data:') && !u.startsWith('blob:')), []);
  assert.deepEqual(seen.errors, []);
  await page.close();
});

// the npm package's c3d.browser.js as a <script type="module"> in a blank
// page: the same values as c3dtool
test('c3d.browser.js opens a file in the browser', { skip: !existsSync(join(samples, 'sample_01/Eb015pi.c3d')) && 'samples absent' }, async () => {
  const { readFileSync } = await import('node:fs');
  const path = join(samples, 'sample_01/Eb015pi.c3d');
  const lib = readFileSync(join(process.env.C3D_VIEWER_DIR, 'package', 'c3d.browser.js'), 'utf8');
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.setContent('<!DOCTYPE html><title>t</title>');
  await page.addScriptTag({ type: 'module', content: `${lib}\nwindow.c3dOpen = open;` });
  await page.waitForFunction(() => typeof window.c3dOpen === 'function');
  const got = await page.evaluate(async (bytes) => {
    const t = await window.c3dOpen(new Uint8Array(bytes));
    return { frames: t.info.frames, labels: t.points.labels, first: Array.from(t.points.data.slice(0, 3)) };
  }, Array.from(readFileSync(path)));
  const rows = csvRows(c3dtool(['points', path, '--frames', '1', '--no-warnings']));
  const info = JSON.parse(c3dtool(['info', '--json', '--no-warnings', path]));
  assert.equal(got.frames, info.frames);
  assert.deepEqual(got.labels, rows[0].slice(2).filter((_, k) => k % 3 === 0).map((h) => h.slice(0, -2)));
  got.first.forEach((v, a) => assert.ok(Math.fround(v) === Math.fround(Number(rows[1][2 + a])), `${v} vs ${rows[1][2 + a]}`));
  assert.deepEqual(errors, []);
  await page.close();
});

// capture and trial time on a file whose first frame is not 1: the label
// and the chart's cursor follow the base chosen
test('time bases on gait-pig-nz.c3d (first frame 300)', { skip: !existsSync(join(samples, 'sample_03/gait-pig-nz.c3d')) && 'samples absent' }, async () => {
  const path = join(samples, 'sample_03/gait-pig-nz.c3d');
  const info = JSON.parse(c3dtool(['info', '--json', '--no-warnings', path]));
  const html = join(work, 'nz.html');
  c3dtool(['view', path, '-o', html, '--no-warnings']);
  const frame = info.first_frame + 50;
  const { page, seen } = await openPage(html, frame);
  const where = () => page.evaluate(() => {
    const ch = window.c3dViewer.charts.charts[0];
    return { label: document.getElementById('frame-label').textContent,
      x: ch.cursor.getBoundingClientRect().left - ch.plot.over.getBoundingClientRect().left,
      xmin: ch.plot.scales.x.min };
  });
  const expected = async (t) => page.evaluate((v) => window.c3dViewer.charts.charts[0].plot.valToPos(v, 'x'), t);
  const capture = (frame - 1) / info.point_rate, trial = (frame - info.first_frame) / info.point_rate;
  let w = await where();
  assert.ok(w.label.includes(`t = ${capture.toFixed(3)} s`), w.label);
  assert.ok(Math.abs(w.x - await expected(capture)) < 1.5);
  await page.select('#time-base', 'trial');
  w = await where();
  assert.ok(w.label.includes(`t = ${trial.toFixed(3)} s`), w.label);
  assert.ok(Math.abs(w.xmin) < 1e-9, `trial time starts at 0, not ${w.xmin}`);
  assert.ok(Math.abs(w.x - await expected(trial)) < 1.5);
  assert.deepEqual(seen.errors, []);
  await page.close();
});

// hover and click on a marker: its label (c3dtool's) in the tooltip and
// beside it, and the first chart shows it
test('a click on a marker selects it', { skip: !existsSync(join(samples, 'sample_03/gait-pig.c3d')) && 'samples absent' }, async () => {
  const path = join(samples, 'sample_03/gait-pig.c3d');
  const html = join(work, 'click.html');
  c3dtool(['view', path, '-o', html, '--no-warnings']);
  const frame = 60;
  const { page, seen } = await openPage(html, frame);
  const rows = csvRows(c3dtool(['points', path, '--frames', String(frame), '--kind', 'marker', '--no-warnings']));
  const probe = await page.evaluate(() => {
    const c = document.querySelector('#scene canvas');
    const r = c.getBoundingClientRect();
    return { vp: window.c3dViewer.viewProjection(), w: c.clientWidth, h: c.clientHeight, left: r.left, top: r.top };
  });
  // the marker farthest (on screen) from every other one
  const marks = [];
  for (let k = 2; k + 2 < rows[1].length; k += 3) {
    if (rows[1][k] === '') continue;
    const q = project(probe.vp, probe.w, probe.h, [Number(rows[1][k]), Number(rows[1][k + 1]), Number(rows[1][k + 2])]);
    if (q) marks.push({ label: rows[0][k].slice(0, -2), q });
  }
  let best = null, bestGap = -1;
  for (const m of marks) {
    const gap = Math.min(...marks.filter((o) => o !== m).map((o) => Math.hypot(o.q[0] - m.q[0], o.q[1] - m.q[1])));
    if (gap > bestGap) { best = m; bestGap = gap; }
  }
  assert.ok(best && bestGap > 6, `a marker alone on screen (${bestGap} px)`);
  await page.mouse.move(probe.left + best.q[0], probe.top + best.q[1]);
  const tip = await page.$eval('#tooltip', (e) => (e.hidden ? '' : e.textContent));
  assert.ok(tip.startsWith(best.label + ' '), `tooltip ${tip}, wanted ${best.label}`);
  await page.mouse.click(probe.left + best.q[0], probe.top + best.q[1]);
  const got = await page.evaluate(() => {
    const ch = window.c3dViewer.charts.charts[0];
    return { label: document.getElementById('selected-label').textContent, chart: ch.select.selectedOptions[0].textContent };
  });
  assert.equal(got.label, best.label);
  assert.ok(got.chart.startsWith(best.label + ' '), got.chart);
  assert.deepEqual(seen.errors, []);
  await page.close();
});
