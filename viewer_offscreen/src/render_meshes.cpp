#include <vtrecon/viewer_offscreen/render_meshes.hpp>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace {

// OSMesa's frame buffer limit, and a budget for colour + depth of the supersampled frame (4 + 4 bytes per pixel).
constexpr int kOsmesaMaxSide = 16384;
constexpr double kMaxFrameBytes = 256.0 * 1024 * 1024;

struct View {
  Eigen::Vector3d eye, right, up, back;  // back: from the scene towards the eye
  Eigen::Vector3d to_eye(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - eye;
    return {d.dot(right), d.dot(up), d.dot(back)};
  }
  Eigen::Vector3d dir_to_eye(const Eigen::Vector3d& n) const { return {n.dot(right), n.dot(up), n.dot(back)}; }
};

View make_view(const Camera& c) {
  View v;
  v.eye = c.eye;
  v.back = (c.eye - c.target).normalized();
  v.right = c.up.cross(v.back).normalized();
  v.up = v.back.cross(v.right);
  return v;
}

struct Vertex {
  float p[3];
  float n[3];
  float c[4];
};

void validate_mesh(const MeshDraw& d, std::size_t index) {
  const std::string where = "render: mesh " + std::to_string(index) + (d.mesh ? " '" + d.mesh->name + "'" : "");
  if (!d.mesh) throw InputError(where + " is null; expected a mesh");
  const TriMesh& m = *d.mesh;
  if (!m.V.allFinite()) throw InputError(where + " has non-finite vertex coordinates");
  if (m.F.rows() > 0 && (m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.V.rows()))
    throw InputError(where + " has a face index out of range (0.." + std::to_string(m.V.rows() - 1) + ")");
  if (!d.face_colors.empty() && d.face_colors.size() != static_cast<std::size_t>(m.F.rows()))
    throw InputError(where + ": face_colors has " + std::to_string(d.face_colors.size()) +
                     " entries; expected one per face (" + std::to_string(m.F.rows()) + ") or none");
  if (!(d.opacity >= 0.0 && d.opacity <= 1.0))
    throw InputError(where + ": opacity " + std::to_string(d.opacity) + " is out of range; expected 0..1");
}

// Per-corner normals (3 per face, eye coordinates): area-weighted average of the faces around the corner's vertex
// whose normals lie within the crease angle of this face's, so smooth surfaces shade smoothly and boxes stay flat.
void append_mesh(const MeshDraw& d, const View& view, std::vector<Vertex>& out, float alpha) {
  const TriMesh& m = *d.mesh;
  const int nf = m.num_faces(), nv = m.num_vertices();
  if (nf == 0) return;
  std::vector<Eigen::Vector3d> P(nv);
  for (int i = 0; i < nv; ++i) P[i] = view.to_eye(m.V.row(i).transpose());
  std::vector<Eigen::Vector3d> fn(nf), fu(nf);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d& a = P[m.F(f, 0)];
    fn[f] = (P[m.F(f, 1)] - a).cross(P[m.F(f, 2)] - a);
    const double len = fn[f].norm();
    fu[f] = len > 0 ? Eigen::Vector3d(fn[f] / len) : Eigen::Vector3d::Zero();
  }
  // vertex -> incident faces (CSR)
  std::vector<int> start(nv + 1, 0), inc(3 * static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++start[m.F(f, k) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) inc[fill[m.F(f, k)]++] = f;
  const double cos_crease = std::cos(std::clamp(d.crease_deg, 0.0, 180.0) * M_PI / 180.0);

  out.reserve(out.size() + 3 * static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const Rgb col = d.face_colors.empty() ? d.color : d.face_colors[f];
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(f, k);
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int j = start[v]; j < start[v + 1]; ++j) {
        const int g = inc[j];
        if (fu[g].dot(fu[f]) >= cos_crease - 1e-12) n += fn[g];
      }
      if (n.norm() == 0) n = fn[f];
      if (n.norm() == 0) n = Eigen::Vector3d::UnitZ();
      n.normalize();
      Vertex vx;
      for (int c = 0; c < 3; ++c) {
        vx.p[c] = static_cast<float>(P[v](c));
        vx.n[c] = static_cast<float>(n(c));
      }
      vx.c[0] = static_cast<float>(col.r);
      vx.c[1] = static_cast<float>(col.g);
      vx.c[2] = static_cast<float>(col.b);
      vx.c[3] = alpha;
      out.push_back(vx);
    }
  }
}

