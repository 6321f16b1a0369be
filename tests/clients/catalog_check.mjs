// md2tool catalog in a real browser: builds a catalog of the sample, the sample player, a broken
// MD2 and a small PAK holding a model whose names are markup, then opens index.html and model
// pages in Debian's chromium through puppeteer-core (file:// URLs, no server) and checks from
// the page itself: images decoded, no console error, one row per model with its verdicts,
// sorting and filtering, every link and source resolves to a file that exists, hostile names
// shown as text and never run, the readme shown. A second catalog with --viewer (three from
// NODE_MODULES) checks the 3D view in SwiftShader's WebGL: the canvas draws the model, a skin
// variant changes its pixels, a clip plays, and no request leaves the site.
//   node catalog_check.mjs NODE_MODULES MD2TOOL WORKDIR
// Exits 77 (skipped) when puppeteer-core or chromium is missing.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { execFileSync } from 'node:child_process';
import { pathToFileURL, fileURLToPath } from 'node:url';

const [nodeModules, md2toolArg, work] = process.argv.slice(2);
const md2tool = path.resolve(md2toolArg);
const chromium = '/usr/bin/chromium';
let puppeteer;
try {
  puppeteer = createRequire(path.join(path.resolve(nodeModules), 'x.js'))('puppeteer-core');
} catch (e) {
  console.log(`skipped: no puppeteer-core in ${nodeModules} (make npm)`);
  process.exit(77);
}
if (!fs.existsSync(chromium)) {
  console.log(`skipped: no ${chromium} (apt-get install chromium)`);
  process.exit(77);
}

let failed = 0, passed = 0;
function check(ok, what) {
  if (ok) passed++;
  else failed++, console.log(`FAIL: ${what}`);
}

// ---- the inputs
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const run = (...args) => execFileSync(md2tool, args, { cwd: work, stdio: ['ignore', 'pipe', 'pipe'] });
run('make-sample', '-q', '-o', 's');
run('make-sample', '--player', '-q', '-o', 'p');
// Readmes as the 1990s wrote them: CRLF and Windows-1252; CP437 box drawing and a DOS EOF.
fs.writeFileSync(path.join(work, 's/sample.txt'),
                 Buffer.from('Author: <b>Someone</b> & co.\r\nIt\x92s caf\xe9 art\r\nLicence: free\r\n', 'latin1'));
const sample = fs.readFileSync(path.join(work, 's/sample.md2'));
fs.mkdirSync(path.join(work, 'd'));
fs.writeFileSync(path.join(work, 'd/dos.md2'), sample);
fs.writeFileSync(path.join(work, 'd/dos.txt'), Buffer.from('\xc9\xcd\xcd\xbb\r\n\xba Tank \xba\r\n\xc8\xcd\xcd\xbc\r\n\x1a', 'latin1'));
// The player with a stray copy beside it (noted on its page), and one whose body and weapon
// have no skins of their own: the body is drawn with its folder's skins, the weapon is not.
fs.copyFileSync(path.join(work, 'p/players/robot/tris.md2'), path.join(work, 'p/players/robot/tris (1).md2'));
fs.cpSync(path.join(work, 'p/players/robot'), path.join(work, 'q/players/bare'), { recursive: true });
fs.rmSync(path.join(work, 'q/players/bare/tris (1).md2'));
for (const part of ['tris.md2', 'weapon.md2']) {
  const f = path.join(work, 'q/players/bare', part), b = fs.readFileSync(f);
  b.writeInt32LE(0, 20);  // num_skins
  fs.writeFileSync(f, b);
}
fs.writeFileSync(path.join(work, 'broken.md2'), sample.subarray(0, 100));
// The sample with a skin name and a frame name that are markup and paths.
const hostile = Buffer.from(sample);
const skinName = `../../<script>alert(1)</script>"'.pcx`;
const frameName = `<script>'"../x`;
hostile.fill(0, hostile.readInt32LE(44), hostile.readInt32LE(44) + 64);
hostile.write(skinName, hostile.readInt32LE(44), 'latin1');
hostile.fill(0, hostile.readInt32LE(56) + 24, hostile.readInt32LE(56) + 40);
hostile.write(frameName, hostile.readInt32LE(56) + 24, 'latin1');
function pak(files) {
  const parts = [Buffer.alloc(12)];
  let at = 12;
  const dir = [];
  for (const [name, data] of files) {
    const rec = Buffer.alloc(64);
    rec.write(name, 0, 'latin1');
    rec.writeInt32LE(at, 56);
    rec.writeInt32LE(data.length, 60);
    dir.push(rec);
    parts.push(data);
    at += data.length;
  }
  parts[0].write('PACK', 0, 'latin1');
  parts[0].writeInt32LE(at, 4);
  parts[0].writeInt32LE(dir.length * 64, 8);
  return Buffer.concat([...parts, ...dir]);
}
fs.writeFileSync(path.join(work, 'mod.pak'), pak([['models/<b>x\'/tris.md2', hostile], ['models/plain/tris.md2', sample]]));
const before = fs.readdirSync(work).sort();
try {
  // Absolute paths: the site names each model below its argument's folder all the same.
  run('catalog', '-q', '-j', '2', '-o', 'site', ...['s/sample.md2', 'p/players/robot', 'broken.md2', 'mod.pak',
      'd/dos.md2', 'q/players/bare'].map((f) => path.join(work, f)));
} catch (e) {
  console.log(`FAIL: md2tool catalog: ${e.stderr}`);
  process.exit(1);
}
check(JSON.stringify(fs.readdirSync(work).sort()) === JSON.stringify([...before, 'site'].sort()),
      'catalog wrote only site/');
