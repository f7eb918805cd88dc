#include <vtrecon/geom/embree_scene.hpp>

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vtrecon/error.hpp>

namespace vtrecon {

namespace {

// Plane queries use our own BVH over the triangles' double-precision bounds rather than rtcCollide against a big
// plane quad: rtcCollide only reports pairs of overlapping float boxes (so its answer would need the same exact
// per-triangle test anyway, plus a conservative float margin), it needs user geometries with their own bounds
// callbacks, and it runs on Embree's thread pool. A median-split BVH of ~n/4 nodes is built in O(n log n), refit in
// O(n) alongside Embree's refit, answers exactly (the leaf test is the same double predicate a brute-force loop
// would use) and is trivially thread-safe for concurrent const queries.
struct BvhNode {
  Eigen::Vector3d lo, hi;
  int right = -1;  // inner node: index of the right child (the left child is the next node)
  int first = 0;   // leaf: range [first, first + count) of `items`
  int count = 0;   // > 0 for leaves
};

constexpr int kLeafSize = 4;

struct GeometryData {
  std::vector<double> V;  // 3 * nv, mm (absolute coordinates)
  std::vector<int> F;     // 3 * nf
  RTCGeometry geometry = nullptr;
  float* float_vertices = nullptr;  // Embree-owned buffer (padded by Embree), coordinates relative to `shift`
};

void embree_error(void* user, RTCError code, const char* str) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
}

bool finite3(const Eigen::Vector3d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string last_error;
  // Embree works in float: coordinates are stored relative to the centre of the scene's initial bounds, so a scene
  // far from the origin (e.g. scanner coordinates) keeps float's relative precision with respect to its own size.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  double extent = 1.0;  // diagonal of the initial bounds, mm: the scale of Embree's float error
  std::vector<GeometryData> geoms;
  std::vector<TriangleRef> items;  // BVH leaf order
  std::vector<BvhNode> nodes;
  int total_triangles = 0;
  bool dirty = false;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    for (GeometryData& g : geoms)
      if (g.geometry) rtcReleaseGeometry(g.geometry);
    if (device) rtcReleaseDevice(device);
  }

