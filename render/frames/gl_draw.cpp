// The GL pass: unit meshes in static buffers, one program per primitive kind, per-frame lines.
#include "render/frames/gl_draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/gl/gl.hpp"
#include "render/frames/shaders_embedded.hpp"

namespace marsadcs {

namespace {

constexpr float kPif = float(kPi);
// Spheres smaller than this on screen [px radius] are drawn with the 32 x 16 mesh: its facets
// are then under half a pixel off the true outline.
constexpr float kSmallSpherePx = 40.0f;

struct Vertex {
  glm::vec3 pos, normal;
  glm::vec2 uv{0.0f};  // map coordinates (sphere only): u = lon / 2 pi + 1/2, v = colatitude / pi
};

struct MeshData {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
};

// Appends a quad (two triangles) of four vertices sharing one normal.
void quad(MeshData& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 n) {
  const auto base = std::uint32_t(m.vertices.size());
  for (const auto& p : {a, b, c, d}) m.vertices.push_back({p, n, {}});
  for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + k);
}

// UV sphere of radius 1 (positions double as normals); the seam column is duplicated with
// u = 1.5 vs 0.5 (the texture repeats), so interpolated map coordinates never jump.
MeshData sphere_mesh(int slices, int stacks) {
  MeshData m;
  for (int j = 0; j <= stacks; ++j) {
    const float th = kPif * j / stacks;
    for (int i = 0; i <= slices; ++i) {
      const float ph = 2 * kPif * i / slices;
      const glm::vec3 p(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      m.vertices.push_back({p, p, {float(i) / slices + 0.5f, float(j) / stacks}});
    }
  }
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = j * (slices + 1) + i, b = a + slices + 1;
      for (std::uint32_t k : {a, b, a + 1, a + 1, b, b + 1}) m.indices.push_back(k);
    }
  return m;
}

// Cube [-0.5, 0.5]^3 with face normals.
MeshData box_mesh() {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis)
    for (float s : {-1.0f, 1.0f}) {
      glm::vec3 n(0), u(0), v(0);
      n[axis] = s;
      u[(axis + 1) % 3] = 0.5f;
      v[(axis + 2) % 3] = 0.5f * s;
      const glm::vec3 c = 0.5f * n;
      quad(m, c - u - v, c + u - v, c + u + v, c - u + v, n);
    }
  return m;
}

// Cylinder (cone_tip = false) or cone (true) of radius 1 along +z, z in [0, 1], with a base cap
// (and a top cap for the cylinder).
MeshData round_mesh(bool cone_tip, int segments = 40) {
  MeshData m;
  const float slope = cone_tip ? 1.0f : 0.0f;  // normal z-component before normalising
  for (int i = 0; i < segments; ++i) {
    const float a0 = 2 * kPif * i / segments, a1 = 2 * kPif * (i + 1) / segments;
    const glm::vec3 r0(std::cos(a0), std::sin(a0), 0), r1(std::cos(a1), std::sin(a1), 0);
    const glm::vec3 top0 = cone_tip ? glm::vec3(0, 0, 1) : r0 + glm::vec3(0, 0, 1);
    const glm::vec3 top1 = cone_tip ? glm::vec3(0, 0, 1) : r1 + glm::vec3(0, 0, 1);
    // Side with smooth normals per edge.
    const auto base = std::uint32_t(m.vertices.size());
    const glm::vec3 n0 = glm::normalize(r0 + glm::vec3(0, 0, slope)), n1 = glm::normalize(r1 + glm::vec3(0, 0, slope));
    m.vertices.push_back({r0, n0, {}});
    m.vertices.push_back({r1, n1, {}});
    m.vertices.push_back({top1, n1, {}});
    m.vertices.push_back({top0, n0, {}});
    for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + k);
    // Caps as fans of triangles (degenerate quads).
    quad(m, glm::vec3(0), r1, r0, r0, glm::vec3(0, 0, -1));
    if (!cone_tip) quad(m, glm::vec3(0, 0, 1), top0, top1, top1, glm::vec3(0, 0, 1));
  }
  return m;
}

GLuint compile(GLenum type, const char* src, const char* name) {
  const GLuint sh = glCreateShader(type);
  glShaderSource(sh, 1, &src, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(sh, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader ") + name + " does not compile: " + log);
  }
  return sh;
}

GLuint program(const char* vs, const char* gs, const char* fs, const char* name) {
  const GLuint p = glCreateProgram();
  std::vector<GLuint> shaders = {compile(GL_VERTEX_SHADER, vs, name), compile(GL_FRAGMENT_SHADER, fs, name)};
  if (gs) shaders.push_back(compile(GL_GEOMETRY_SHADER, gs, name));
  for (GLuint s : shaders) glAttachShader(p, s);
  glLinkProgram(p);
  for (GLuint s : shaders) glDeleteShader(s);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader program ") + name + " does not link: " + log);
  }
  return p;
}