const site = path.join(work, 'site');

// The second catalog: the sample and the player (three skins, so three variants) with --viewer.
const three = path.join(path.resolve(nodeModules), 'three');
try {
  run('catalog', '-q', '-o', 'site3d', '--viewer', three, 's/sample.md2', 'p/players/robot');
} catch (e) {
  console.log(`FAIL: md2tool catalog --viewer: ${e.stderr}`);
  process.exit(1);
}
const site3d = path.join(work, 'site3d');
check(JSON.stringify(fs.readdirSync(work).sort()) === JSON.stringify([...before, 'site', 'site3d'].sort()),
      'catalog --viewer wrote only site3d/');
check(fs.readdirSync(path.join(site3d, 'viewer')).includes('viewer.js'), '--viewer: site3d/viewer/viewer.js');

// ---- the browser
// SwiftShader: WebGL without a GPU, for the 3D view.
const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
                                         args: ['--no-sandbox', '--headless=new', '--disable-gpu-sandbox',
                                                '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
const inside = (u, dir) => u.startsWith('file:') && fileURLToPath(u.split('#')[0]).startsWith(dir + path.sep);
async function open(file, dir = site) {
  const page = await browser.newPage();
  const problems = [];
  // The viewer's modules are blob: URLs made by the page; anything else must be a file of the site.
  page.on('request', (r) => {
    if (!r.url().startsWith('blob:') && !inside(r.url(), dir)) problems.push(`request outside the site: ${r.url()}`);
  });
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  page.on('dialog', async (d) => { problems.push(`a dialog ran: ${d.message()}`); await d.dismiss(); });
  await page.setViewport({ width: 1200, height: 900 });
  await page.goto(pathToFileURL(path.join(dir, file)).href, { waitUntil: 'load' });
  // Lazy images load once scrolled into view.
  await page.evaluate(async () => {
    for (const img of document.images) img.scrollIntoView();
    await Promise.all(Array.from(document.images).map((i) => i.decode().catch(() => {})));
  });
  return { page, problems };
}

async function common(page, problems, file, dir = site) {
  const imgs = await page.$$eval('img', (l) => l.map((i) => ({ src: i.src, w: i.naturalWidth, lazy: i.loading })));
  for (const i of imgs) {
    check(i.w > 0, `${file}: ${i.src} decoded`);
    check(i.lazy === 'lazy', `${file}: ${i.src} loading=lazy`);
  }
  const links = await page.$$eval('a[href], img[src], link[href], script[src]',
                                  (l) => l.map((e) => e.href || e.src));
  for (const u of links) {
    if (u.startsWith('data:')) continue;
    const ok = inside(u, dir) && fs.existsSync(fileURLToPath(u.split('#')[0]));
    check(ok, `${file}: link ${u} is a file inside the site`);
  }
  // Every script is a file of the site (checked above), catalog.js last; the viewer's only with --viewer.
  const scripts = await page.$$eval('script', (l) => l.map((s) => s.src));
  const viewer = scripts.filter((s) => s.includes('.glb.js') || s.includes('/viewer/'));
  check(scripts.length === 1 + viewer.length && scripts.at(-1).endsWith('/catalog.js') &&
        (dir !== site || viewer.length === 0), `${file}: only the site's scripts (${scripts})`);
  check(problems.length === 0, `${file}: ${problems.join('; ')}`);
  return imgs.length;
}

// The index.
{
  const { page, problems } = await open('index.html');
  const rows = () => page.$$eval('#models tbody tr', (l) => l.filter((r) => !r.hidden).map((r) => ({
    name: r.querySelector('.name a').textContent, severity: r.dataset.severity,
    folder: r.querySelector('.folder').textContent, tris: Number(r.cells[4].dataset.v),
    skins: Number(r.cells[6].dataset.v), notes: r.querySelector('td.notes').textContent,
    verdicts: Array.from(r.querySelectorAll('td.verdict')).map((c) => c.textContent),
    colours: Array.from(r.querySelectorAll('td.verdict')).map((c) => getComputedStyle(c).color) })));
  const all = await rows();
  check(all.length === 7, `7 rows, not ${all.length}`);
  const by = Object.fromEntries(all.map((r) => [r.name, r]));
  for (const n of ['sample.md2', 'robot', 'mod.pak:models/plain/tris.md2', 'dos.md2'])
    check(by[n] && by[n].verdicts.join() === 'loads,loads,loads', `${n}: loads everywhere (${JSON.stringify(by[n])})`);
  check(by['sample.md2'] && by['sample.md2'].severity === 'clean', `sample.md2: clean (${by['sample.md2']?.severity})`);
  // The PAK holds no skin for it: the skin lookup's warnings count, not only the decode's.
  const plain = by['mod.pak:models/plain/tris.md2'];
  check(plain && plain.severity === 'warning' && plain.notes === '2 warnings', `the PAK's model: its skin's warnings (${plain?.notes})`);
  // Names: below the argument's folder, never the machine's path.
  for (const r of all) check(!r.name.includes(work) && !r.folder.includes(work) && !r.name.startsWith('/'),
                             `a relative name: ${r.name} in ${r.folder}`);
  check(by['robot'] && by['robot'].skins === 3,
    `the player's row is its folder and counts its three skins, not the weapon's (${by['robot']?.skins})`);
  check(by['robot'] && by['robot'].severity === 'note' && by['robot'].notes === '1 note',
    `the player's stray copy is counted (${by['robot']?.notes})`);
  check(by['sample.md2'] && by['sample.md2'].skins === 1, 'the sample has its one skin');
  // One column per engine, the outcome in words coloured by how bad it is, the renderer and
  // part that differ named in the cell.
  const heads = await page.$$eval('#models th.engine', (l) => l.map((t) => t.textContent));
  check(heads.join() === 'quake2,yamagi,q2pro', `one column per engine: ${heads}`);
  const bare = by['bare'];
  check(bare && bare.verdicts[0] === 'draws nothing: weapon soft; loads: body, weapon gl' &&
        bare.verdicts[2] === 'loads', `the bare player: its weapon draws nothing in soft (${bare?.verdicts})`);
  check(bare && by['robot'] && bare.colours[0] !== by['robot'].colours[0], `draws nothing is not coloured as loads (${bare?.colours})`);
  check(all.every((r) => r.verdicts.every((v) => !v.includes('_'))), 'no outcome printed as an identifier');
  const fits = await page.evaluate(() => document.getElementById('models').getBoundingClientRect().right <= innerWidth);
  check(fits, 'the table fits the 1200 px window');
  check(by['broken.md2'] && by['broken.md2'].severity === 'error', 'broken.md2: an error row');
  check(by['broken.md2'] && by['broken.md2'].verdicts.every((v) => v !== 'loads'), 'broken.md2: no engine loads it');
  check(by[`mod.pak:models/<b>x'/tris.md2`] !== undefined, 'the hostile entry name is shown as text');
  const summary = await page.$eval('#summary', (e) => e.textContent);
  check(summary.startsWith('7 models;') && summary.includes('1 with errors') && /\d+ diagnostics/.test(summary),
        `summary: ${summary}`);
  check(!summary.includes('(gl)') && !summary.includes('(soft)'), `the summary counts engines, not renderers: ${summary}`);
  const images = await common(page, problems, 'index.html');
  check(images === 6, `6 thumbnails on the index, not ${images}`);
  // Sorting: by name, then the other way; by severity puts the error first.
  const initial = all.map((r) => r.name);
  const nameHead = (await page.$$('#models thead th'))[1];
  await nameHead.click();
  const up = (await rows()).map((r) => r.name);
  const expected = [...initial].sort((a, b) => (a.toLowerCase() < b.toLowerCase() ? -1 : 1));
  check(JSON.stringify(up) === JSON.stringify(expected) && JSON.stringify(up) !== JSON.stringify(initial),
        `sorted by name: ${up}`);
  await nameHead.click();
  const down = (await rows()).map((r) => r.name);
  check(JSON.stringify(down) === JSON.stringify([...expected].reverse()), `sorted down: ${down}`);
  const sevHead = (await page.$$('#models thead th'))[11];
  await sevHead.click();
  check((await rows())[0].name === 'broken.md2', 'sorted by severity: the error first');
  // Filtering: by text, by severity, by engine.
  await page.type('#filter', 'broken');
  check((await rows()).map((r) => r.name).join() === 'broken.md2', 'filter "broken": one row');
  await page.$eval('#filter', (e) => { e.value = 'mod.pak'; e.dispatchEvent(new Event('input')); });
  check((await rows()).length === 2, 'filter "mod.pak": two rows');
  await page.$eval('#filter', (e) => { e.value = ''; e.dispatchEvent(new Event('input')); });
  await page.select('#severity', 'error');
  check((await rows()).map((r) => r.name).join() === 'broken.md2', 'severity error: one row');
  await page.select('#severity', '');
  await page.select('#engine', '0:1');
  check((await rows()).length === 6, 'quake2 loads: six rows');
  await page.select('#engine', '0:0');
  check((await rows()).map((r) => r.name).join() === 'broken.md2', 'quake2 does not: the broken one');
  check((await page.$eval('#shown', (e) => e.textContent)) === '1 of 7 shown', 'the count of rows shown');
  await page.close();
}

// Model pages: every one opens cleanly; the sample's shows its readme, the hostile one its names.
for (const file of fs.readdirSync(path.join(site, 'm')).filter((f) => f.endsWith('.html'))) {
  const { page, problems } = await open(`m/${file}`);
  await common(page, problems, file);
  const text = await page.evaluate(() => document.body.innerText);
  const title = await page.title();
  check(!title.includes(work) && !text.includes(work), `${file}: no machine path in the title or the text (${title})`);
  if (file.startsWith('sample.md2')) {
    check(text.includes('Author: <b>Someone</b> & co.\nIt\u2019s caf\u00e9 art'), `${file}: the CRLF 1252 readme as text`);
    check(!text.includes('\ufffd'), `${file}: no U+FFFD`);
    check((await page.$$('#readme b')).length === 0, `${file}: the readme's markup is not markup`);
    check(text.includes('every clip'), `${file}: the animated preview`);
  }
  if (file.includes('_b_x_')) {
    check(text.includes(skinName), `${file}: the skin name shown as text`);
    check(text.includes(frameName), `${file}: the frame name shown as text`);
  }
  if (file.startsWith('dos.md2')) {
    check(text.includes('\u2554\u2550\u2550\u2557\n\u2551 Tank \u2551'), `${file}: the CP437 readme as text`);
    check(!text.includes('\ufffd'), `${file}: no U+FFFD`);
  }
  if (file.startsWith('robot')) {
    check((await page.$$('img.sheet')).length === 1, `${file}: the variants sheet`);
    const notes = await page.$$eval('#diagnostics tr', (l) => l.map((r) => r.textContent));
    check(notes.some((n) => n.includes('robot/tris (1).md2') && n.includes('PLAYER_MODEL_SKIPPED')),
          `${file}: the stray copy's note on the player's page (${notes})`);
  }
  if (file.startsWith('bare')) {
    const rows = await page.$$eval('#engines tr', (l) => l.map((r) => r.textContent));
    check(rows.some((r) => r.includes('bare/weapon.md2') && r.includes('draws nothing')) &&
          !rows.some((r) => r.includes('bare/tris.md2') && r.includes('draws nothing')),
          `${file}: the body judged as a player, the weapon by its own skins (${rows})`);
  }
  await page.close();
}
await viewerChecks();
await browser.close();
const outside = fs.readdirSync(work).sort();
check(JSON.stringify(outside) === JSON.stringify([...before, 'site', 'site3d'].sort()),
      'nothing written outside site/ and site3d/ while browsing');
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);