  Eigen::Vector3d vertex(int g, int v) const {
    const double* p = geoms[g].V.data() + 3 * static_cast<size_t>(v);
    return {p[0], p[1], p[2]};
  }
  void triangle_bounds(const TriangleRef& t, Eigen::Vector3d& lo, Eigen::Vector3d& hi) const {
    const int* f = geoms[t.geometry].F.data() + 3 * static_cast<size_t>(t.primitive);
    lo = hi = vertex(t.geometry, f[0]);
    for (int k = 1; k < 3; ++k) {
      const Eigen::Vector3d p = vertex(t.geometry, f[k]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }

  void check_embree(const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw RunError(std::string("EmbreeScene: ") + what + " failed: " +
                     (last_error.empty() ? "error code " + std::to_string(static_cast<int>(e)) : last_error));
  }

  void write_float_vertices(GeometryData& g) {
    const size_t nv = g.V.size() / 3;
    for (size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) g.float_vertices[3 * i + k] = static_cast<float>(g.V[3 * i + k] - shift[k]);
  }

  void build_bvh() {
    items.clear();
    for (int g = 0; g < static_cast<int>(geoms.size()); ++g)
      for (int p = 0; p < static_cast<int>(geoms[g].F.size() / 3); ++p) items.push_back({g, p});
    total_triangles = static_cast<int>(items.size());
    nodes.clear();
    if (items.empty()) return;
    std::vector<Eigen::Vector3d> centre(items.size());
    std::vector<int> order(items.size());
    for (size_t i = 0; i < items.size(); ++i) {
      Eigen::Vector3d lo, hi;
      triangle_bounds(items[i], lo, hi);
      centre[i] = 0.5 * (lo + hi);
      order[i] = static_cast<int>(i);
    }
    nodes.reserve(2 * items.size() / kLeafSize + 2);
    // Recursive median split on the longest axis of the centroid bounds; depth is O(log n).
    auto build = [&](auto&& self, int first, int count) -> int {
      const int id = static_cast<int>(nodes.size());
      nodes.emplace_back();
      if (count <= kLeafSize) {
        nodes[id].first = first;
        nodes[id].count = count;
        return id;
      }
      Eigen::Vector3d clo = centre[order[first]], chi = clo;
      for (int i = first + 1; i < first + count; ++i) {
        clo = clo.cwiseMin(centre[order[i]]);
        chi = chi.cwiseMax(centre[order[i]]);
      }
      int axis = 0;
      (chi - clo).maxCoeff(&axis);
      const int mid = first + count / 2;
      std::nth_element(order.begin() + first, order.begin() + mid, order.begin() + first + count,
                       [&](int a, int b) { return centre[a][axis] < centre[b][axis]; });
      self(self, first, mid - first);
      const int r = self(self, mid, first + count - mid);
      nodes[id].right = r;
      return id;
    };
    build(build, 0, static_cast<int>(items.size()));
    std::vector<TriangleRef> sorted(items.size());
    for (size_t i = 0; i < items.size(); ++i) sorted[i] = items[order[i]];
    items.swap(sorted);
    refit_bvh();
  }

  // Children are stored after their parent, so one backward sweep refits every box from its children.
  void refit_bvh() {
    for (int i = static_cast<int>(nodes.size()) - 1; i >= 0; --i) {
      BvhNode& n = nodes[i];
      if (n.count > 0) {
        triangle_bounds(items[n.first], n.lo, n.hi);
        for (int k = 1; k < n.count; ++k) {
          Eigen::Vector3d lo, hi;
          triangle_bounds(items[n.first + k], lo, hi);
          n.lo = n.lo.cwiseMin(lo);
          n.hi = n.hi.cwiseMax(hi);
        }
      } else {
        const BvhNode& a = nodes[i + 1];
        const BvhNode& b = nodes[n.right];
        n.lo = a.lo.cwiseMin(b.lo);
        n.hi = a.hi.cwiseMax(b.hi);
      }
    }
  }

  void to_embree(const Ray& ray, RTCRayHit& rh) const {
    if (!finite3(ray.origin) || !finite3(ray.direction) || ray.direction.squaredNorm() == 0.0 || std::isnan(ray.t_near) ||
        std::isnan(ray.t_far))
      throw InputError("EmbreeScene::intersect: a ray needs a finite origin, a finite non-zero direction and non-NaN "
                       "t_near/t_far");
    const Eigen::Vector3d o = ray.origin - shift;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(ray.direction.x());
    rh.ray.dir_y = static_cast<float>(ray.direction.y());
    rh.ray.dir_z = static_cast<float>(ray.direction.z());
    const float tn = static_cast<float>(std::max(0.0, ray.t_near));
    const float tf = std::isfinite(ray.t_far) ? static_cast<float>(ray.t_far) : std::numeric_limits<float>::infinity();
    rh.ray.tnear = tn;
    rh.ray.tfar = std::max(tn, tf);
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  }

  // Even in robust mode Embree 3 leaves float-sized cracks at vertices (RenderKit/embree issues #174, #181, #387:
  // "our ray/triangle intersector cannot handle that case perfectly"): a ray aimed exactly at a vertex of a closed
  // mesh can slip through. A miss is therefore re-cast with the direction tilted by 1e-5 (relative) four ways; a
  // hit found so is taken, and from_embree() then recomputes t on that triangle along the ORIGINAL ray, so the hit
  // point stays exact. Only misses pay for this; a ray that truly escapes costs five casts instead of one.
  void retry_miss(const Ray& ray, RTCRayHit& rh) const {
    const Eigen::Vector3d d = ray.direction;
    const Eigen::Vector3d e1 = d.unitOrthogonal() * (1e-5 * d.norm()), e2 = d.normalized().cross(e1);
    const Eigen::Vector3d tilt[4] = {e1, -e1, e2, -e2};
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (const Eigen::Vector3d& e : tilt) {
      Ray r = ray;
      r.direction = d + e;
      RTCRayHit q;
      to_embree(r, q);
      rtcIntersect1(scene, &ctx, &q);
      if (q.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
        rh.hit = q.hit;
        rh.ray.tfar = q.ray.tfar;
        return;
      }
    }
  }

  // Embree's float t can be off by ~1e-7 of the scene size; recomputing the ray/triangle-plane intersection in double
  // for the triangle Embree found gives mm-accurate (in fact ~1e-12 relative) hit points.
  RayHit from_embree(const Ray& ray, const RTCRayHit& rh) const {
    RayHit h;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
    h.geometry = static_cast<int>(rh.hit.geomID);
    h.primitive = static_cast<int>(rh.hit.primID);
    const int* f = geoms[h.geometry].F.data() + 3 * static_cast<size_t>(h.primitive);
    const Eigen::Vector3d v0 = vertex(h.geometry, f[0]), v1 = vertex(h.geometry, f[1]), v2 = vertex(h.geometry, f[2]);
    h.normal = (v1 - v0).cross(v2 - v0);
    double t = rh.ray.tfar;
    const double denom = h.normal.dot(ray.direction);
    if (std::abs(denom) > 1e-12 * h.normal.norm() * ray.direction.norm()) {
      const double td = h.normal.dot(v0 - ray.origin) / denom;
      // Accept the double value when it agrees with Embree's to float accuracy (it always should, except for rays
      // grazing a triangle, where the plane intersection is ill-conditioned and Embree's t is the better one).
      const double tol = 1e-5 * (std::abs(t) + extent / ray.direction.norm());
      if (std::isfinite(td) && std::abs(td - t) <= tol) t = td;
    }
    const double lo = std::max(0.0, ray.t_near);
    t = std::clamp(t, lo, std::max(lo, ray.t_far));
    h.t = t;
    h.point = ray.origin + t * ray.direction;
    return h;
  }
};

EmbreeScene::EmbreeScene(std::span<const MeshView> meshes) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // Validate everything before touching Embree so a bad mesh gives a precise message, not an Embree error code.
  Eigen::AlignedBox3d box;
  m.geoms.resize(meshes.size());
  for (size_t g = 0; g < meshes.size(); ++g) {
    const MeshView& mv = meshes[g];
    const std::string where = "EmbreeScene: mesh " + std::to_string(g);
    if (mv.num_vertices < 0 || mv.num_faces < 0) throw InputError(where + ": negative vertex or face count");
    if (mv.num_faces > 0 && (!mv.faces || !mv.vertices || mv.num_vertices < 3))
      throw InputError(where + ": has " + std::to_string(mv.num_faces) + " faces but no vertex or face data");
    GeometryData& gd = m.geoms[g];
    gd.V.assign(mv.vertices, mv.vertices + 3 * static_cast<size_t>(mv.num_vertices));
    gd.F.assign(mv.faces, mv.faces + 3 * static_cast<size_t>(mv.num_faces));
    for (size_t i = 0; i < gd.V.size(); ++i)
      if (!std::isfinite(gd.V[i]))
        throw InputError(where + ": vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
    for (size_t i = 0; i < gd.F.size(); ++i)
      if (gd.F[i] < 0 || gd.F[i] >= mv.num_vertices)
        throw InputError(where + ": face " + std::to_string(i / 3) + " refers to vertex " + std::to_string(gd.F[i]) +
                         ", expected 0.." + std::to_string(mv.num_vertices - 1));
    for (int v : gd.F) box.extend(m.vertex(static_cast<int>(g), v));
  }
  if (!box.isEmpty()) {
    m.shift = box.center();
    m.extent = std::max(1e-9, box.diagonal().norm());
  }

  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw RunError("EmbreeScene: rtcNewDevice failed (is the CPU supported by Embree?)");
  rtcSetDeviceErrorFunction(m.device, embree_error, &m.last_error);
  m.scene = rtcNewScene(m.device);
  // ROBUST: watertight traversal, so rays through shared edges and vertices of a closed mesh never slip through.
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_MEDIUM);
  for (size_t g = 0; g < m.geoms.size(); ++g) {
    GeometryData& gd = m.geoms[g];
    if (gd.F.empty()) continue;  // the geometry id stays reserved, so ids keep matching articulator indices
    gd.geometry = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // REFIT: moving the vertices later refits the BVH instead of rebuilding it (sequences of fixed connectivity).
    rtcSetGeometryBuildQuality(gd.geometry, RTC_BUILD_QUALITY_REFIT);
    const size_t nv = gd.V.size() / 3, nf = gd.F.size() / 3;
    gd.float_vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(gd.geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(gd.geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nf));
    m.check_embree("allocating geometry buffers");
    m.write_float_vertices(gd);
    for (size_t i = 0; i < gd.F.size(); ++i) idx[i] = static_cast<unsigned>(gd.F[i]);
    rtcCommitGeometry(gd.geometry);
    rtcAttachGeometryByID(m.scene, gd.geometry, static_cast<unsigned>(g));
    m.check_embree("attaching a geometry");
  }
  rtcCommitScene(m.scene);
  m.check_embree("building the scene");
  m.build_bvh();
}

EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

int EmbreeScene::num_geometries() const { return static_cast<int>(impl_->geoms.size()); }
int EmbreeScene::num_triangles() const { return impl_->total_triangles; }

std::span<const double> EmbreeScene::vertices(int g) const {
  if (g < 0 || g >= num_geometries()) throw InputError("EmbreeScene::vertices: no geometry " + std::to_string(g));
  return impl_->geoms[g].V;
}
std::span<const int> EmbreeScene::faces(int g) const {
  if (g < 0 || g >= num_geometries()) throw InputError("EmbreeScene::faces: no geometry " + std::to_string(g));
  return impl_->geoms[g].F;
}

Eigen::Matrix3d EmbreeScene::triangle(int g, int primitive) const {
  const std::span<const int> f = faces(g);
  if (primitive < 0 || 3 * static_cast<size_t>(primitive) >= f.size())
    throw InputError("EmbreeScene::triangle: geometry " + std::to_string(g) + " has no triangle " +
                     std::to_string(primitive));
  Eigen::Matrix3d t;
  for (int k = 0; k < 3; ++k) t.row(k) = impl_->vertex(g, f[3 * primitive + k]).transpose();
  return t;
}

void EmbreeScene::refit(int g, const double* vertices, int num_vertices) {
  Impl& m = *impl_;
  if (g < 0 || g >= num_geometries()) throw InputError("EmbreeScene::refit: no geometry " + std::to_string(g));
  GeometryData& gd = m.geoms[g];
  if (static_cast<size_t>(num_vertices) * 3 != gd.V.size())
    throw InputError("EmbreeScene::refit: geometry " + std::to_string(g) + " has " + std::to_string(gd.V.size() / 3) +
                     " vertices, got " + std::to_string(num_vertices) + " (refit needs the same connectivity)");
  if (num_vertices > 0 && !vertices) throw InputError("EmbreeScene::refit: null vertex pointer");
  for (size_t i = 0; i < gd.V.size(); ++i)
    if (!std::isfinite(vertices[i]))
      throw InputError("EmbreeScene::refit: geometry " + std::to_string(g) + " vertex " + std::to_string(i / 3) +
                       " has a non-finite coordinate");
  std::copy(vertices, vertices + gd.V.size(), gd.V.begin());
  if (gd.geometry) {
    m.write_float_vertices(gd);
    rtcUpdateGeometryBuffer(gd.geometry, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(gd.geometry);
    m.dirty = true;
  }
  m.refit_bvh();
}

void EmbreeScene::commit() {
  Impl& m = *impl_;
  if (!m.dirty) return;
  rtcCommitScene(m.scene);
  m.check_embree("refitting the scene");
  m.dirty = false;
}

RayHit EmbreeScene::intersect(const Ray& ray) const {
  const Impl& m = *impl_;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  m.to_embree(ray, rh);
  rtcIntersect1(m.scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) m.retry_miss(ray, rh);
  return m.from_embree(ray, rh);
}

void EmbreeScene::intersect(std::span<const Ray> rays, std::span<RayHit> hits) const {
  const Impl& m = *impl_;
  if (hits.size() != rays.size())
    throw InputError("EmbreeScene::intersect: " + std::to_string(rays.size()) + " rays but " +
                     std::to_string(hits.size()) + " hit slots");
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  // Fans of in-plane rays from one view point are coherent; the flag lets Embree's stream path group them.
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  constexpr size_t kChunk = 256;
  std::array<RTCRayHit, kChunk> buf;
  for (size_t start = 0; start < rays.size(); start += kChunk) {
    const size_t n = std::min(kChunk, rays.size() - start);
    for (size_t i = 0; i < n; ++i) m.to_embree(rays[start + i], buf[i]);
    rtcIntersect1M(m.scene, &ctx, buf.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
    for (size_t i = 0; i < n; ++i) {
      if (buf[i].hit.geomID == RTC_INVALID_GEOMETRY_ID) m.retry_miss(rays[start + i], buf[i]);
      hits[start + i] = m.from_embree(rays[start + i], buf[i]);
    }
  }
}

std::vector<EmbreeScene::TriangleRef> EmbreeScene::triangles_near_plane(const Eigen::Vector3d& normal,
                                                                        double offset) const {
  const Impl& m = *impl_;
  if (!finite3(normal) || normal.squaredNorm() == 0.0 || !std::isfinite(offset))
    throw InputError("EmbreeScene::triangles_near_plane: the plane normal must be finite and non-zero");
  std::vector<TriangleRef> out;
  if (m.nodes.empty()) return out;
  // Collected as (geometry << 32 | primitive) keys: plain integers sort without a two-field comparator, in the same
  // order (the sort was ~8% of slicing in a profile of 200k triangles).
  std::vector<std::uint64_t> keys;
  const Eigen::Vector3d an = normal.cwiseAbs();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& n = m.nodes[stack[--top]];
    const Eigen::Vector3d c = 0.5 * (n.lo + n.hi), h = 0.5 * (n.hi - n.lo);
    const double pc = normal.dot(c), r = an.dot(h);
    // Conservative margin: the box test must never reject a triangle the exact leaf test accepts.
    if (std::abs(pc - offset) > r + 1e-10 * (std::abs(pc) + r + std::abs(offset)) + 1e-300) continue;
    if (n.count > 0) {
      for (int k = 0; k < n.count; ++k) {
        const TriangleRef& t = m.items[n.first + k];
        const int* f = m.geoms[t.geometry].F.data() + 3 * static_cast<size_t>(t.primitive);
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int j = 0; j < 3; ++j) {
          // Written out (not Eigen's dot) so slice_mesh.cpp can evaluate the very same expression, bit for bit.
          const double* p = m.geoms[t.geometry].V.data() + 3 * static_cast<size_t>(f[j]);
          const double s = normal.x() * p[0] + normal.y() * p[1] + normal.z() * p[2] - offset;
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        if (lo <= 0.0 && hi >= 0.0)
          keys.push_back(static_cast<std::uint64_t>(t.geometry) << 32 | static_cast<std::uint32_t>(t.primitive));
      }
    } else {
      stack[top++] = n.right;
      stack[top++] = static_cast<int>(&n - m.nodes.data()) + 1;
    }
  }
  std::sort(keys.begin(), keys.end());
  out.resize(keys.size());
  for (size_t i = 0; i < keys.size(); ++i)
    out[i] = {static_cast<int>(keys[i] >> 32), static_cast<int>(keys[i] & 0xffffffffu)};
  return out;
}

namespace {

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5: Voronoi regions).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double den = va + vb + vc;
  if (!(std::abs(den) > 0)) return a;  // degenerate triangle: its vertices and edges were tested above
  return a + (vb / den) * ab + (vc / den) * ac;
}

double box_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.squaredNorm();
}

}  // namespace

