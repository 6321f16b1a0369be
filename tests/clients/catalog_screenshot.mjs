// The README's picture of `md2tool catalog`: a catalog of the sample model and the sample
// player, its index.html opened in Debian's headless chromium (file://, no server) and saved
// as a PNG 1100 pixels wide (the table's width).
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
  const run = (...args) => execFileSync(path.resolve(md2toolArg), args, { cwd: work, stdio: ['ignore', 'pipe', 'inherit'] });
  run('make-sample', '-q', '-o', 'sample');
  run('make-sample', '--player', '-q', '-o', 'sample');
  run('catalog', '-q', '-o', 'site', 'sample/sample.md2', 'sample/players/robot');
  const browser = await puppeteer.launch({ executablePath: '/usr/bin/chromium', headless: true,
                                           args: ['--no-sandbox', '--headless=new'] });
  const page = await browser.newPage();
  await page.setViewport({ width: 1100, height: 360 });
  await page.goto(pathToFileURL(path.join(work, 'site', 'index.html')).href, { waitUntil: 'load' });
  await page.evaluate(() => Promise.all(Array.from(document.images).map((i) => i.decode().catch(() => {}))));
  fs.mkdirSync(path.dirname(path.resolve(outArg)), { recursive: true });
  await page.screenshot({ path: path.resolve(outArg), type: 'png', fullPage: true });
  await browser.close();
  console.log(`wrote ${outArg}`);
} finally {
  fs.rmSync(work, { recursive: true, force: true });
}
