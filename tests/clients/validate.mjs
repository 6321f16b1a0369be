// Runs the Khronos glTF-Validator over every .glb and .gltf in a folder:
//   node validate.mjs NODE_MODULES DIR
// Each file must have 0 errors and 0 warnings. Prints "N passed, M failed".
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const [nodeModules, dir] = process.argv.slice(2);
const validator = createRequire(path.join(path.resolve(nodeModules), 'x.js'))('gltf-validator');
const files = fs.readdirSync(dir).filter((f) => /\.(glb|gltf)$/.test(f)).sort();
if (files.length === 0) { console.log(`no glTF files in ${dir}`); process.exit(1); }
let passed = 0, failed = 0;
for (const f of files) {
  const full = path.join(dir, f);
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(full)), {
    uri: f,
    maxIssues: 50,
    externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(fs.readFileSync(path.join(dir, decodeURIComponent(uri))))),
  });
  const { numErrors, numWarnings, numInfos } = report.issues;
  const line = `${f}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos`;
  if (numErrors === 0 && numWarnings === 0) { console.log(`ok   ${line}`); passed++; }
  else {
    console.log(`FAIL ${line}`);
    for (const m of report.issues.messages.filter((m) => m.severity <= 1)) console.log(`     ${m.code} ${m.pointer ?? ''} ${m.message}`);
    failed++;
  }
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