EmbreeScene::ClosestPoint EmbreeScene::closest_point(const Eigen::Vector3d& p, double max_distance) const {
  const Impl& m = *impl_;
  if (!finite3(p)) throw InputError("EmbreeScene::closest_point: the query point must be finite");
  ClosestPoint best;
  if (m.nodes.empty()) return best;
  double best2 = max_distance < std::numeric_limits<double>::infinity() ? max_distance * max_distance
                                                                         : std::numeric_limits<double>::infinity();
  // Depth-first, nearer child first, pruning boxes farther than the best so far.
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& n = m.nodes[stack[--top]];
    if (box_distance2(p, n.lo, n.hi) > best2) continue;
    if (n.count > 0) {
      for (int k = 0; k < n.count; ++k) {
        const TriangleRef& t = m.items[n.first + k];
        const int* f = m.geoms[t.geometry].F.data() + 3 * static_cast<size_t>(t.primitive);
        const Eigen::Vector3d q = closest_on_triangle(p, m.vertex(t.geometry, f[0]), m.vertex(t.geometry, f[1]),
                                                      m.vertex(t.geometry, f[2]));
        const double d2 = (q - p).squaredNorm();
        if (d2 < best2 || (d2 == best2 && best.geometry < 0)) {
          best2 = d2;
          best = {std::sqrt(d2), t.geometry, t.primitive, q};
        }
      }
      continue;
    }
    const int left = static_cast<int>(&n - m.nodes.data()) + 1, right = n.right;
    const double dl = box_distance2(p, m.nodes[left].lo, m.nodes[left].hi);
    const double dr = box_distance2(p, m.nodes[right].lo, m.nodes[right].hi);
    if (dl <= dr) {
      if (dr <= best2) stack[top++] = right;
      if (dl <= best2) stack[top++] = left;
    } else {
      if (dl <= best2) stack[top++] = left;
      if (dr <= best2) stack[top++] = right;
    }
  }
  return best;
}

Eigen::AlignedBox3d EmbreeScene::bounds() const {
  Eigen::AlignedBox3d box;
  const Impl& m = *impl_;
  if (!m.nodes.empty()) box.extend(m.nodes[0].lo).extend(m.nodes[0].hi);
  return box;
}

}  // namespace vtrecon