// The WebGL canvas as the test reads it: how many pixels are not the background, the box they
// fill (its width and height as fractions of the canvas'), and a hash.
function canvasPixels(page) {
  return page.evaluate(() => {
    const c = document.querySelector('#viewer canvas');
    const d = document.createElement('canvas');
    d.width = c.width, d.height = c.height;
    const g = d.getContext('2d');
    g.drawImage(c, 0, 0);
    const a = g.getImageData(0, 0, d.width, d.height).data;
    let drawn = 0, hash = 0, x0 = d.width, x1 = -1, y0 = d.height, y1 = -1;
    for (let i = 0; i < a.length; i += 4) {
      if (Math.abs(a[i] - 0x3b) + Math.abs(a[i + 1] - 0x40) + Math.abs(a[i + 2] - 0x49) > 12) {
        const x = (i / 4) % d.width, y = Math.floor(i / 4 / d.width);
        drawn++, x0 = Math.min(x0, x), x1 = Math.max(x1, x), y0 = Math.min(y0, y), y1 = Math.max(y1, y);
      }
      hash = (Math.imul(hash, 31) + a[i] + 7 * a[i + 1] + 13 * a[i + 2]) >>> 0;
    }
    const w = Math.max(0, x1 - x0 + 1) / d.width, h = Math.max(0, y1 - y0 + 1) / d.height;
    return { drawn, hash, w, h, edge: x0 === 0 || y0 === 0 || x1 === d.width - 1 || y1 === d.height - 1 };
  });
}
function settle(page) {
  return page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}
