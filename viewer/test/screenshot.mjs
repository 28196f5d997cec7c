// A PNG of a viewer page (docs/img): node screenshot.mjs PAGE.html OUT.png [FRAME] [WIDTH HEIGHT]
import { pathToFileURL } from 'node:url';
import { launch } from './browser.mjs';

const [html, out, frame, width = '1100', height = '700'] = process.argv.slice(2);
const browser = await launch();
try {
  const page = await browser.newPage();
  await page.setViewport({ width: Number(width), height: Number(height) });
  await page.goto(pathToFileURL(html).href + (frame ? `#frame=${frame}` : ''), { waitUntil: 'load' });
  await page.waitForFunction(() => window.c3dViewer && window.c3dViewer.ready, { timeout: 60000 });
  await new Promise((r) => setTimeout(r, 300));
  await page.screenshot({ path: out });
} finally {
  await browser.close();
}
