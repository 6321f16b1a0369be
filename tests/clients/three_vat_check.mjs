// Plays md2tool's vertex animation textures as three.js would (docs/vat.md), on the CPU:
//   node three_vat_check.mjs NODE_MODULES PREFIX ...   (PREFIX_vat.json, PREFIX.glb, PREFIX_pos.exr)
// GLTFLoader loads the static mesh: TEXCOORD_1 arrives as geometry.attributes.uv1 and the node's
// extras as userData (equal to the JSON). EXRLoader reads the position texture; its rows come
// bottom-up (as WebGL uploads them), so the row docs/vat.md's shader fetches for texel row y is
// height - 1 - y. Frame 0 fetched that way must be the mesh itself (absolute mode; zero in offset
// mode), every fetched texel must lie in the JSON's bounds, and the clip table must cover every
// frame. An argument ABS=OFFSET names an absolute and an offset set of the same bake (any two
// layouts): every frame of every vertex fetched from the first equals the second's fetch plus
// its mesh position, which checks each frame's rows, the wrapping and the offsets everywhere.
// Prints "N passed, M failed".
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { loadThree } from './three_node.mjs';

const [nodeModules, ...prefixes] = process.argv.slice(2);
const { THREE, GLTFLoader } = await loadThree(nodeModules);
const { EXRLoader } = await import(pathToFileURL(path.join(nodeModules, 'three/examples/jsm/loaders/EXRLoader.js')));

const arrayBuffer = (file) => { const d = fs.readFileSync(file); return d.buffer.slice(d.byteOffset, d.byteOffset + d.byteLength); };
// Key order aside (the writer's JSON keeps it; glTF extras need not).
const sorted = (v) => Array.isArray(v) ? v.map(sorted)
  : v && typeof v === 'object' ? Object.fromEntries(Object.keys(v).sort().map((k) => [k, sorted(v[k])])) : v;
const deepEqual = (a, b) => JSON.stringify(sorted(a)) === JSON.stringify(sorted(b));

// A set as three.js loads it, and the texel fetch of docs/vat.md's fetchRow (flipRows: EXRLoader's
// rows are bottom-up).
async function load(prefix) {
  const data = JSON.parse(fs.readFileSync(`${prefix}_vat.json`, 'utf8'))[0];
  const m = data.md2tool;
  const base = pathToFileURL(path.dirname(path.resolve(prefix)) + '/').href;
  const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(arrayBuffer(`${prefix}.glb`), base, resolve, reject));
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isMesh) mesh = o; });
  if (!mesh) throw new Error('no mesh');
  const uv1 = mesh.geometry.attributes.uv1;
  if (!uv1) throw new Error('no uv1 (TEXCOORD_1)');
  const exr = new EXRLoader().setDataType(THREE.FloatType).parse(arrayBuffer(path.join(path.dirname(prefix), m.files.position)));
  const fetch = (v, frame) => {
    const x = Math.floor(uv1.getX(v) * m.width), y = Math.floor(uv1.getY(v) * m.height) + frame * m.rows_per_frame;
    const i = ((m.height - 1 - y) * m.width + x) * 4;
    return [exr.data[i], exr.data[i + 1], exr.data[i + 2]];
  };
  return { data, m, mesh, uv1, exr, fetch, pos: mesh.geometry.attributes.position };
}

async function pair(absPrefix, offPrefix) {
  const a = await load(absPrefix), o = await load(offPrefix);
  if (a.m.mode !== 'absolute' || o.m.mode !== 'offset') throw new Error('expected an absolute and an offset set');
  if (a.pos.count !== o.pos.count || a.m.frames !== o.m.frames) throw new Error('not the same bake');
  let worst = 0;
  for (let v = 0; v < a.pos.count; v++)
    for (let f = 0; f < a.m.frames; f++) {
      const pa = a.fetch(v, f), po = o.fetch(v, f), base = [o.pos.getX(v), o.pos.getY(v), o.pos.getZ(v)];
      pa.forEach((c, k) => { worst = Math.max(worst, Math.abs(c - (po[k] + base[k]))); });
    }
  if (worst > 2e-3) throw new Error(`the layouts disagree by ${worst} m`);
  return `${a.m.frames} frames x ${a.pos.count} vertices agree within ${worst.toExponential(1)} m`;
}

async function check(prefix) {
  const { data, m, mesh, uv1, exr, fetch, pos } = await load(prefix);
  const problems = [];
  const holder = mesh.userData.md2tool ? mesh : mesh.parent;
  const { name: _name, gltfExtensions: _ext, ...extras } = holder.userData;  // GLTFLoader adds these
  if (!deepEqual(extras, data)) problems.push('userData differs from the JSON');
  if (!mesh.material.map) problems.push('no skin texture');
  if (exr.width !== m.width || exr.height !== m.height) problems.push(`EXR ${exr.width}x${exr.height} != ${m.width}x${m.height}`);
  let worst = 0, outside = 0;
  for (let v = 0; v < pos.count; v++) {
    const want = m.mode === 'offset' ? [0, 0, 0] : [pos.getX(v), pos.getY(v), pos.getZ(v)];
    fetch(v, 0).forEach((c, k) => { worst = Math.max(worst, Math.abs(c - want[k])); });
    for (let f = 0; f < m.frames; f++) {
      fetch(v, f).forEach((c, k) => { if (c < m.position_min[k] - 1e-3 || c > m.position_max[k] + 1e-3) outside++; });
    }
  }
  if (worst > 2e-3) problems.push(`frame 0 is ${worst} m from the mesh`);
  if (outside) problems.push(`${outside} texel components outside the JSON's bounds`);
  const covered = m.clips.reduce((n, c) => n + c.frames, 0);
  if (covered !== data['Frame Count']) problems.push(`clips cover ${covered} of ${data['Frame Count']} frames`);
  if (problems.length) throw new Error(problems.join('; '));
  return `${pos.count} vertices, ${m.frames} frames, ${m.rows_per_frame} rows a frame, frame 0 within ${worst.toExponential(1)} m`;
}

let passed = 0, failed = 0;
for (const prefix of prefixes) {
  try {
    const [abs, off] = prefix.split('=');
    console.log(`ok   ${prefix}: ${off ? await pair(abs, off) : await check(prefix)}`);
    passed++;
  } catch (e) { console.log(`FAIL ${prefix}: ${e.message}`); failed++; }
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
