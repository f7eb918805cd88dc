#pragma once
// A first guess of the tract's midline from the two landmarks alone, found globally: the path from the glottis to
// the lips in the mid-sagittal plane that stays farthest from the articulators, i.e. the minimal path of the cost
// ds / clearance^p over a grid laid in the plane (clearance = the 3D distance to the nearest articulator surface).
// This is the minimal-path centreline of vessel and airway analysis (e.g. VMTK's centrelines, which minimise ds / R
// over the Voronoi diagram), restricted to the mid-sagittal plane because a head is mirror-symmetric there.
//
// Why a global path: marching step by step from the glottis (estimate_midline's other first guess) decides at every
// step where the section centre is, and one wrong turn at a side pocket (the valleculae, a pyriform sinus) sends it
// through the tongue; the minimal path weighs whole routes against each other, so a pocket costs only what it adds.
//
// Where the path may go: grid cells closer than min_clearance_mm to a surface are walls, and so are cells outside
// the convex hull of the articulators' cut by the plane: the tract lies inside the head, and real models leave the
// head open (the trachea below the glottis, a cropped skull, no neck), so without the hull the cheapest route runs
// out of the model and round the face in open air. The landmarks may sit on a wall (the lips' slit, a fold):
// the path starts at any free cell within end_radius_mm of the glottis and ends at any within it of the lips, and
// is joined to the landmarks by straight segments.
#include <Eigen/Core>
#include <string>
#include <vector>

#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

struct ClearancePathOptions {
  // mm between grid cells. A quarter of the default 2 mm midline spacing: the path is resampled at the spacing
  // afterwards, and a passage 2 cells (1 mm) wide is still resolved.
  double grid_step_mm = 0.5;
  // mm: cells nearer than this to a surface are walls. At least grid_step_mm, so that a wall is a band of cells at
  // least two cells thick which no diagonal step can cross (a thinner band leaks between cells touching at corners).
  double min_clearance_mm = 0.5;
  // Exponent p of the cost ds / clearance^p. 2 makes a route half as wide four times as dear per millimetre, so the
  // path keeps to the middle of the lumen rather than shortcutting round the inner wall of the bend (p = 1), and a
  // narrow slit into a side cavity is not worth its extra length.
  double clearance_power = 2.0;
  // mm: start and end anywhere free within this distance of the glottis and the lips landmarks (see above). Twice
  // the default midline spacing: a landmark placed on the lip line or a vocal fold is a few mm from free air.
  double end_radius_mm = 4.0;
  // The grid may not exceed this many cells (memory and time bound: 4e6 cells take about 100 MB and a second).
  int max_cells = 4000000;
};

struct ClearancePath {
  bool found = false;
  std::vector<Eigen::Vector3d> points;   // glottis .. lips, mm, one per visited grid cell (not resampled)
  double length_mm = 0.0;
  double min_clearance_on_path_mm = 0.0; // the narrowest place the path passes (3D clearance, mm)
  int grid_cells = 0;                    // cells of the grid (inside and outside the hull)
  int free_cells = 0;                    // cells inside the hull and farther than min_clearance_mm from a surface
  std::string message;                   // why no path was found
};

// `normal`: the unit normal of the mid-sagittal plane, which passes through landmarks.glottis (and, up to its
// estimate's accuracy, landmarks.lips). Throws InputError for options out of range.
ClearancePath trace_clearance_path(const EmbreeScene& scene, const Landmarks& landmarks, const Eigen::Vector3d& normal,
                                   const ClearancePathOptions& options = {});

}  // namespace vtrecon
