#pragma once
// One Embree scene over all articulators: one geometry per articulator (geometry id == articulator index), so every
// ray hit and every slicing segment knows which articulator it came from. Built with RTC_SCENE_FLAG_ROBUST (without
// it rays leak through shared edges of closed meshes). Owns its Embree device and scene (RAII, move-only).
// Meshes of fixed connectivity can be moved with refit(), which keeps the BVH topology: the per-frame path for
// sequences.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace vtrecon {

// A non-owning view of one triangle mesh (row-major n x 3 doubles, m x 3 ints), e.g. of a TriMesh's V and F.
struct MeshView {
  const double* vertices = nullptr;  // 3 * num_vertices, mm
  int num_vertices = 0;
  const int* faces = nullptr;        // 3 * num_faces
  int num_faces = 0;
};

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // need not be unit; t is in units of |direction|
  double t_near = 0.0;
  double t_far = std::numeric_limits<double>::infinity();
};

struct RayHit {
  double t = std::numeric_limits<double>::infinity();  // inf when nothing was hit
  int geometry = -1;                                    // articulator index, -1 when nothing was hit
  int primitive = -1;                                   // triangle index within the articulator
  // Geometric normal (v1-v0) x (v2-v0) of the hit triangle in double precision, unnormalised: it points outward
  // for an outward-oriented mesh, so dot(direction, normal) < 0 means the ray hit the triangle's front (outer) side.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // origin + t * direction, mm (valid when hit())
  bool hit() const { return geometry >= 0; }
};

class EmbreeScene {
 public:
  explicit EmbreeScene(std::span<const MeshView> meshes);
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  int num_geometries() const;
  int num_triangles() const;  // over all geometries
  // The scene keeps a double-precision copy of every mesh (Embree only sees floats): slicing and the exact hit
  // refinement read it. Spans are 3 * num_vertices doubles and 3 * num_faces ints, valid until refit/destruction.
  std::span<const double> vertices(int g) const;
  std::span<const int> faces(int g) const;
  // Row i = vertex i of triangle `primitive` of geometry `g`, mm.
  Eigen::Matrix3d triangle(int g, int primitive) const;
  // Moves the vertices of geometry `g` (same vertex count, same faces) and refits the BVH.
  void refit(int g, const double* vertices, int num_vertices);
  // Commits pending refits to Embree. Call it once after a batch of refit() calls; queries do not commit implicitly
  // (they are const and may run concurrently). triangles_near_plane, vertices() and triangle() see the new positions
  // at once; ray queries between refit() and commit() are not meaningful (Embree still holds the old ones).
  void commit();

  // Closest hit. Embree finds the triangle in float; t, point and normal are then recomputed in double precision
  // against that triangle's plane, so hit points are accurate to about 1e-9 of the scene size, not float's 1e-7.
  // Embree 3's robust mode still has float-sized cracks at vertices: a miss is re-cast with the direction tilted by
  // 1e-5 four ways before it is reported (so escaping rays cost five casts).
  RayHit intersect(const Ray& ray) const;
  // Stream query: hits[i] for rays[i]; uses Embree's packet/stream path. Thread-safe (const).
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const;

  // Triangles (geometry, primitive) that touch or cross the plane n.x = d, i.e. min_i n.v_i <= d <= max_i n.v_i over
  // the triangle's vertices (double precision): exactly what a brute-force loop over all triangles would return,
  // sorted by (geometry, primitive). A query of our own BVH over the triangles' bounds, so its cost grows with the
  // triangles near the plane, not with all triangles. `normal` need not be unit.
  struct TriangleRef {
    int geometry, primitive;
    bool operator==(const TriangleRef&) const = default;
  };
  std::vector<TriangleRef> triangles_near_plane(const Eigen::Vector3d& normal, double offset) const;

  // The closest point of any articulator surface to p, in 3D: gap widths and clearances measured in the cut of a
  // plane overstate a seam the plane crosses obliquely (a 0.5 mm seam cut at 10 degrees looks 2.9 mm wide), the 3D
  // distance does not. Exact in double precision (branch and bound over the same BVH as triangles_near_plane, not
  // Embree's float rtcPointQuery, so a clearance test against r_min is not blurred by float rounding), thread-safe.
  // Nothing within max_distance: distance = inf, geometry = -1.
  struct ClosestPoint {
    double distance = std::numeric_limits<double>::infinity();
    int geometry = -1, primitive = -1;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
  };
  ClosestPoint closest_point(const Eigen::Vector3d& p,
                             double max_distance = std::numeric_limits<double>::infinity()) const;

  Eigen::AlignedBox3d bounds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtrecon
