// The three.js route users take: MD2Loader, then GLTFExporter (binary, with the loader's
// animation clips). Usage: node three_md2_to_glb.mjs NODE_MODULES IN.md2 OUT.glb
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [nm, input, output] = process.argv.slice(2);
const THREE = await import(pathToFileURL(path.join(nm, 'three/build/three.module.js')));
const { MD2Loader } = await import(pathToFileURL(path.join(nm, 'three/examples/jsm/loaders/MD2Loader.js')));
const { GLTFExporter } = await import(pathToFileURL(path.join(nm, 'three/examples/jsm/exporters/GLTFExporter.js')));

// GLTFExporter turns its Blob into bytes with FileReader, which Node lacks: a stand-in.
globalThis.FileReader = class {
  readAsArrayBuffer(blob) { blob.arrayBuffer().then((b) => { this.result = b; this.onloadend?.(); }); }
  readAsDataURL(blob) {
    blob.arrayBuffer().then((b) => {
      this.result = 'data:application/octet-stream;base64,' + Buffer.from(b).toString('base64');
      this.onloadend?.();
    });
  }
};

const data = fs.readFileSync(input);
const geometry = new MD2Loader().parse(data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength));
const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial());
mesh.morphTargetInfluences = new Array(geometry.morphAttributes.position.length).fill(0);
// The loader's clips name their tracks ".morphTargetInfluences": they bind to the exported root,
// so the mesh itself is what is exported (as three.js's own examples do).
const glb = await new Promise((resolve, reject) =>
  new GLTFExporter().parse(mesh, resolve, reject, { binary: true, animations: geometry.animations }));
fs.writeFileSync(output, Buffer.from(glb));
