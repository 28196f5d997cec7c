// The viewer page: opens a C3D file (the one c3dtool view put inside the
// page, or one the user drops or picks; read here, never uploaded) with
// libc3d compiled to WebAssembly, and shows it.
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { init } from '../js/c3d.js';
import { Scene } from './scene.js';
import { Charts } from './charts.js';
import { fillSummary, fillParameters, fillDiagnostics } from './panels.js';
import { PLUG_IN_GAIT, resolveLinks, parseLinkList } from './sticks.js';

const $ = (id) => document.getElementById(id);

const app = {
  trial: null, name: '', index: 0, playing: false, speed: 1, timeBase: 'capture',
  view: { visible: [], selected: -1, links: [], showSticks: true, showForces: true, trailed: [], trailLength: 20 },
  openMs: 0,
};
window.c3dViewer = app;
app.scriptStartMs = performance.now(); // the page parsed (the trial's text with it)

function status(text) { $('status').textContent = text; }

function fail(err) {
  status(`error: ${err.message || err}`);
  console.warn('c3d viewer:', err);
}

function base64ToBytes(text) {
  // fromBase64 skips the line breaks itself; atob needs them removed
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(text);
  const bin = atob(text.replace(/\s+/g, ''));
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

async function openBytes(bytes, name) {
  const lib = await init();
  const t0 = performance.now();
  const trial = lib.open(bytes, { forces: 'point', residuals: false, analogRaw: false });
  app.openMs = performance.now() - t0;
  show(trial, name);
  app.loadMs = performance.now() - t0;
  status(`opened in ${app.openMs.toFixed(0)} ms`);
}

function show(trial, name) {
  app.trial = trial;
  app.name = name;
  $('file-name').textContent = name;
  $('drop-hint').hidden = true;
  const n = trial.info.points;
  // model outputs (angles, forces, ...) hidden by default: they are not positions
  app.view.visible = trial.points.kinds.map((k) => k === 'marker');
  app.view.selected = -1;
  app.view.trailed = [];
  app.view.links = resolveLinks(trial.points.labels, PLUG_IN_GAIT);
  app.scene.load(trial, app.view);
  fillSummary($('summary'), trial, name);
  fillParameters($('params'), trial);
  fillDiagnostics($('diagnostics'), $('diag-count'), trial);
  // what the library repaired is shown, not hidden in a closed panel
  $('diagnostics').parentElement.open = trial.diagnostics.length > 0;
  fillDisplay(trial);
  setupTimebar(trial);
  app.charts.load(trial);
  const firstMarker = trial.points.kinds.indexOf('marker');
  app.charts.add(firstMarker >= 0 ? `p${firstMarker}` : undefined);
  app.index = 0;
  app.pointsShown = n;
  setFrame(frameFromHash() ?? 0);
  drawPlateNumbers();
}

function frameFromHash() {
  const m = /(?:^#|&)frame=(-?\d+)/.exec(location.hash);
  if (!m || !app.trial) return null;
  return Number(m[1]) - app.trial.info.firstFrame;
}

// c3dtool's two time bases: capture (frame n at (n - 1) / rate, the
// default) or trial (0 at the first frame)
function origin() {
  return app.timeBase === 'trial' ? app.trial.timeOrigin.trial : app.trial.timeOrigin.capture;
}

function timeOf(index) {
  return origin() + index / app.trial.info.pointRate;
}

function writeState() {
  const t = app.trial;
  const state = {
    frames: t.info.frames, first_frame: t.info.firstFrame, points: t.info.points,
    labels: t.points.labels, plates: t.info.forcePlates, events: t.events.length,
    frame: t.info.firstFrame + app.index,
  };
  $('c3d-state').textContent = JSON.stringify(state);
}

function setFrame(index) {
  const t = app.trial;
  if (!t) return;
  const frames = t.info.frames;
  app.index = Math.min(Math.max(0, Math.round(index)), Math.max(0, frames - 1));
  if (frames > 0) app.scene.setFrame(app.index, app.view);
  else app.scene.render();
  $('scrub').value = String(app.index);
  const time = timeOf(app.index);
  $('frame-label').textContent = `frame ${t.info.firstFrame + app.index} (${t.info.firstFrame}–${t.info.lastFrame})  t = ${time.toFixed(3)} s`;
  app.charts.setTime(time);
  drawSelectedLabel();
  writeState();
}

// The clicked marker's label, kept beside it while the frames change.
function drawSelectedLabel() {
  const tag = $('selected-label');
  const t = app.trial, i = app.view.selected;
  const o = (app.index * t.info.points + i) * 3;
  const d = t.points.data;
  const xy = i >= 0 && !Number.isNaN(d[o]) ? app.scene.project(d[o], d[o + 1], d[o + 2]) : null;
  tag.hidden = !xy;
  if (!xy) return;
  tag.textContent = t.points.labels[i];
  tag.style.left = `${xy[0] + 10}px`;
  tag.style.top = `${xy[1] - 18}px`;
}

// ---- time bar ----

function eventColour(e) {
  const c = e.context.toLowerCase();
  if (c.startsWith('r')) return '#51cf66';
  if (c.startsWith('l')) return '#ff6b6b';
  return '#cccccc';
}

function setupTimebar(trial) {
  const scrub = $('scrub');
  scrub.max = String(Math.max(0, trial.info.frames - 1));
  const jump = $('event-jump');
  jump.replaceChildren(new Option('jump to event…', ''));
  trial.events.forEach((e, k) => {
    jump.add(new Option(`${e.context ? e.context + ' ' : ''}${e.label} — frame ${e.frame}`, String(k)));
  });
  drawEvents();
}

function eventIndex(e) { return e.frame - app.trial.info.firstFrame; }

function drawEvents() {
  const canvas = $('timebar-events');
  const t = app.trial;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  canvas.width = w;
  canvas.height = h;
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, w, h);
  if (!t || t.info.frames < 2) return;
  const span = t.info.frames - 1;
  ctx.font = '10px sans-serif';
  // labels in two rows when a neighbour's label would overlap
  const ends = [-Infinity, -Infinity];
  const order = t.events.map((e, k) => [8 + (eventIndex(e) / span) * (w - 16), k]).sort((a, b) => a[0] - b[0]);
  app.eventMarks = order.map(([x, k]) => {
    const e = t.events[k];
    ctx.fillStyle = eventColour(e);
    ctx.fillRect(x - 1, 0, 2, h);
    const label = (e.context ? e.context[0] + ' ' : '') + e.label;
    const row = ends[0] < x ? 0 : ends[1] < x ? 1 : 0;
    ctx.fillText(label, x + 3, row === 0 ? 8 : h - 1);
    ends[row] = x + 3 + ctx.measureText(label).width + 4;
    return { x, e };
  });
}

function onEventsClick(ev) {
  const near = (app.eventMarks || []).filter((m) => Math.abs(m.x - ev.offsetX) < 6);
  if (near.length) setFrame(eventIndex(near[0].e));
}

// ---- display options ----

function checkbox(label, checked, onChange) {
  const l = document.createElement('label');
  const c = document.createElement('input');
  c.type = 'checkbox';
  c.checked = checked;
  c.onchange = () => onChange(c.checked);
  l.append(c, ' ', label);
  return l;
}

function fillDisplay(trial) {
  const box = $('display');
  box.replaceChildren();
  const redraw = () => setFrame(app.index);
  const kinds = [...new Set(trial.points.kinds)];
  for (const kind of kinds) {
    box.append(checkbox(`show ${kind} points`, kind === 'marker', (on) => {
      trial.points.kinds.forEach((k, i) => { if (k === kind) app.view.visible[i] = on; });
      redraw();
    }));
  }
  box.append(checkbox(`sticks (Plug-in Gait: ${app.view.links.length} links found)`, app.view.showSticks, (on) => {
    app.view.showSticks = on;
    redraw();
  }));
  const links = document.createElement('textarea');
  links.placeholder = 'your links: LASI-RASI, LKNE-LANK, …';
  links.rows = 2;
  links.style.width = '100%';
  links.onchange = () => {
    const pairs = parseLinkList(links.value);
    app.view.links = resolveLinks(trial.points.labels, pairs.length ? pairs : PLUG_IN_GAIT);
    redraw();
  };
  box.append(links);
  box.append(checkbox('force arrows', app.view.showForces, (on) => { app.view.showForces = on; redraw(); }));
  const trail = document.createElement('label');
  const len = document.createElement('input');
  len.type = 'number';
  len.min = '1';
  len.value = String(app.view.trailLength);
  len.style.width = '5em';
  len.onchange = () => { app.view.trailLength = Math.max(1, Number(len.value) || 1); redraw(); };
  trail.append('trails ± ', len, ' frames for the points ticked:');
  box.append(trail);
  const list = document.createElement('div');
  list.className = 'list';
  trial.points.labels.forEach((label, i) => {
    list.append(checkbox(`${label} (${trial.points.kinds[i]})`, false, (on) => {
      app.view.trailed = on ? [...app.view.trailed, i] : app.view.trailed.filter((k) => k !== i);
      redraw();
    }));
  });
  box.append(list);
}

// ---- playback ----

function togglePlay() {
  app.playing = !app.playing;
  $('play').innerHTML = app.playing ? '&#10074;&#10074;' : '&#9654;';
  if (app.playing) {
    app.last = performance.now();
    app.position = app.index;
    app.shown = 0;
    app.shownSince = app.last;
    requestAnimationFrame(tick);
  }
}

function tick(now) {
  if (!app.playing || !app.trial) return;
  const t = app.trial;
  app.position += ((now - app.last) / 1000) * t.info.pointRate * app.speed;
  app.last = now;
  if (app.position > t.info.frames - 1) app.position = 0;
  setFrame(Math.floor(app.position));
  // the drawing rate, once a second
  app.shown++;
  if (now - app.shownSince >= 1000) {
    status(`playing: ${(app.shown * 1000 / (now - app.shownSince)).toFixed(0)} frames/s drawn`);
    app.shown = 0;
    app.shownSince = now;
  }
  requestAnimationFrame(tick);
}

// ---- hover and click labels ----

function onPointer(ev, click) {
  if (!app.trial) return;
  const rect = ev.currentTarget.getBoundingClientRect();
  const x = ev.clientX - rect.left, y = ev.clientY - rect.top;
  const i = app.scene.pick(x, y);
  const tip = $('tooltip');
  if (i >= 0) {
    tip.hidden = false;
    tip.textContent = `${app.trial.points.labels[i]} (${app.trial.points.kinds[i]})`;
    tip.style.left = `${x + 12}px`;
    tip.style.top = `${y + 8}px`;
  } else {
    tip.hidden = true;
  }
  if (click) {
    app.view.selected = i;
    app.scene.highlight(i);
    // the first chart follows the clicked point
    const first = app.charts.charts[0];
    if (i >= 0 && first) {
      first.select.value = `p${i}`;
      app.charts.show(first, first.select.value);
    }
    setFrame(app.index);
  }
}

// Plate numbers drawn over the canvas at the plates' centres.
function drawPlateNumbers() {
  const box = $('overlay-labels');
  const t = app.trial;
  if (!t) return;
  const spans = t.plates.filter((p) => p.centre).map((p) => {
    const s = document.createElement('span');
    const xy = app.scene.project(...p.centre);
    if (!xy) return s;
    s.textContent = String(p.plate);
    s.style.left = `${xy[0]}px`;
    s.style.top = `${xy[1]}px`;
    return s;
  });
  box.replaceChildren(...spans);
}

// ---- start ----

function wire() {
  app.scene = new Scene($('scene'));
  app.scene.onCamera = () => { drawPlateNumbers(); if (app.trial) drawSelectedLabel(); };
  app.charts = new Charts($('chart-list'), (time) => {
    setFrame((time - origin()) * app.trial.info.pointRate);
  }, () => origin());
  $('time-base').onchange = (e) => {
    app.timeBase = e.target.value;
    if (!app.trial) return;
    app.charts.redrawAll();
    setFrame(app.index);
  };
  $('scrub').oninput = (e) => setFrame(Number(e.target.value));
  $('play').onclick = togglePlay;
  $('step-back').onclick = () => setFrame(app.index - 1);
  $('step-fwd').onclick = () => setFrame(app.index + 1);
  $('speed').onchange = (e) => { app.speed = Number(e.target.value); };
  $('event-jump').onchange = (e) => {
    const ev = app.trial?.events[Number(e.target.value)];
    if (ev) setFrame(eventIndex(ev));
  };
  $('timebar-events').onclick = onEventsClick;
  $('add-chart').onclick = () => app.charts.add();
  const canvas = $('scene');
  canvas.addEventListener('pointermove', (e) => onPointer(e, false));
  canvas.addEventListener('click', (e) => onPointer(e, true));
  window.addEventListener('hashchange', () => { const f = frameFromHash(); if (f !== null) setFrame(f); });
  window.addEventListener('resize', drawEvents);
  document.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'INPUT' || e.target.tagName === 'TEXTAREA' || e.target.tagName === 'SELECT') return;
    if (e.key === ' ') { e.preventDefault(); togglePlay(); }
    if (e.key === 'ArrowLeft') setFrame(app.index - 1);
    if (e.key === 'ArrowRight') setFrame(app.index + 1);
    if (e.key === 'Home') setFrame(0);
    if (e.key === 'End' && app.trial) setFrame(app.trial.info.frames - 1);
  });
  $('file-input').onchange = (e) => {
    const file = e.target.files[0];
    if (file) file.arrayBuffer().then((b) => openBytes(new Uint8Array(b), file.name)).catch(fail);
  };
  const view = $('view');
  view.addEventListener('dragover', (e) => { e.preventDefault(); view.classList.add('dragging'); });
  view.addEventListener('dragleave', () => view.classList.remove('dragging'));
  view.addEventListener('drop', (e) => {
    e.preventDefault();
    view.classList.remove('dragging');
    const file = e.dataTransfer.files[0];
    if (file) file.arrayBuffer().then((b) => openBytes(new Uint8Array(b), file.name)).catch(fail);
  });
}

// Test and measurement hooks (read by viewer/test/*.mjs).
app.viewProjection = () => app.scene.viewProjection();
app.setFrame = (i) => setFrame(i);
app.frameTimes = () => app.scene.frameTimes.slice();

async function main() {
  const loading = init(); // the module compiles off the main thread meanwhile
  wire();
  const embedded = $('c3d-trial');
  const text = embedded ? embedded.textContent : '';
  if (text.trim()) {
    status('opening…');
    const t0 = performance.now();
    const bytes = base64ToBytes(text);
    app.decodeMs = performance.now() - t0;
    embedded.textContent = ''; // the base64 text is no longer needed
    await openBytes(bytes, embedded.dataset.name || 'trial.c3d');
  } else {
    await loading;
    status('ready');
  }
  app.ready = true;
}

main().catch(fail);