async function viewerReady(page, file) {
  await page.waitForFunction(() => document.getElementById('viewer').dataset.state !== 'loading', { timeout: 60000 })
    .catch(() => {});
  const state = await page.$eval('#viewer', (e) => `${e.dataset.state}: ${document.getElementById('viewer-status').textContent}`);
  check(state.startsWith('ready'), `${file}: the 3D view is ready (${state})`);
  return state.startsWith('ready');
}

// The model pages of a site, as paths under it, wherever the catalog puts them.
function modelPages(dir) {
  return fs.readdirSync(dir, { recursive: true }).filter((f) => f.endsWith('.html') && f !== 'index.html').sort();
}

async function viewerChecks() {
  {
    const { page, problems } = await open('index.html', site3d);
    await common(page, problems, 'site3d/index.html', site3d);
    const gl = await page.evaluate(() => !!document.createElement('canvas').getContext('webgl2'));
    await page.close();
    if (!gl) {
      check(false, 'headless chromium has no WebGL (SwiftShader: --use-angle=swiftshader --enable-unsafe-swiftshader)');
      return;
    }
  }
  const pages = modelPages(site3d);
  check(pages.length === 2, `site3d: two model pages (${pages})`);
  const glbs = fs.readdirSync(site3d, { recursive: true }).filter((f) => f.endsWith('.glb'));
  check(glbs.length === 0, `site3d: the .glb only in its .glb.js, no copy beside it (${glbs})`);
  for (const file of pages) {
    const { page, problems } = await open(file, site3d);
    const name = await page.$eval('h1', (h) => h.textContent);
    if (await viewerReady(page, file)) await viewChecks(page, `${file} (${name})`, name.includes('robot'));
    await common(page, problems, `site3d/${file}`, site3d);
    await downloadChecks(page, `${file} (${name})`, problems);
    await page.close();
  }
}

