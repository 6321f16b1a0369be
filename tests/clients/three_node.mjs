// three.js's GLTFLoader in Node, shared by the client checks: the loader, its meshopt decoder,
// and stand-ins for what Node lacks. loadThree(NODE_MODULES) -> { THREE, GLTFLoader, MeshoptDecoder }.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

export async function loadThree(nodeModules) {
  const THREE = await import(pathToFileURL(path.join(nodeModules, 'three/build/three.module.js')));
  const { GLTFLoader } = await import(pathToFileURL(path.join(nodeModules, 'three/examples/jsm/loaders/GLTFLoader.js')));
  const { MeshoptDecoder } = await import(pathToFileURL(path.join(nodeModules, 'three/examples/jsm/libs/meshopt_decoder.module.js')));

  // Node has no DOM: GLTFLoader decodes textures through createImageBitmap, so stand in for it
  // with a PNG header reader (the loader then builds a Texture whose image has the PNG's size).
  globalThis.self = globalThis;
  globalThis.ProgressEvent ??= class ProgressEvent extends Event {
    constructor(type, init = {}) { super(type); Object.assign(this, init); }
  };
  globalThis.createImageBitmap = async (blob) => {
    const b = new Uint8Array(await blob.arrayBuffer());
    if (b[1] !== 0x50 || b[2] !== 0x4e || b[3] !== 0x47) throw new Error('not a PNG');
    const dv = new DataView(b.buffer, b.byteOffset);
    return { width: dv.getUint32(16), height: dv.getUint32(20), close() {} };
  };
  const realFetch = globalThis.fetch;
  globalThis.fetch = async (url, opts) => {
    const u = typeof url === 'string' ? url : (url.url ?? String(url));
    if (u.startsWith('file:')) return new Response(fs.readFileSync(new URL(u)));
    return realFetch(url, opts);
  };
  return { THREE, GLTFLoader, MeshoptDecoder };
}
