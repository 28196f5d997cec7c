// A PNG of a viewer page (docs/img): node screenshot.mjs PAGE.html OUT.png [FRAME] [WIDTH HEIGHT]
// C3D_SHOT_CHARTS=id,id,... adds charts first (ids of viewer/src/charts.js: p0, a3, f1force);
// C3D_SHOT_SELECT=LABEL selects that point (as a click on it).
import { pathToFileURL } from 'node:url';
import { launch } from './browser.mjs';

const [html, out, frame, width = '1100', height = '700'] = process.argv.slice(2);
const browser = await launch();
try {
  const page = await browser.newPage();
  await page.setViewport({ width: Number(width), height: Number(height) });
  await page.goto(pathToFileURL(html).href + (frame ? `#frame=${frame}` : ''), { waitUntil: 'load' });
  await page.waitForFunction(() => window.c3dViewer && window.c3dViewer.ready, { timeout: 60000 });
  const charts = (process.env.C3D_SHOT_CHARTS || '').split(',').filter(Boolean);
  await page.evaluate((ids) => { for (const id of ids) window.c3dViewer.charts.add(id); }, charts);
  await page.evaluate((label) => {
    const a = window.c3dViewer;
    const i = label ? a.trial.points.labels.indexOf(label) : -1;
    if (i < 0) return;
    a.view.selected = i;
    a.scene.highlight(i);
    a.setFrame(a.index);
  }, process.env.C3D_SHOT_SELECT || '');
  await new Promise((r) => setTimeout(r, 300));
  await page.screenshot({ path: out });
} finally {
  await browser.close();
}