// "Over" compositing: colour by source alpha; destination alpha stays 1 over an opaque
// background (a plain glBlendFunc would store a*a + (1 - a) there, i.e. < 255 in the PNG).
void blend_over() { glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA); }

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
};

GpuMesh upload(const MeshData& m) {
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(m.vertices.size() * sizeof(Vertex)), m.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * 4), m.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(sizeof(glm::vec3)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(2 * sizeof(glm::vec3)));
  g.count = GLsizei(m.indices.size());
  glBindVertexArray(0);
  return g;
}

struct LineVertex {
  glm::vec3 pos;
  glm::vec4 color;
  float dist;
};

// A resolved draw call of the line program.
struct LineDraw {
  GLint first;
  GLsizei count;
  float width, dash, bias;
  bool depth_test;
};

}  // namespace

struct GlDrawer::Impl {
  GLuint mesh_prog = 0, line_prog = 0, star_prog = 0;
  GpuMesh meshes[4];  // indexed by MeshKind
  GpuMesh small_sphere;  // coarse sphere for spheres that cover few pixels
  GLuint map_tex = 0;
  GLuint line_vao = 0, line_vbo = 0;
  GLuint star_vao = 0, star_vbo = 0;
  GLsizei star_count = 0;
  std::vector<LineVertex> line_vertices;  // reused every frame
  std::vector<LineDraw> line_draws;
  std::vector<MeshItem> solid, translucent;

