#pragma once
// Slicing grids: the sets of planes the cavity is cut with, roughly normal to the vocal-tract midline.
//  * semi_polar_grid: the thesis' standard. Parallel planes up the pharynx, a fan of planes through a common
//    lateral axis around the bend behind the velum, parallel planes through the oral cavity to the lips; built from
//    the glottis and lip landmarks plus the pharynx and oral directions and a bend radius.
//  * planes_along_midline: planes normal to a midline polyline at a chosen spacing (given or estimated, see
//    estimate_midline.hpp), with in-plane frames transported along it so consecutive sections do not twist.
//  * check_grid: planes must not cross inside the cavity. Two consecutive planes meet along a line; the check
//    requires that line to stay farther than a radius from the midline point of both planes.
// Every plane's origin is the grid's midline point on it; its u axis follows the lateral direction.
#include <Eigen/Core>
#include <string>
#include <vector>

#include <vtrecon/geom/plane.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

enum class GridPart { pharynx, fan, oral, midline };
std::string grid_part_name(GridPart part);  // "pharynx", "fan", "oral", "midline"

struct GridPlane {
  Plane plane;         // origin: the midline point on this plane, mm
  double s = 0.0;      // distance along the grid's midline from the first plane (the glottis), mm
  GridPart part = GridPart::midline;
};

struct SlicingGrid {
  std::vector<GridPlane> planes;  // ordered glottis -> lips
  double length = 0.0;            // length of the grid's midline, mm
  // Semi-polar grids: the fan axis (a point on it and its unit direction, the lateral axis) and the bend radius
  // actually used (it is reduced when the requested one does not fit between the landmarks).
  Eigen::Vector3d fan_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d fan_axis = Eigen::Vector3d::Zero();
  double bend_radius = 0.0;
  std::string note;  // human-readable remarks (e.g. bend radius reduced, no bend found)
};

struct SemiPolarGridOptions {
  // Between parallel planes, and arc length between fan planes on the midline; 2 mm as ReconstructOptions.
  double spacing_mm = 2.0;
  // Radius of the midline arc around the bend; the fan axis lies this far inside. 20 mm: about the radius of the
  // tract's own bend behind the tongue; reduced where the legs are shorter (SlicingGrid::bend_radius is the one used).
  double bend_radius_mm = 20.0;
  // Unit-free directions; when zero they are taken from landmarks.midline (its first and last `direction_length_mm`),
  // and an InputError names both fields when neither is available.
  Eigen::Vector3d pharynx_direction = Eigen::Vector3d::Zero();  // from the glottis up the pharynx
  Eigen::Vector3d oral_direction = Eigen::Vector3d::Zero();     // from the back of the mouth towards the lips
  // 20 mm: long enough to average the midline's sampling, short enough to stay on a straight leg of the tract.
  double direction_length_mm = 20.0;
  Eigen::Vector3d lateral_hint = Eigen::Vector3d::Zero();  // u axis when pharynx and oral directions are parallel
};

// Throws InputError for non-finite landmarks, coincident glottis and lips, spacing <= 0, directions missing, or
// landmarks that do not lie on the pharynx and oral lines the right way round (lips behind the bend, glottis above).
SlicingGrid semi_polar_grid(const Landmarks& landmarks, const SemiPolarGridOptions& options = {});

struct MidlinePlanesOptions {
  double spacing_mm = 2.0;  // between planes, along the polyline; 2 mm as ReconstructOptions
  // First plane's u axis. When 0: the normal of the plane the polyline lies in (a vocal tract's midline is a planar
  // curve in the mid-sagittal plane, so this is the lateral axis), so that the planes' frames, and whatever is laid
  // out on them, turn with the scene: a rotated scene gives the rotated result. Only a polyline with no such plane
  // (straight) gets an arbitrary orthogonal axis.
  Eigen::Vector3d u_hint = Eigen::Vector3d::Zero();
};

// The lateral axis of a planar polyline as planes_along_midline uses it (zero when it has no plane).
Eigen::Vector3d midline_lateral_axis(const std::vector<Eigen::Vector3d>& points);

// Resamples the polyline at `spacing_mm` (the ends are kept), one plane per sample, normal to the local tangent
// (central difference over one spacing). Throws InputError for fewer than 2 distinct points or non-finite input.
SlicingGrid planes_along_midline(const std::vector<Eigen::Vector3d>& midline, const MidlinePlanesOptions& options = {});

struct PlaneCrossing {
  int first = 0;          // planes `first` and `first + 1`
  double distance = 0.0;  // mm from the nearer of their midline points to their intersection line
};

struct GridCheck {
  bool ok = true;               // no crossing within the radius and every plane ahead of the previous one
  double min_distance = 0.0;    // smallest distance over consecutive pairs (infinity when all are parallel)
  int worst_pair = -1;          // `first` of that pair
  std::vector<PlaneCrossing> crossings;  // pairs meeting closer than the radius
  std::vector<int> backwards;   // planes whose midline point is not on the positive side of the previous plane
};

// `radius` (mm): how far from the midline the cavity extends in the grid's planes (e.g. the largest half-width
// expected). Throws InputError for radius <= 0.
GridCheck check_grid(const SlicingGrid& grid, double radius);

}  // namespace vtrecon
