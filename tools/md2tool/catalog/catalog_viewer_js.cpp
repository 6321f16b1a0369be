// viewer/viewer.js, the model page's 3D view (catalog_viewer.hpp says how its files reach a
// file:// page). Written for the page, like catalog.js. data-state on #viewer says where it is
// (loading, ready, error) for a person and for the browser test.
#include "catalog_viewer.hpp"

namespace md2tool {

std::string_view viewer_script() {
  return R"js('use strict';
(function () {
  const box = document.getElementById('viewer');
  if (!box) return;
  const status = document.getElementById('viewer-status');
  const sources = window.md2Sources || {};
  const urls = {};
  // The thumbnails' camera (md2::RenderOptions): yaw and pitch in degrees from the model's face
  // (+Z), 30 degrees across, the silhouette times the margin filling the view.
  const kYaw = 35, kPitch = 20, kFov = 30, kMargin = 1.08;
  function fail(e) {
    box.dataset.state = 'error';
    status.textContent = 'no 3D view: ' + (e && e.message ? e.message : e);
    console.error('md2tool viewer:', e);
  }
  // A source as a Blob-URL module whose imports ('three', './x.js', '../utils/y.js') are the
  // Blob URLs of the sources they name; an import of a file not in viewer/ is left, and fails.
  function moduleUrl(key) {
    if (urls[key]) return urls[key];
    if (!(key in sources)) throw new Error(key + ' is not in viewer/');
    const text = sources[key].replace(/(\bfrom\s*|\bimport\s*)(['"])([^'"\n]+)\2/g, function (all, kw, q, spec) {
      const dep = spec === 'three' ? 'build/three.module.js'
                : spec.startsWith('.') ? new URL(spec, 'http://three/' + key).pathname.slice(1) : null;
      return dep && dep in sources ? kw + q + moduleUrl(dep) + q : all;
    });
    return (urls[key] = URL.createObjectURL(new Blob([text], { type: 'text/javascript' })));
  }
  // The .glb's bytes: m/<id>.glb.js (base64) is the site's only copy.
  function glbBytes() {
    const s = atob(window.md2Glb);
    const b = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) b[i] = s.charCodeAt(i);
    return b;
  }
  // The download link (further down the page than this script) gets the same bytes as a Blob
  // URL, made when the link is about to be used (pressed, focused, clicked); until then it is a
  // link within the page.
  function offerDownload(bytes) {
    const a = document.getElementById('glb-download');
    if (!a) return;
    let url = null;
    function arm() {
      if (!url) url = URL.createObjectURL(new Blob([bytes], { type: 'model/gltf-binary' }));
      a.download = a.dataset.file;
      a.href = url;
    }
    ['pointerdown', 'focus', 'click'].forEach(function (ev) { a.addEventListener(ev, arm); });
  }
  function whenParsed(f) {
    if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', f);
    else f();
  }
  // Calls visit(p) with every vertex of every frame in world space (p is reused): each mesh's
  // base, and its base plus each morph target. The writer keys one target at weight 1 a frame,
  // and a blend of two lies between them, so these are the bounds over the whole animation.
  function eachVertex(THREE, root, visit) {
    const base = new THREE.Vector3(), p = new THREE.Vector3();
    root.updateMatrixWorld(true);
    root.traverse(function (o) {
      if (!o.isMesh) return;
      const g = o.geometry, at = g.attributes.position, targets = g.morphAttributes.position || [];
      for (let i = 0; i < at.count; ++i) {
        base.fromBufferAttribute(at, i);
        visit(p.copy(base).applyMatrix4(o.matrixWorld));
        for (const t of targets) {
          p.fromBufferAttribute(t, i);
          if (g.morphTargetsRelative) p.add(base);
          visit(p.applyMatrix4(o.matrixWorld));
        }
      }
    });
  }
  // The camera frames the bounds over every frame as the thumbnails do (render_scene.cpp's
  // fit_frames): from the front and a little above, aimed at the bounds' centre, as near as
  // keeps every vertex inside the view times the margin.
  function fitCamera(THREE, root, aspect) {
    const box = new THREE.Box3();
    eachVertex(THREE, root, function (p) { box.expandByPoint(p); });
    const centre = box.getCenter(new THREE.Vector3());
    const r = box.getSize(new THREE.Vector3()).length() / 2 || 1;
    const yaw = THREE.MathUtils.degToRad(kYaw), pitch = THREE.MathUtils.degToRad(kPitch);
    const back = new THREE.Vector3(Math.sin(yaw) * Math.cos(pitch), Math.sin(pitch), Math.cos(yaw) * Math.cos(pitch));
    const right = new THREE.Vector3(Math.cos(yaw), 0, -Math.sin(yaw));
    const up = new THREE.Vector3().crossVectors(back, right);
    const ty = Math.tan(THREE.MathUtils.degToRad(kFov / 2)) / kMargin, tx = ty * aspect;
    // z: a vertex's distance towards the camera from the centre; the camera at `dist` sees it
    // within the view when |x| <= tx (dist - z) and |y| <= ty (dist - z).
    const q = new THREE.Vector3();
    let zmin = Infinity, zmax = -Infinity, dist = -Infinity;
    eachVertex(THREE, root, function (p) {
      const z = q.subVectors(p, centre).dot(back);
      zmin = Math.min(zmin, z), zmax = Math.max(zmax, z);
      dist = Math.max(dist, z + Math.abs(q.dot(right)) / tx, z + Math.abs(q.dot(up)) / ty);
    });
    dist = Math.max(dist, zmax + 0.05 * r);
    const camera = new THREE.PerspectiveCamera(kFov, aspect, (dist - zmax) * 0.5, (dist - zmin) * 2 + r);
    camera.position.copy(centre).addScaledVector(back, dist);
    camera.lookAt(centre);
    return camera;
  }
  function stage(THREE, gltf, canvas) {
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x3b4049);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x707070, 2.5));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, 2, 3);
    scene.add(sun, gltf.scene);
    return { scene: scene, camera: fitCamera(THREE, gltf.scene, canvas.width / canvas.height) };
  }
  // KHR_materials_variants: three's GLTFLoader has no plugin for it, so the mappings are read
  // from the glTF itself and each variant's material loaded through the parser.
  function variants(gltf, select) {
    const json = gltf.parser.json;
    const ext = json.extensions && json.extensions.KHR_materials_variants;
    (ext ? ext.variants : []).forEach(function (v, i) { select.add(new Option(v.name || 'skin ' + i, String(i))); });
    const meshes = [];
    gltf.scene.traverse(function (o) {
      const a = o.isMesh && gltf.parser.associations.get(o);
      if (a && a.meshes !== undefined)
        meshes.push({ mesh: o, own: o.material, prim: json.meshes[a.meshes].primitives[a.primitives] });
    });
    return function pick() {
      const v = Number(select.value);
      return Promise.all(meshes.map(function (m) {
        const x = m.prim.extensions && m.prim.extensions.KHR_materials_variants;
        const hit = x && x.mappings.find(function (map) { return map.variants.includes(v); });
        if (!hit) return (m.mesh.material = m.own);
        return gltf.parser.getDependency('material', hit.material).then(function (mat) { m.mesh.material = mat; });
      }));
    };
  }
  function show(THREE, gltf) {
    const canvas = box.querySelector('canvas');
    const renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setSize(canvas.width, canvas.height, false);
    const view = stage(THREE, gltf, canvas);
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const clip = document.getElementById('clip'), skin = document.getElementById('variant');
    const play = document.getElementById('play');
    gltf.animations.forEach(function (a, i) { clip.add(new Option(a.name || 'clip ' + i, String(i))); });
    function start() {
      mixer.stopAllAction();
      if (gltf.animations.length) mixer.clipAction(gltf.animations[Number(clip.value)]).play();
    }
    clip.addEventListener('change', start);
    const pick = variants(gltf, skin);
    skin.addEventListener('change', function () {
      box.dataset.state = 'loading';
      pick().then(function () { box.dataset.state = 'ready'; }, fail);
    });
    let last = performance.now();
    function frame(now) {
      if (play.checked) mixer.update((now - last) / 1000);
      last = now;
      renderer.render(view.scene, view.camera);
      requestAnimationFrame(frame);
    }
    start();
    pick().then(function () {
      status.textContent = gltf.animations.length + ' clips, ' + skin.options.length + ' skins';
      box.dataset.state = 'ready';
      requestAnimationFrame(frame);
    }, fail);
  }
  // GLTFLoader with three's MeshoptDecoder for EXT_meshopt_compression (--compress meshopt).
  function parse(GLTFLoader, MeshoptDecoder, bytes) {
    return Promise.resolve(MeshoptDecoder.ready).then(function () {
      const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
      return new Promise(function (done, failed) { loader.parse(bytes.buffer, '', done, failed); });
    });
  }
  try {
    const bytes = glbBytes();
    whenParsed(function () { offerDownload(bytes); });
    const names = ['build/three.module.js', 'examples/jsm/loaders/GLTFLoader.js',
                   'examples/jsm/libs/meshopt_decoder.module.js'];
    Promise.all(names.map(function (n) { return import(moduleUrl(n)); }))
      .then(function (m) {
        return parse(m[1].GLTFLoader, m[2].MeshoptDecoder, bytes).then(function (gltf) { show(m[0], gltf); });
      })
      .catch(fail);
  } catch (e) {
    fail(e);
  }
})();
)js";
}

}  // namespace md2tool
