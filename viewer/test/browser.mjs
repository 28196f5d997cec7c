// Headless Chromium for the page tests and measurements: Debian's
// chromium ($CHROMIUM), WebGL through SwiftShader (no GPU needed).
import puppeteer from 'puppeteer-core';

export function launch() {
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: [
      '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--ignore-gpu-blocklist', '--no-first-run', '--no-default-browser-check',
      '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--allow-file-access-from-files',
      ...(process.env.C3D_BROWSER_FLAGS ? process.env.C3D_BROWSER_FLAGS.split(' ') : []),
    ],
  });
}
