// Loads player glTFs (a body and its weapon) with three.js's GLTFLoader in Node and checks that
// both meshes play in step and that the skins are listed as KHR_materials_variants:
//   node three_player_check.mjs NODE_MODULES FILE:variants ...
// Prints "N passed, M failed" and exits non-zero on any failure.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { loadThree } from './three_node.mjs';

const [nodeModules, ...specs] = process.argv.slice(2);
const { THREE, GLTFLoader, MeshoptDecoder } = await loadThree(nodeModules);

// The name of the morph target a mesh shows (weight 1), or 'base' when none.
function shown(mesh) {
  const names = Object.keys(mesh.morphTargetDictionary);
  const i = mesh.morphTargetInfluences.findIndex((w) => w > 0.999);
  return i < 0 ? 'base' : names.find((n) => mesh.morphTargetDictionary[n] === i);
}

let passed = 0, failed = 0;
for (const spec of specs) {
  const [file, variants] = spec.split(':');
  try {
    const data = fs.readFileSync(file);
    const base = pathToFileURL(path.dirname(path.resolve(file)) + '/').href;
    const gltf = await new Promise((resolve, reject) =>
      new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).parse(data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength), base, resolve, reject));
    const meshes = [];
    gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
    const problems = [];
    if (meshes.length !== 2) throw new Error(`${meshes.length} meshes, not 2`);
    const [body, weapon] = meshes;
    for (const m of meshes) if (!m.morphTargetInfluences?.length) problems.push(`${m.name} has no morph targets`);
    // Play every clip and sample it at each key: the weapon shows the frame the body shows.
    const mixer = new THREE.AnimationMixer(gltf.scene);
    let steps = 0;
    for (const clip of gltf.animations) {
      if (clip.tracks.length !== 2) problems.push(`clip ${clip.name}: ${clip.tracks.length} tracks, not 2`);
      const action = mixer.clipAction(clip);
      action.play();
      for (const t of clip.tracks[0].times) {
        mixer.setTime(t);
        if (shown(body) !== shown(weapon)) problems.push(`clip ${clip.name} at ${t}s: body ${shown(body)}, weapon ${shown(weapon)}`);
        steps++;
      }
      action.stop();
    }
    if (steps === 0) problems.push('no keys played');
    // The variants, and each mapped material loads with its texture.
    const ext = gltf.parser.json.extensions?.KHR_materials_variants;
    const names = (ext?.variants ?? []).map((v) => v.name);
    if (names.length !== +variants) problems.push(`variants ${names.length} != ${variants}`);
    const mappings = gltf.parser.json.meshes[0].primitives[0].extensions?.KHR_materials_variants?.mappings ?? [];
    for (const m of mappings) {
      const mat = await gltf.parser.getDependency('material', m.material);
      if (!mat.map) problems.push(`variant material ${m.material} has no texture`);
    }
    if (mappings.length !== +variants) problems.push(`mappings ${mappings.length} != ${variants}`);
    if (problems.length) throw new Error(problems.slice(0, 5).join('; '));
    console.log(`ok   ${file}: 2 meshes in step over ${steps} keys of ${gltf.animations.length} clips; variants ${names.join(', ')}`);
    passed++;
  } catch (e) {
    console.log(`FAIL ${file}: ${e.message}`);
    failed++;
  }
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
