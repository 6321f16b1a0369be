// Prints "frames validator_errors" for a .glb: frames = morph targets + 1 (1 without targets).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const [nm, file] = process.argv.slice(2);
const validator = createRequire(path.join(path.resolve(nm), 'x.js'))('gltf-validator');
const bytes = new Uint8Array(fs.readFileSync(file));
const dv = new DataView(bytes.buffer, bytes.byteOffset);
const json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + dv.getUint32(12, true))));
let targets = 0;
for (const m of json.meshes ?? []) for (const p of m.primitives) targets = Math.max(targets, (p.targets ?? []).length);
const report = await validator.validateBytes(bytes, { maxIssues: 1000 });
console.log(`${targets + 1} ${report.issues.numErrors}`);