  void make_stars() {
    // Fixed pseudo-random stars (LCG): direction, point size [px], brightness.
    std::vector<float> data;
    std::uint32_t state = 12345u;
    const auto next = [&] {
      state = state * 1664525u + 1013904223u;
      return (state >> 8) / float(1u << 24);
    };
    for (int k = 0; k < 900; ++k) {
      const float z = 2 * next() - 1, a = 2 * kPif * next(), s = std::sqrt(1 - z * z);
      const float m = next();
      data.insert(data.end(), {s * std::cos(a), s * std::sin(a), z, m > 0.97f ? 2.5f : 1.5f,
                               0.25f + 0.75f * m * m * m});
    }
    star_count = 900;
    glGenVertexArrays(1, &star_vao);
    glBindVertexArray(star_vao);
    glGenBuffers(1, &star_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, star_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * 4), data.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 20, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 20, reinterpret_cast<void*>(12));
    glBindVertexArray(0);
  }

  void make_line_buffer() {
    glGenVertexArrays(1, &line_vao);
    glBindVertexArray(line_vao);
    glGenBuffers(1, &line_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(12));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(28));
    glBindVertexArray(0);
  }

  void upload_map(const Image& map) {
    glGenTextures(1, &map_tex);
    glBindTexture(GL_TEXTURE_2D, map_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, map.width, map.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, map.rgba.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  // Arrows become meshes (solid) or a dashed line plus a translucent cone (reference).
  void expand_arrow(const ArrowItem& a, std::vector<MeshItem>& out, std::vector<LineItem>& lines) const {
    const glm::vec3 d = a.tip - a.origin;
    const float len = glm::length(d);
    if (len <= 0) return;
    const glm::vec3 z = d / len;
    const glm::vec3 helper = std::abs(z.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 x = glm::normalize(glm::cross(helper, z)), y = glm::cross(z, x);
    const auto placed = [&](const glm::vec3& at, float radius, float length) {
      glm::mat4 m(1.0f);
      m[0] = glm::vec4(x * radius, 0);
      m[1] = glm::vec4(y * radius, 0);
      m[2] = glm::vec4(z * length, 0);
      m[3] = glm::vec4(at, 1);
      return m;
    };
    const float head = a.dashed ? 0.14f * len : std::min(0.25f * len, 7.0f * a.radius);
    const float head_r = a.dashed ? 0.045f * len : 2.4f * a.radius;
    const glm::vec3 head_base = a.tip - head * z;
    const Material mat = a.role == ArrowRole::sun ? Material::unlit : Material::lit;
    out.push_back({MeshKind::cone, placed(head_base, head_r, head), a.color, mat});
    if (a.dashed) {
      lines.push_back({{a.origin, head_base}, {a.color}, a.radius, len / 10.0f, true});
    } else {
      out.push_back({MeshKind::cylinder, placed(a.origin, a.radius, len - head), a.color, mat});
    }
  }

  // Screen radius [px] of a sphere item (its largest axis scale) seen at its centre's depth;
  // px_per_unit: projected pixels per world unit at unit view depth.
  static float projected_radius_px(const MeshItem& m, const glm::mat4& view_proj, float px_per_unit) {
    const float w = (view_proj * m.model[3]).w;
    const float r = std::max({glm::length(glm::vec3(m.model[0])), glm::length(glm::vec3(m.model[1])),
                              glm::length(glm::vec3(m.model[2]))});
    return w <= r ? 1e9f : r * px_per_unit / (w - r);
  }

  void draw_meshes(const std::vector<MeshItem>& items, const glm::mat4& view_proj, float px_per_unit) {
    glUseProgram(mesh_prog);
    glUniformMatrix4fv(glGetUniformLocation(mesh_prog, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    const GLint loc_model = glGetUniformLocation(mesh_prog, "u_model");
    const GLint loc_normal = glGetUniformLocation(mesh_prog, "u_normal_matrix");
    const GLint loc_color = glGetUniformLocation(mesh_prog, "u_color");
    const GLint loc_material = glGetUniformLocation(mesh_prog, "u_material");
    const GLint loc_sunlight = glGetUniformLocation(mesh_prog, "u_sunlight");
    for (const MeshItem& m : items) {
      const glm::mat3 normal = glm::inverseTranspose(glm::mat3(m.model));
      glUniformMatrix4fv(loc_model, 1, GL_FALSE, glm::value_ptr(m.model));
      glUniformMatrix3fv(loc_normal, 1, GL_FALSE, glm::value_ptr(normal));
      glUniform4fv(loc_color, 1, glm::value_ptr(m.color));
      glUniform1i(loc_material, int(m.material));
      glUniform1f(loc_sunlight, m.sunlight);
      // Spheres are closed and wound counter-clockwise seen from outside: their back halves are
      // culled before rasterization.
      const bool sphere = m.kind == MeshKind::sphere;
      if (sphere) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
      const GpuMesh& g = sphere && projected_radius_px(m, view_proj, px_per_unit) < kSmallSpherePx ? small_sphere
                                                                                         : meshes[int(m.kind)];
      glBindVertexArray(g.vao);
      glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
    }
    glDisable(GL_CULL_FACE);
  }

  void draw_lines(const std::vector<LineItem>& lines, const glm::mat4& view_proj, const Viewport& vp) {
    // All polylines in one buffer, one draw call per polyline.
    line_vertices.clear();
    line_draws.clear();
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const LineItem& l = lines[k];
      if (l.points.size() < 2 || l.colors.empty()) continue;
      const auto first = GLint(line_vertices.size());
      float dist = 0;
      for (std::size_t j = 0; j < l.points.size(); ++j) {
        if (j) dist += glm::length(l.points[j] - l.points[j - 1]);
        line_vertices.push_back({l.points[j], l.colors[std::min(j, l.colors.size() - 1)], dist});
      }
      // Later lines win over earlier coplanar ones.
      line_draws.push_back({first, GLsizei(l.points.size()), l.width_px, l.dash_period, 2e-5f * float(k + 1),
                            l.depth_test});
    }
    if (line_draws.empty()) return;
    glBindVertexArray(line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(line_vertices.size() * sizeof(LineVertex)), line_vertices.data(),
                 GL_STREAM_DRAW);
    glUseProgram(line_prog);
    glUniformMatrix4fv(glGetUniformLocation(line_prog, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform2f(glGetUniformLocation(line_prog, "u_viewport"), float(vp.w), float(vp.h));
    const GLint loc_width = glGetUniformLocation(line_prog, "u_width");
    const GLint loc_dash = glGetUniformLocation(line_prog, "u_dash");
    const GLint loc_bias = glGetUniformLocation(line_prog, "u_depth_bias");
    for (const LineDraw& d : line_draws) {
      glUniform1f(loc_width, d.width);
      glUniform1f(loc_dash, d.dash);
      glUniform1f(loc_bias, d.bias);
      if (d.depth_test) glEnable(GL_DEPTH_TEST); else glDisable(GL_DEPTH_TEST);
      glDrawArrays(GL_LINE_STRIP, d.first, d.count);
    }
    glEnable(GL_DEPTH_TEST);
  }

  void draw_stars(const glm::mat4& view, const glm::mat4& proj) {
    glm::mat4 rot = glm::mat4(glm::mat3(view));
    const glm::mat4 m = proj * rot;
    glUseProgram(star_prog);
    glUniformMatrix4fv(glGetUniformLocation(star_prog, "u_rot_proj"), 1, GL_FALSE, glm::value_ptr(m));
    glDepthMask(GL_FALSE);
    glBindVertexArray(star_vao);
    glDrawArrays(GL_POINTS, 0, star_count);
    glDepthMask(GL_TRUE);
  }
};

GlDrawer::GlDrawer(const Image& mars_map) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.mesh_prog = program(kShader_mesh_vert, nullptr, kShader_mesh_frag, "mesh");
  d.line_prog = program(kShader_line_vert, kShader_line_geom, kShader_line_frag, "line");
  d.star_prog = program(kShader_stars_vert, nullptr, kShader_stars_frag, "stars");
  d.meshes[int(MeshKind::sphere)] = upload(sphere_mesh(128, 64));
  d.small_sphere = upload(sphere_mesh(32, 16));
  d.meshes[int(MeshKind::box)] = upload(box_mesh());
  d.meshes[int(MeshKind::cylinder)] = upload(round_mesh(false));
  d.meshes[int(MeshKind::cone)] = upload(round_mesh(true));
  d.upload_map(mars_map);
  d.make_stars();
  d.make_line_buffer();
  glUseProgram(d.mesh_prog);
  glUniform1i(glGetUniformLocation(d.mesh_prog, "u_map"), 0);
}

GlDrawer::~GlDrawer() {
  Impl& d = *impl_;
  for (GpuMesh* gp : {&d.meshes[0], &d.meshes[1], &d.meshes[2], &d.meshes[3], &d.small_sphere}) {
    GpuMesh& g = *gp;
    glDeleteBuffers(1, &g.vbo);
    glDeleteBuffers(1, &g.ibo);
    glDeleteVertexArrays(1, &g.vao);
  }
  glDeleteBuffers(1, &d.line_vbo);
  glDeleteVertexArrays(1, &d.line_vao);
  glDeleteBuffers(1, &d.star_vbo);
  glDeleteVertexArrays(1, &d.star_vao);
  glDeleteTextures(1, &d.map_tex);
  glDeleteProgram(d.mesh_prog);
  glDeleteProgram(d.line_prog);
  glDeleteProgram(d.star_prog);
}

void GlDrawer::draw(const Scene& s, int frame_width, int frame_height) {
  Impl& d = *impl_;
  // Viewport and scissor (GL's origin is the bottom left).
  const Viewport& vp = s.viewport;
  const int gl_y = frame_height - (vp.y + vp.h);
  glViewport(vp.x, gl_y, vp.w, vp.h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, gl_y, vp.w, vp.h);
  glClearColor(s.background.r, s.background.g, s.background.b, s.background.a);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  (void)frame_width;

  const glm::mat4 view = view_matrix(s.camera), proj = projection_matrix(s), view_proj = proj * view;
  const float px_per_unit = proj[1][1] * 0.5f * float(vp.h);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  blend_over();
  d.draw_stars(view, proj);

  // Scene-wide uniforms of the mesh program.
  glUseProgram(d.mesh_prog);
  glUniform3fv(glGetUniformLocation(d.mesh_prog, "u_sun"), 1, glm::value_ptr(s.sun_dir));
  glUniform3fv(glGetUniformLocation(d.mesh_prog, "u_eye"), 1, glm::value_ptr(s.camera.eye));
  glUniform1f(glGetUniformLocation(d.mesh_prog, "u_spin"), s.mars_spin);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, d.map_tex);

  // Sort items: opaque meshes and arrows first, then lines, then translucent and glow.
  d.solid.clear();
  d.translucent.clear();
  std::vector<LineItem> arrow_lines;
  std::vector<MeshItem> arrow_meshes;
  for (const ArrowItem& a : s.arrows) d.expand_arrow(a, arrow_meshes, arrow_lines);
  const std::vector<MeshItem>* lists[] = {&s.meshes, &arrow_meshes};
  for (const std::vector<MeshItem>* list : lists)
    for (const MeshItem& m : *list)
      (m.material == Material::glow || m.color.a < 1.0f ? d.translucent : d.solid).push_back(m);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  d.draw_meshes(d.solid, view_proj, px_per_unit);
  d.draw_lines(s.lines, view_proj, vp);
  d.draw_lines(arrow_lines, view_proj, vp);
  // Translucent surfaces test depth but do not write it; glows add light.
  glDepthMask(GL_FALSE);
  std::vector<MeshItem> glows;
  for (const MeshItem& m : d.translucent)
    if (m.material == Material::glow) glows.push_back(m);
  std::erase_if(d.translucent, [](const MeshItem& m) { return m.material == Material::glow; });
  d.draw_meshes(d.translucent, view_proj, px_per_unit);
  glBlendFunc(GL_ONE, GL_ONE);
  d.draw_meshes(glows, view_proj, px_per_unit);
  blend_over();
  glDepthMask(GL_TRUE);
  glDisable(GL_SCISSOR_TEST);
  glBindVertexArray(0);
}

}  // namespace marsadcs
