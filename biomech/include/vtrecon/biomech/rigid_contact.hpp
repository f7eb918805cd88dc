#pragma once
// One-sided penalty contact of the tongue surface nodes against rigid articulator surfaces (maxilla, velum,
// pharynx, mandible), queried in the project's Embree scene (geom/embree_scene.hpp).
// Penetration test per surface node p with outward tongue normal n: a ray from p + margin n along -n (into the
// tongue) up to `max_depth_mm` past p; when its first hit is a back face of an obstacle (or a front face before p),
// the contact is the hit's plane: gap = (q - p) . N (> 0 inside, N the obstacle's outward unit normal at the hit q). Open sheets (pharynx)
// work the same way, from their back side. Nodes that are prescribed (attachments) are not tested.
// The meshes of a real model overlap a little at rest (the Badin tongue enters the mandible and maxilla by up to
// 1.3 mm at 5 nodes): a node's rest penetration is its contact's zero, so the rest posture is an equilibrium and
// only penetration beyond it is resisted and reported.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include <vtrecon/biomech/quasi_static_solver.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct RigidContactOptions {
  // Deepest penetration that is still detected, mm: deeper than any the penalty lets happen (<< 1 mm), shallower
  // than the tongue's thickness so a ray never reaches the obstacle behind the tongue.
  double max_depth_mm = 5;
  // Nodes outside an obstacle by less than this (mm) get a contact plane too (inactive until they penetrate), so a
  // Newton step that moves them in is resisted at once: half an element edge of the tongue would be too far, 1 mm is
  // more than a converging step moves a node.
  double margin_mm = 1;
};

class RigidContact {
 public:
  // obstacles: the rigid meshes (outward oriented), in mm. surface: the tongue surface over the FEM nodes
  // (surface_nodes[v] = node of vertex v); skip_nodes are never in contact.
  // rest_nodes: the FEM rest positions (the rest overlaps are measured there).
  RigidContact(std::vector<TriMesh> obstacles, TriMesh surface, std::vector<int> surface_nodes,
               const MatrixX3d& rest_nodes, const std::vector<int>& skip_nodes,
               const RigidContactOptions& options = {});
  ~RigidContact();
  RigidContact(RigidContact&&) noexcept;
  RigidContact& operator=(RigidContact&&) noexcept;

  // Moves obstacle g rigidly from its rest pose (e.g. the mandible): refits the Embree BVH.
  void set_pose(int g, const Eigen::Isometry3d& pose);
  // Contacts of the node positions x (n x 3, all FEM nodes).
  std::vector<Contact> contacts(const MatrixX3d& x) const;
  // Obstacle g at its current pose.
  TriMesh obstacle(int g) const;
  // Penetration of every surface vertex at x without the rest offsets (0 when outside), mm.
  std::vector<double> raw_gaps(const MatrixX3d& x) const;
  // Largest rest penetration (the offset of the worst node), mm.
  double max_rest_overlap() const;

 private:
  std::vector<std::pair<int, Contact>> query(const MatrixX3d& x) const;  // (surface vertex, raw contact)
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtrecon
