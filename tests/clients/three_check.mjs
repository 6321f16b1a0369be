// Loads each glTF with three.js's GLTFLoader in Node and checks it against expectations:
//   node three_check.mjs NODE_MODULES FILE:targets:clips:images ...
// Prints "N passed, M failed" and exits non-zero on any failure.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { loadThree } from './three_node.mjs';

const [nodeModules, ...specs] = process.argv.slice(2);
const { THREE, GLTFLoader, MeshoptDecoder } = await loadThree(nodeModules);

let passed = 0, failed = 0;
for (const spec of specs) {
  const [file, targets, clips, images] = spec.split(':');
  try {
    const data = fs.readFileSync(file);
    const base = pathToFileURL(path.dirname(path.resolve(file)) + '/').href;
    const gltf = await new Promise((resolve, reject) =>
      new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).parse(data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength), base, resolve, reject));
    let mesh = null;
    gltf.scene.traverse((o) => { if (o.isMesh) mesh = o; });
    if (!mesh) throw new Error('no mesh');
    const got = {
      targets: Object.keys(mesh.morphTargetDictionary || {}).length,
      positions: (mesh.geometry.morphAttributes.position || []).length,
      clips: gltf.animations.length,
      images: mesh.material.map ? 1 : 0,
      vertices: mesh.geometry.attributes.position.count,
    };
    const problems = [];
    if (got.targets !== +targets || got.positions !== +targets) problems.push(`targets ${got.targets}/${got.positions} != ${targets}`);
    if (got.clips !== +clips) problems.push(`clips ${got.clips} != ${clips}`);
    if (got.images !== Math.min(+images, 1)) problems.push(`texture ${got.images} != ${images > 0 ? 1 : 0}`);
    for (const clip of gltf.animations) {
      if (clip.tracks.length !== 1 || !clip.tracks[0].name.endsWith('.morphTargetInfluences')) problems.push(`clip ${clip.name} tracks`);
      if (!(clip.duration > 0)) problems.push(`clip ${clip.name} duration ${clip.duration}`);
      // The weights (sparse in the file) arrive as one-hot keys: each key shows at most one target.
      const track = clip.tracks[0], n = got.targets;
      let ones = 0;
      for (let k = 0; k < track.times.length; k++) {
        const key = track.values.slice(k * n, (k + 1) * n);
        if (key.some((v) => v !== 0 && v !== 1) || key.filter((v) => v === 1).length > 1) problems.push(`clip ${clip.name} key ${k} is not one-hot`);
        ones += key.filter((v) => v === 1).length;
      }
      if (ones === 0) problems.push(`clip ${clip.name} has no weight set`);
    }
    // Every morph target's positions decode to finite numbers (meshopt and quantisation included),
    // and the base mesh has a real extent.
    for (const attr of [mesh.geometry.attributes.position, ...(mesh.geometry.morphAttributes.position || [])])
      for (let i = 0; i < attr.count * 3; i++) if (!Number.isFinite(attr.array[i])) { problems.push('non-finite position'); break; }
    mesh.geometry.computeBoundingBox();
    const size = mesh.geometry.boundingBox.getSize(new THREE.Vector3()).multiply(mesh.scale);
    if (!(size.length() > 0.1)) problems.push(`base mesh extent ${size.length()}`);
    if (problems.length) throw new Error(problems.join('; '));
    console.log(`ok   ${file}: ${got.vertices} vertices, ${got.targets} targets, ${got.clips} clips, texture ${got.images}`);
    passed++;
  } catch (e) {
    console.log(`FAIL ${file}: ${e.message}`);
    failed++;
  }
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
