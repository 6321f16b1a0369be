// md2tool library, render part: offscreen OpenGL through EGL (libepoxy). Builds on the core.
#pragma once

#include <memory>

#include "md2/core.hpp"

namespace md2 {

// ---------------------------------------------------------------------------------------------
// Render: offscreen OpenGL through EGL with no display (surfaceless Mesa, llvmpipe without a
// GPU), a 4x multisampled framebuffer with depth, textured and lit with the model's normals.
// GL and EGL are used only in render.cpp, render_gl.cpp and render_vat.cpp.
struct RenderOptions {
  uint32_t width = 256, height = 256;
  float yaw = 35.0f;    // degrees around the vertical axis; 0 looks at the model's face (+Z)
  float pitch = 20.0f;  // degrees above the horizon
  bool ortho = false;
  bool textured = true;                                        // false: shaded grey
  std::array<float, 4> background{0.23f, 0.25f, 0.29f, 1.0f};  // alpha 0: transparent
  // The fitted points' projected silhouette, times this, fills the view on its binding axis (the
  // image's width or height) and is centred on the other, in every view.
  float margin = 1.08f;
};

class Renderer {
 public:
  // A GL context, or nullptr with `error` saying what was missing (no EGL, no surfaceless or
  // device platform, no OpenGL 3.3 context).
  static std::unique_ptr<Renderer> create(std::string& error);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  std::string description() const;  // e.g. "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe ..."
  // Several meshes in one image (a player and its weapon), each with its own frame and skin.
  struct Mesh {
    const Model* model = nullptr;
    const FloatFrame* frame = nullptr;
    const RgbaImage* skin = nullptr;  // null: shaded grey
  };
  // Draws the meshes with a camera that fits `fit` (points in Quake units): their projected
  // silhouette times options.margin fills the view. Pass every vertex of every frame an
  // animation shows (frame_points) and the camera stays put for all of it, in-betweens included:
  // lerped positions lie inside the keyframes' hull. |coordinates| up to 1e30, as decode allows.
  // Safe to call from several threads: draws are serialised and bind the context meanwhile.
  RgbaImage render(std::span<const Mesh> meshes, std::span<const glm::vec3> fit, const RenderOptions& options);
  // The same fitting the box's eight corners (e.g. a clip's union of frame bounds), which frame
  // a model less tightly than its own points when it does not fill its box; the second draws
  // one mesh.
  RgbaImage render(std::span<const Mesh> meshes, const Bounds& fit, const RenderOptions& options);
  RgbaImage render(const Model& model, const FloatFrame& frame, const Bounds& fit, const RgbaImage* skin,
                   const RenderOptions& options);

  // A vertex animation texture played as a VAT shader plays it (docs/vat.md): the static mesh
  // as the .glb holds it, the textures as read back from their files, and the rows of frames a
  // and b lerped by t in the vertex shader, the normals likewise (renormalised).
  struct VatMesh {
    std::span<const glm::vec3> positions, normals;  // POSITION, NORMAL: glTF axes, metres
    std::span<const glm::vec2> uv0, uv1;            // TEXCOORD_0 (skin), TEXCOORD_1 (VAT texel)
    std::span<const uint32_t> indices;              // counter-clockwise triangles
    const RgbaImage* skin = nullptr;                // null: shaded grey
    uint32_t width = 0, height = 0, rows_per_frame = 1;
    // RGBA float, width * height * 4, top row first; PNG texels as read (0..1).
    std::span<const float> position_texels, normal_texels;
    bool remapped = false;  // PNG: a position is min + texel * (max - min)
    glm::vec3 min{0.0f}, max{0.0f};
    bool offsets = false;        // texels are offsets from `positions`
    float scale = 1.0f / 32.0f;  // metres per Quake unit: the camera fits Quake units
    uint32_t frame_a = 0, frame_b = 0;
    float t = 0.0f;
  };
  // `fit` in Quake units, as render's. An empty image (width 0) when the mesh is not well formed
  // (attribute counts that differ, an index out of range, textures not width * height * 4
  // floats, scale <= 0) or a texture side is over the GL's GL_MAX_TEXTURE_SIZE.
  RgbaImage render_vat(const VatMesh& mesh, std::span<const glm::vec3> fit, const RenderOptions& options);

  struct State;

 private:
  explicit Renderer(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

}  // namespace md2
