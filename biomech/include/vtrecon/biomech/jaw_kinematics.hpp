#pragma once
// Kinematic jaw: the mandible (with its lower teeth) rotates rigidly about a transverse axis through the condyles.
// The axis is estimated from the mandible mesh: on each side (y > 0, y < 0) the condyle is the top of the most
// posterior part of the ramus, i.e. the centroid of the vertices that lie within `posterior_band_mm` of the side's
// largest x (+x is posterior in the Badin frame) and within `top_band_mm` of the largest z among those. The band
// keeps the coronoid process (higher, but 30 mm anterior) out. The axis joins the two condyle points.
// Opening is positive when the incisor point (the most anterior vertex, smallest x) moves down (-z).
// A pure rotation: the condylar translation of real openings is not modelled.
#include <Eigen/Geometry>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct CondylarAxisOptions {
  double posterior_band_mm = 15;  // ramus depth that holds the condyle (the coronoid lies ~30 mm anterior)
  double top_band_mm = 3;         // condylar head height averaged into the point (a few mm: a cap of the head)
};

struct CondylarAxis {
  Eigen::Vector3d left = Eigen::Vector3d::Zero(), right = Eigen::Vector3d::Zero();  // condyle points, mm (y>0, y<0)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // midpoint, mm
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  // unit; a positive rotation about it opens the jaw
  Eigen::Vector3d incisor = Eigen::Vector3d::Zero();    // most anterior mandible vertex, mm
};

// Throws InputError when a side has no vertices.
CondylarAxis estimate_condylar_axis(const TriMesh& mandible, const CondylarAxisOptions& options = {});

// The rigid motion of the mandible for an opening of `degrees` about the axis.
Eigen::Isometry3d jaw_opening(const CondylarAxis& axis, double degrees);

}  // namespace vtrecon