// The view paused: the model drawn and framed; the player's skins and clips switch.
async function viewChecks(page, file, player) {
  await page.click('#play');  // paused: the pixels change only when something is switched
  await settle(page);
  const still = await canvasPixels(page);
  check(still.drawn > 1000, `${file}: the canvas draws the model (${still.drawn} pixels)`);
  // Framed as the thumbnails are: the drawn pixels' box reaches at least half across the canvas
  // on its longer side (the old framing, a sphere about the first pose seen from 2.6 radii,
  // drew both models 0.28 of the canvas high, 0.13 wide; now about 0.72 high), and touches no
  // edge (nothing is cut off).
  const box = `${still.w.toFixed(2)} x ${still.h.toFixed(2)} of the canvas`;
  check(Math.max(still.w, still.h) >= 0.5, `${file}: the model spans at least half the canvas (${box})`);
  check(!still.edge, `${file}: the model is not cut off at the canvas' edge (${box})`);
  check((await canvasPixels(page)).hash === still.hash, `${file}: paused, the canvas holds still`);
  if (!player) return;
  const skins = await page.$$eval('#variant option', (l) => l.map((o) => o.textContent));
  check(skins.join() === 'robot,ctf_b,ctf_r', `${file}: the variants (${skins})`);
  await page.select('#variant', '1');
  await page.waitForFunction(() => document.getElementById('viewer').dataset.state !== 'loading');
  await settle(page);
  const other = await canvasPixels(page);
  check(other.drawn > 1000 && other.hash !== still.hash, `${file}: another variant changes the pixels`);
  const clips = await page.$$eval('#clip option', (l) => l.map((o) => o.textContent));
  check(clips.length === 4, `${file}: four clips (${clips})`);
  await page.select('#clip', '1');
  await page.click('#play');
  await new Promise((r) => setTimeout(r, 500));
  await settle(page);
  const playing = await canvasPixels(page);
  check(playing.hash !== other.hash, `${file}: the clip plays`);
  check(!playing.edge, `${file}: the clip's frames are not cut off either`);
}

