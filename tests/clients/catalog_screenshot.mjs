// The README's picture of `md2tool catalog`: a catalog of the sample model, the sample player
// (with a stray copy), a player whose weapon has no skin and a file cut short, its index.html opened in Debian's headless chromium (file://, no server) and saved
// as a PNG 1200 pixels wide (the table's width).
//   node catalog_screenshot.mjs NODE_MODULES MD2TOOL OUT.png
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { execFileSync } from 'node:child_process';
import { pathToFileURL } from 'node:url';

const [nodeModules, md2toolArg, outArg] = process.argv.slice(2);
if (!outArg) {
  console.error('usage: node catalog_screenshot.mjs NODE_MODULES MD2TOOL OUT.png');
  process.exit(1);
}
const puppeteer = createRequire(path.join(path.resolve(nodeModules), 'x.js'))('puppeteer-core');
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'md2-catalog-shot-'));
try {
  const run = (...args) => execFileSync(path.resolve(md2toolArg), args, { cwd: work, stdio: ['ignore', 'pipe', 'pipe'] });
  run('make-sample', '-q', '-o', 'sample');
  run('make-sample', '--player', '-q', '-o', 'sample');
  // What a real folder holds: a stray copy in a player folder (a note), a player whose weapon has
  // no skin (the software renderers draw nothing of it) and a file cut short (an error).
  const at = (f) => path.join(work, 'sample', f);
  fs.copyFileSync(at('players/robot/tris.md2'), at('players/robot/tris (1).md2'));
  fs.cpSync(at('players/robot'), at('players/bare'), { recursive: true });
  fs.rmSync(at('players/bare/tris (1).md2'));
  const weapon = fs.readFileSync(at('players/bare/weapon.md2'));
  weapon.writeInt32LE(0, 20);  // num_skins
  fs.writeFileSync(at('players/bare/weapon.md2'), weapon);
  fs.writeFileSync(at('cut.md2'), fs.readFileSync(at('sample.md2')).subarray(0, 100));
  run('catalog', '-q', '-o', 'site', ...['sample.md2', 'players/robot', 'players/bare', 'cut.md2'].map(at));
  const browser = await puppeteer.launch({ executablePath: '/usr/bin/chromium', headless: true,
                                           args: ['--no-sandbox', '--headless=new'] });
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 360 });
  await page.goto(pathToFileURL(path.join(work, 'site', 'index.html')).href, { waitUntil: 'load' });
  await page.evaluate(() => Promise.all(Array.from(document.images).map((i) => i.decode().catch(() => {}))));
  fs.mkdirSync(path.dirname(path.resolve(outArg)), { recursive: true });
  await page.screenshot({ path: path.resolve(outArg), type: 'png', fullPage: true });
  await browser.close();
  console.log(`wrote ${outArg}`);
} finally {
  fs.rmSync(work, { recursive: true, force: true });
}
