// Inlines the bundled script and style into the page template: one HTML
// file with no other file and no network request behind it.
//   node page.mjs TEMPLATE.html VIEWER.js VIEWER.css OUT.html
import { readFileSync, writeFileSync, existsSync } from 'node:fs';

const [template, script, style, out] = process.argv.slice(2);
const js = readFileSync(script, 'utf8').replace(/<\/(script)/gi, '<\\/$1');
const css = existsSync(style) ? readFileSync(style, 'utf8') : '';
const page = readFileSync(template, 'utf8')
  .replace('/*@STYLE@*/', () => css.replace(/<\/(style)/gi, '<\\/$1'))
  .replace('/*@SCRIPT@*/', () => js);
writeFileSync(out, page);