void draw_vertices(const std::vector<Vertex>& v, GLenum mode) {
  if (v.empty()) return;
  glVertexPointer(3, GL_FLOAT, sizeof(Vertex), v[0].p);
  glNormalPointer(GL_FLOAT, sizeof(Vertex), v[0].n);
  glColorPointer(4, GL_FLOAT, sizeof(Vertex), v[0].c);
  glDrawArrays(mode, 0, static_cast<GLsizei>(v.size()));
}

std::array<Eigen::Vector3d, 4> plane_corners(const PlaneDraw& p) {
  const Eigen::Vector3d o = p.plane.origin, u = p.plane.u * p.half_u, v = p.plane.v * p.half_v;
  return {o - u - v, o + u - v, o + u + v, o - u + v};
}

void validate_input(const RenderInput& input) {
  for (std::size_t i = 0; i < input.meshes.size(); ++i) validate_mesh(input.meshes[i], i);
  for (std::size_t i = 0; i < input.planes.size(); ++i) {
    const PlaneDraw& p = input.planes[i];
    if (!p.plane.origin.allFinite() || !p.plane.u.allFinite() || !p.plane.v.allFinite() ||
        !(p.half_u > 0 && p.half_v > 0 && std::isfinite(p.half_u) && std::isfinite(p.half_v)))
      throw InputError("render: plane " + std::to_string(i) + " needs a finite origin and frame and half sizes > 0");
  }
  for (std::size_t i = 0; i < input.lines.size(); ++i)
    for (const auto& p : input.lines[i].points)
      if (!p.allFinite()) throw InputError("render: line " + std::to_string(i) + " has a non-finite point");
}

// The supersampling factor: as asked (1..8), lowered until the frame fits OSMesa's side limit and the memory budget.
int supersample_factor(const RenderOptions& opt) {
  int k = std::clamp(opt.supersample, 1, 8);
  while (k > 1 && (opt.width * k > kOsmesaMaxSide || opt.height * k > kOsmesaMaxSide ||
                   8.0 * opt.width * opt.height * k * k > kMaxFrameBytes))
    --k;
  return k;
}

// A W x H RGBA frame buffer of `ctx` (cleared), rows bottom-up; `renderer` is set to GL_RENDERER on first use.
void bind_frame_buffer(OSMesaContext ctx, std::vector<std::uint8_t>& buffer, int W, int H, std::string& renderer) {
  buffer.assign(static_cast<std::size_t>(W) * H * 4, 0);
  if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H))
    throw RunError("render: OSMesa could not bind a " + std::to_string(W) + "x" + std::to_string(H) + " frame buffer");
  if (renderer.empty()) {
    const GLubyte* r = glGetString(GL_RENDERER);
    renderer = r ? reinterpret_cast<const char*>(r) : "unknown";
  }
  OSMesaPixelStore(OSMESA_Y_UP, 1);
}

// Clip distances from the drawn geometry, so depth precision is spent where the geometry is (unless the camera
// gives valid ones).
std::pair<double, double> clip_range(const RenderInput& input, const Camera& camera, const View& view) {
  double znear = camera.near_mm, zfar = camera.far_mm;
  if (!(znear > 0 && zfar > znear)) {
    const Eigen::AlignedBox3d b = input.bounds();
    double dmin = 1.0, dmax = 2.0;
    if (!b.isEmpty()) {
      dmin = std::numeric_limits<double>::infinity();
      dmax = -dmin;
      for (int i = 0; i < 8; ++i) {
        const double depth = -view.to_eye(b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i))).z();
        dmin = std::min(dmin, depth);
        dmax = std::max(dmax, depth);
      }
      const double pad = 0.01 * b.sizes().norm() + 1e-3;
      dmin -= pad;
      dmax += pad;
    }
    if (camera.orthographic) {
      znear = dmin;
      zfar = dmax;
    } else {
      zfar = std::max(dmax, 1e-3);
      znear = std::max(dmin, zfar * 1e-4);
    }
    if (!(zfar > znear)) zfar = znear + 1.0;
  }
  return {znear, zfar};
}

