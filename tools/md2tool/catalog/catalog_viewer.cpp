#include "catalog_viewer.hpp"

#include <nlohmann/json.hpp>

#include "base/cli_codes.hpp"
#include "base/context.hpp"
#include "base/io.hpp"
#include "catalog_html.hpp"

namespace md2tool {
namespace fs = std::filesystem;

namespace {

// What three 0.187's GLTFLoader imports, as read in the package: three.module.js imports
// ./three.core.js; GLTFLoader.js imports 'three', ../utils/BufferGeometryUtils.js and
// ../utils/SkeletonUtils.js, which import 'three'. `key` is the path in the package, the name
// viewer.js resolves imports against; `site` the file in SITE/viewer/, in loading order.
struct ViewerFile {
  const char* key;
  const char* site;
};
constexpr ViewerFile kFiles[] = {
    {"build/three.core.js", "three.core.js.js"},
    {"build/three.module.js", "three.module.js.js"},
    {"examples/jsm/utils/BufferGeometryUtils.js", "BufferGeometryUtils.js.js"},
    {"examples/jsm/utils/SkeletonUtils.js", "SkeletonUtils.js.js"},
    {"examples/jsm/loaders/GLTFLoader.js", "GLTFLoader.js.js"},
};
constexpr uint64_t kMaxSource = uint64_t{32} << 20;  // three.core.js is 1.5 MB

std::string_view viewer_js();

void remove_viewer(const fs::path& site) {
  std::error_code ec;
  for (const ViewerFile& f : kFiles) fs::remove(site / "viewer" / f.site, ec);
  fs::remove(site / "viewer" / "viewer.js", ec);
  fs::remove(site / "viewer", ec);  // only when empty: nothing else of anyone's goes
}

}  // namespace

std::string viewer_missing(const fs::path& dir) {
  std::error_code ec;
  for (const ViewerFile& f : kFiles)
    if (!fs::is_regular_file(dir / f.key, ec)) return f.key;
  return {};
}

std::string wrap_source(const std::string& key, std::string_view source) {
  using nlohmann::json;
  // ensure_ascii: the script is ASCII whatever three holds; bad UTF-8 becomes U+FFFD.
  const auto quote = [](std::string_view s) {
    return json(std::string(s)).dump(-1, ' ', true, json::error_handler_t::replace);
  };
  return "window.md2Sources = window.md2Sources || {};\nmd2Sources[" + quote(key) + "] = " + quote(source) + ";\n";
}

std::string glb_script(std::span<const std::byte> glb) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out = "window.md2Glb = \"";
  out.reserve(out.size() + glb.size() / 3 * 4 + 8);
  for (std::size_t i = 0; i < glb.size(); i += 3) {
    uint32_t v = static_cast<uint32_t>(glb[i]) << 16;
    if (i + 1 < glb.size()) v |= static_cast<uint32_t>(glb[i + 1]) << 8;
    if (i + 2 < glb.size()) v |= static_cast<uint32_t>(glb[i + 2]);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < glb.size() ? digits[(v >> 6) & 63] : '=';
    out += i + 2 < glb.size() ? digits[v & 63] : '=';
  }
  return out + "\";\n";
}

bool write_viewer(CatalogRun& run, Context& ctx) {
  if (run.o.viewer.empty()) {
    remove_viewer(run.site);
    return true;
  }
  std::error_code ec;
  fs::create_directories(run.site / "viewer", ec);
  for (const ViewerFile& f : kFiles) {
    const fs::path from = fs::path(run.o.viewer) / f.key;
    const ReadResult r = read_file(from, kMaxSource);
    if (!r.error.empty()) {
      report_code(ctx.err, from.string(), CliCode::IO_READ) << r.error << '\n';
      return false;
    }
    const std::string_view text(reinterpret_cast<const char*>(r.bytes.data()), r.bytes.size());
    if (!put_if_changed(run, std::string("viewer/") + f.site, wrap_source(f.key, text), ctx)) return false;
  }
  return put_if_changed(run, "viewer/viewer.js", viewer_js(), ctx);
}

std::string viewer_section(const CatalogEntry& e) {
  if (e.glb_js.empty()) return {};
  std::string h =
      "<section id=\"viewer\" data-state=\"loading\"><h2>3D view</h2>\n<canvas width=\"512\" height=\"512\">"
      "</canvas>\n<p><label>Clip <select id=\"clip\"></select></label> <label>Skin <select id=\"variant\">"
      "</select></label> <label><input id=\"play\" type=\"checkbox\" checked> play</label> "
      "<span id=\"viewer-status\">loading</span></p></section>\n";
  for (const ViewerFile& f : kFiles) h += "<script src=\"../viewer/" + url_path(f.site) + "\"></script>\n";
  h += "<script src=\"" + url_path(e.glb_js.substr(e.glb_js.find('/') + 1)) + "\"></script>\n";
  return h + "<script src=\"../viewer/viewer.js\"></script>\n";
}

namespace {

// Written for the page, like catalog.js. data-state on #viewer says where it is (loading,
// ready, error) for a person and for the browser test.
std::string_view viewer_js() {
  return R"js('use strict';
(function () {
  const box = document.getElementById('viewer');
  if (!box) return;
  const status = document.getElementById('viewer-status');
  const sources = window.md2Sources || {};
  const urls = {};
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
  function glb() {
    const s = atob(window.md2Glb);
    const b = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) b[i] = s.charCodeAt(i);
    return b.buffer;
  }
  // The camera frames the bounds of the first pose, from the front and a little above.
  function stage(THREE, gltf, canvas) {
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x3b4049);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x707070, 2.5));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, 2, 3);
    scene.add(sun, gltf.scene);
    const bounds = new THREE.Box3().setFromObject(gltf.scene);
    const centre = bounds.getCenter(new THREE.Vector3());
    const r = bounds.getSize(new THREE.Vector3()).length() / 2 || 1;
    const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, r / 100, r * 100);
    camera.position.copy(centre).add(new THREE.Vector3(r * 1.2, r * 0.6, r * 2.2));
    camera.lookAt(centre);
    return { scene: scene, camera: camera };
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
  try {
    Promise.all([import(moduleUrl('build/three.module.js')), import(moduleUrl('examples/jsm/loaders/GLTFLoader.js'))])
      .then(function (m) {
        new m[1].GLTFLoader().parse(glb(), '', function (gltf) {
          try { show(m[0], gltf); } catch (e) { fail(e); }
        }, fail);
      }, fail);
  } catch (e) {
    fail(e);
  }
})();
)js";
}

}  // namespace
}  // namespace md2tool