// The download link, once used, is a Blob URL of the very bytes the view loaded (md2Glb): a
// glTF binary, meshopt-compressed by default. Checked after common(), which wants every link
// a file of the site: the link is one (#download) until it is used.
async function downloadChecks(page, file, problems) {
  const d = await page.evaluate(async () => {
    const a = document.querySelector('#download a');
    if (!a) return null;
    a.addEventListener('click', (e) => e.preventDefault(), { once: true });  // no download, only its URL
    a.click();
    // fetch() refuses a file:// page's blob: URLs; XMLHttpRequest reads them.
    const b = await new Promise((done, failed) => {
      const x = new XMLHttpRequest();
      x.open('GET', a.href);
      x.responseType = 'arraybuffer';
      x.onload = () => done(new Uint8Array(x.response));
      x.onerror = () => failed(new Error(`cannot read ${a.href}`));
      x.send();
    });
    const ascii = (from, n) => String.fromCharCode(...b.subarray(from, from + n));
    const viewed = atob(window.md2Glb);
    const same = viewed.length === b.length && b.every((v, i) => v === viewed.charCodeAt(i));
    const json = JSON.parse(new TextDecoder().decode(b.subarray(20, 20 + new DataView(b.buffer).getUint32(12, true))));
    return { href: a.href, name: a.download, magic: ascii(0, 4), chunk: ascii(16, 4), same,
             used: json.extensionsUsed || [] };
  });
  check(d !== null, `${file}: a download link`);
  if (!d) return;
  check(d.href.startsWith('blob:') && d.name.endsWith('.glb'), `${file}: the link is a Blob URL named .glb (${d.href} ${d.name})`);
  check(d.magic === 'glTF' && d.chunk === 'JSON', `${file}: the download is a glTF binary (${d.magic} ${d.chunk})`);
  check(d.same, `${file}: the download is the bytes the 3D view loaded`);
  check(d.used.includes('EXT_meshopt_compression'), `${file}: meshopt-compressed by default (${d.used})`);
  check(problems.length === 0, `${file}: after the download: ${problems.join('; ')}`);
}