// Viewport, background, and the projection (orthographic or perspective) with an identity model-view: vertices
// are transformed to eye coordinates on the CPU, in double precision.
void set_projection(const Camera& camera, const RenderOptions& opt, int W, int H, double znear, double zfar) {
  glViewport(0, 0, W, H);
  glClearColor(static_cast<float>(opt.background.r), static_cast<float>(opt.background.g),
               static_cast<float>(opt.background.b), 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double aspect = static_cast<double>(opt.width) / opt.height;
  if (camera.orthographic) {
    const double hh = 0.5 * camera.ortho_height, hw = hh * aspect;
    glOrtho(-hw, hw, -hh, hh, znear, zfar);
  } else {
    const double top = znear * std::tan(camera.fov_deg * M_PI / 360.0), right = top * aspect;
    glFrustum(-right, right, -top, top, znear, zfar);
  }
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
}

// Depth test, two-sided diffuse + ambient lighting from the camera's light direction (lighting::), colour from the
// vertex arrays.
void set_lighting_state() {
  glDisable(GL_DITHER);  // dithering would add a position-dependent pattern to flat colours
  glDisable(GL_MULTISAMPLE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  const GLfloat amb[4] = {float(lighting::ambient), float(lighting::ambient), float(lighting::ambient), 1.0f};
  const GLfloat dif[4] = {float(lighting::diffuse), float(lighting::diffuse), float(lighting::diffuse), 1.0f};
  const GLfloat zero[4] = {0, 0, 0, 1};
  const GLfloat pos[4] = {float(lighting::light_dir_camera[0]), float(lighting::light_dir_camera[1]),
                          float(lighting::light_dir_camera[2]), 0.0f};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);  // open sheets (pharynx wall) are seen from both sides
  glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, dif);
  glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
  glLightfv(GL_LIGHT0, GL_POSITION, pos);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, zero);
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, zero);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glDisable(GL_CULL_FACE);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
}

// Opaque meshes, pushed back in depth so lines on them (section outlines) win the depth test. Returns the
// triangles of the see-through meshes, drawn last; counts every mesh's triangles in `triangles`.
std::vector<Vertex> draw_opaque_meshes(const RenderInput& input, const View& view, long& triangles) {
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  std::vector<Vertex> verts, transparent;
  for (const MeshDraw& d : input.meshes) {
    std::vector<Vertex>& dst = d.opacity < 1.0 ? transparent : verts;
    append_mesh(d, view, dst, static_cast<float>(d.opacity));
    triangles += d.mesh->num_faces();
  }
  draw_vertices(verts, GL_TRIANGLES);
  return transparent;
}

// One polyline, unlit, `width_px` wide at output scale (k: the supersampling factor).
void draw_line(const std::vector<Eigen::Vector3d>& pts, bool closed, Rgb c, double width_px, const View& view, int k,
               const GLfloat wrange[2]) {
  if (pts.size() < 2) return;
  std::vector<Vertex> lv;
  lv.reserve(pts.size());
  for (const auto& p : pts) {
    const Eigen::Vector3d e = view.to_eye(p);
    lv.push_back({{float(e.x()), float(e.y()), float(e.z())}, {0, 0, 1}, {float(c.r), float(c.g), float(c.b), 1}});
  }
  glLineWidth(std::clamp(static_cast<float>(width_px * k), wrange[0], wrange[1]));
  draw_vertices(lv, closed ? GL_LINE_LOOP : GL_LINE_STRIP);
}

// Lines and plane outlines: unlit, constant width at output scale.
void draw_lines(const RenderInput& input, const View& view, int k) {
  glDisable(GL_LIGHTING);
  glDisable(GL_POLYGON_OFFSET_FILL);
  GLfloat wrange[2] = {1, 1};
  glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, wrange);
  for (const LineDraw& l : input.lines) draw_line(l.points, l.closed, l.color, l.width_px, view, k, wrange);
  for (const PlaneDraw& p : input.planes)
    if (p.outline) {
      const auto c = plane_corners(p);
      draw_line({c.begin(), c.end()}, true, p.color, 1.0, view, k, wrange);
    }
}

// Each plane as two see-through triangles, the normal from the winding, so GL's two-sided lighting agrees with it
// whatever the plane's handedness.
void append_planes(const RenderInput& input, const View& view, std::vector<Vertex>& transparent, long& triangles) {
  for (const PlaneDraw& p : input.planes) {
    const auto c = plane_corners(p);
    std::array<Eigen::Vector3d, 4> ce;
    for (int i = 0; i < 4; ++i) ce[i] = view.to_eye(c[i]);
    const Eigen::Vector3d n = (ce[1] - ce[0]).cross(ce[2] - ce[0]).normalized();
    const int tri[6] = {0, 1, 2, 0, 2, 3};
    for (int i : tri) {
      const Eigen::Vector3d& e = ce[i];
      transparent.push_back({{float(e.x()), float(e.y()), float(e.z())},
                             {float(n.x()), float(n.y()), float(n.z())},
                             {float(p.color.r), float(p.color.g), float(p.color.b), float(p.opacity)}});
    }
    triangles += 2;
  }
}

