#pragma once
// Results of slicing and boundary detection: one Section per slicing plane.
#include <Eigen/Core>
#include <string>
#include <vector>

#include <vtrecon/geom/plane.hpp>
#include <vtrecon/geom/polygon.hpp>

namespace vtrecon {

// A gap between two different articulators that a method bridged (plane coordinates, mm).
struct GapBridge {
  Point2 a = Point2::Zero(), b = Point2::Zero();
  int articulator_a = -1, articulator_b = -1;
  double width = 0.0;  // mm
  // Seals only: how the chord was chosen: "view" (the seed's line of sight across an opening), "neck" (the
  // narrowest passage of the escape route), "neighbour" (a neighbouring plane's seal: the virtual wall continued).
  std::string kind;
  // Seals only: the virtual wall's largest distance from the chord a-b, mm (0: straight; curve_seal.hpp).
  double sagitta = 0.0;
};

struct SectionDiagnostics {
  std::string method;                 // "GB", "CF", "LoS", "GC"
  std::vector<GapBridge> bridges;
  // Virtual walls closing passages wider than the method's own gap scale (detect_boundary_sealed.hpp); their edges
  // are bridges too. articulator_a / _b: the articulators at the seal's ends (-1: another seal or none).
  std::vector<GapBridge> seals;
  bool leaked = false;                // the region reached the window (GB/CF) or rays escaped unbridgeable (LoS)
  Point2 leak_point = Point2::Zero(); // where it leaked, plane coordinates
  std::string message;                // human-readable explanation when something went wrong
  int rays_cast = 0, rays_bridged = 0;
  int disks = 0;                      // GC: disks kept
  // GC, when leaked: the chain of disks by which the region escaped, from the seed to the disk that reached the
  // window (centres, plane coordinates, and their free radii, mm). leak_width: twice the narrowest of those radii,
  // the width of the passage it escaped by (mm; 0 when unknown).
  std::vector<Point2> leak_path;
  std::vector<double> leak_path_radius;
  double leak_width = 0.0;
  double seconds = 0.0;
};

struct SectionPolygon {
  PolygonWithHoles2 shape;  // plane coordinates, mm; edge labels = articulator index or kBridgeEdge
  double area = 0.0;        // mm^2
  double perimeter = 0.0;   // mm (outer + holes)
  Point2 centroid = Point2::Zero();
};

struct Section {
  int index = 0;
  Plane plane;
  double s = 0.0;                     // distance along the midline from the glottis, mm
  Point2 seed = Point2::Zero();       // seed used for this plane, plane coordinates
  std::vector<SectionPolygon> polygons;
  double area = 0.0;                  // sum over polygons, mm^2
  SectionDiagnostics diagnostics;
};

// Fills area, perimeter and centroid of every polygon and the section total from the shapes.
void update_measures(Section& section);

// The fraction of the section's boundary length (outer rings and holes) that lies on articulators, i.e. is not a
// bridge or a seal (kBridgeEdge); 0 for a section without polygons.
double wall_fraction(const Section& section);

}  // namespace vtrecon
