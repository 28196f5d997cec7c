// The viewer's speed in headless Chromium (SwiftShader WebGL): the time
// from navigation to the trial drawn, and playback frame rate.
//   node speed.mjs PAGE.html [SECONDS]          the trial inside the page
//   node speed.mjs PAGE.html SECONDS FILE.c3d   FILE through the file picker
// PAGE.html: c3dtool view of a trial (make_trial.py makes a 100 MB one),
// or the empty viewer (BUILD/viewer/index.html) with FILE.c3d.
import { pathToFileURL } from 'node:url';
import { launch } from '../test/browser.mjs';

const [html, seconds = '5', picked] = process.argv.slice(2);
const browser = await launch();
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  const t0 = Date.now();
  await page.goto(pathToFileURL(html).href, { waitUntil: 'load', timeout: 120000 });
  await page.waitForFunction(() => window.c3dViewer && window.c3dViewer.ready, { timeout: 120000, polling: 20 });
  let wall = Date.now() - t0;
  let pickerMs;
  if (picked) {
    const input = await page.$('#file-input');
    await page.evaluate(() => { window.c3dViewer.ready = false; window.c3dViewer.trial = null; });
    const t1 = Date.now();
    await input.uploadFile(picked);
    await page.waitForFunction(() => window.c3dViewer.trial && document.getElementById('c3d-state').textContent.length > 2, { timeout: 120000, polling: 20 });
    pickerMs = Date.now() - t1;
    wall = undefined;
  }
  const load = await page.evaluate(() => {
    const a = window.c3dViewer;
    return {
      navigation_to_ready_ms: performance.now(), parsed_ms: a.scriptStartMs,
      base64_ms: a.decodeMs, open_ms: a.openMs, open_and_draw_ms: a.loadMs,
      frames: a.trial.info.frames, points: a.trial.info.points, plates: a.trial.plates.length,
    };
  });
  // playback: frames shown per second of wall time while playing
  const play = await page.evaluate(async (ms) => {
    const a = window.c3dViewer;
    const before = a.frameTimes().length;
    document.getElementById('play').click();
    const start = performance.now();
    let ticks = 0;
    const gaps = [];
    let last = start;
    await new Promise((done) => {
      function f(now) {
        ticks++;
        gaps.push(now - last);
        last = now;
        if (now - start < ms) requestAnimationFrame(f); else done();
      }
      requestAnimationFrame(f);
    });
    document.getElementById('play').click();
    const elapsed = performance.now() - start;
    const times = a.frameTimes().slice(-(ticks));
    times.sort((x, y) => x - y);
    gaps.sort((x, y) => x - y);
    return {
      animation_frames: ticks, seconds: elapsed / 1000, fps: ticks / (elapsed / 1000),
      frames_drawn: a.frameTimes().length - before,
      draw_ms_median: times[Math.floor(times.length / 2)], draw_ms_p95: times[Math.floor(times.length * 0.95)],
      frame_gap_ms_median: gaps[Math.floor(gaps.length / 2)], frame_gap_ms_p95: gaps[Math.floor(gaps.length * 0.95)],
    };
  }, Number(seconds) * 1000);
  console.log(JSON.stringify({ page: html, picked, picker_to_drawn_ms: pickerMs, wall_goto_to_ready_ms: wall, ...load, ...play }, null, 1));
} finally {
  await browser.close();
}