// Transparent triangles (meshes and planes), far to near, blended, not writing depth.
void draw_transparent(const std::vector<Vertex>& transparent) {
  if (transparent.empty()) return;
  const std::size_t nt = transparent.size() / 3;
  std::vector<std::pair<float, std::uint32_t>> order(nt);
  for (std::size_t t = 0; t < nt; ++t)
    order[t] = {transparent[3 * t].p[2] + transparent[3 * t + 1].p[2] + transparent[3 * t + 2].p[2],
                static_cast<std::uint32_t>(t)};
  std::sort(order.begin(), order.end());  // ascending eye z: farthest first; ties broken by index
  std::vector<Vertex> sorted;
  sorted.reserve(transparent.size());
  for (const auto& o : order)
    for (int j = 0; j < 3; ++j) sorted.push_back(transparent[3 * o.second + j]);
  glEnable(GL_LIGHTING);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  draw_vertices(sorted, GL_TRIANGLES);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

// Waits for the drawing, checks GL's error flag and releases the vertex arrays.
void finish_drawing() {
  glFinish();
  const GLenum err = glGetError();
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
  if (err != GL_NO_ERROR) throw RunError("render: OpenGL error " + std::to_string(err) + " while drawing");
}

// Box filter k x k of the W-wide RGBA frame down to the output size, bottom-up rows to top-down, with rounding in
// integers.
void downsample(const std::uint8_t* buf, int W, int k, const RenderOptions& opt, Image& image) {
  image.width = opt.width;
  image.height = opt.height;
  image.rgb.resize(static_cast<std::size_t>(opt.width) * opt.height * 3);
  const std::uint32_t kk = static_cast<std::uint32_t>(k * k);
  for (int y = 0; y < opt.height; ++y) {
    const int src_y0 = (opt.height - 1 - y) * k;
    std::uint8_t* dst = image.rgb.data() + static_cast<std::size_t>(y) * opt.width * 3;
    for (int x = 0; x < opt.width; ++x) {
      std::uint32_t s[3] = {0, 0, 0};
      for (int dy = 0; dy < k; ++dy) {
        const std::uint8_t* row =
            buf + (static_cast<std::size_t>(src_y0 + dy) * W + static_cast<std::size_t>(x) * k) * 4;
        for (int dx = 0; dx < k; ++dx)
          for (int c = 0; c < 3; ++c) s[c] += row[4 * dx + c];
      }
      for (int c = 0; c < 3; ++c) dst[3 * x + c] = static_cast<std::uint8_t>((s[c] + kk / 2) / kk);
    }
  }
}

}  // namespace

Eigen::AlignedBox3d RenderInput::bounds() const {
  Eigen::AlignedBox3d b;
  for (const MeshDraw& d : meshes)
    if (d.mesh)
      for (int i = 0; i < d.mesh->num_vertices(); ++i) b.extend(d.mesh->V.row(i).transpose());
  for (const PlaneDraw& p : planes)
    for (const auto& c : plane_corners(p)) b.extend(c);
  for (const LineDraw& l : lines)
    for (const auto& c : l.points) b.extend(c);
  return b;
}

struct OffscreenRenderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;
  std::string renderer;
};

OffscreenRenderer::OffscreenRenderer() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx) throw RunError("render: OSMesa could not create an off-screen OpenGL context");
}

OffscreenRenderer::~OffscreenRenderer() {
  if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

RenderResult OffscreenRenderer::render(const RenderInput& input, const Camera& camera, const RenderOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  check_image_size(opt.width, opt.height, "render");
  check_camera(camera, "render");
  validate_input(input);
  const int k = supersample_factor(opt);
  const int W = opt.width * k, H = opt.height * k;
  bind_frame_buffer(impl_->ctx, impl_->buffer, W, H, impl_->renderer);

  const View view = make_view(camera);
  const auto [znear, zfar] = clip_range(input, camera, view);
  set_projection(camera, opt, W, H, znear, zfar);
  set_lighting_state();

  RenderResult res;
  res.supersample_used = k;
  std::vector<Vertex> transparent = draw_opaque_meshes(input, view, res.triangles);
  draw_lines(input, view, k);
  append_planes(input, view, transparent, res.triangles);
  draw_transparent(transparent);
  finish_drawing();

  downsample(impl_->buffer.data(), W, k, opt, res.image);
  res.renderer = impl_->renderer;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

RenderResult render_meshes(const RenderInput& input, const Camera& camera, const RenderOptions& options) {
  OffscreenRenderer r;
  return r.render(input, camera, options);
}

}  // namespace vtrecon
