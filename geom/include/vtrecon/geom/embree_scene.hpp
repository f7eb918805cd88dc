#pragma once
// One Embree scene over all articulators: one geometry per articulator (geometry id == articulator index), so every
// ray hit and every slicing segment knows which articulator it came from. Built with RTC_SCENE_FLAG_ROBUST (without
// it rays leak through shared edges of closed meshes). Owns its Embree device and scene (RAII, move-only).
// Meshes of fixed connectivity can be moved with refit(), which keeps the BVH topology: the per-frame path for
// sequences.
#include <Eigen/Core>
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
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();     // geometric normal (unnormalised, as Embree gives it)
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
  // Moves the vertices of geometry `g` (same vertex count, same faces) and refits the BVH.
  void refit(int g, const double* vertices, int num_vertices);
  // Commits pending refits (called automatically by queries when needed is not assumed: call after refit()).
  void commit();

  RayHit intersect(const Ray& ray) const;
  // Stream query: hits[i] for rays[i]; uses Embree's packet/stream path. Thread-safe (const).
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const;

  // Triangles (geometry, primitive) whose bounding boxes straddle the plane n.x = d: a BVH query whose cost grows
  // with the triangles near the plane, not with all triangles.
  struct TriangleRef {
    int geometry, primitive;
  };
  std::vector<TriangleRef> triangles_near_plane(const Eigen::Vector3d& normal, double offset) const;

  Eigen::AlignedBox3d bounds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtrecon
