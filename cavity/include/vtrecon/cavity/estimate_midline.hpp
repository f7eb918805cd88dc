#pragma once
// Automatic midline of the vocal tract: start from the glottis and lip landmarks, cut planes normal to the current
// midline, move every midline point to the centre of its section, smooth, re-slice, until no point moves more than a
// tolerance. First guess: the landmarks' midline polyline when given; otherwise a march from the glottis towards
// the lips, one spacing per step, re-centring each new point in its section (the straight glottis-lips chord runs
// through the tongue in an L-shaped tract, and centroids seen from inside tissue mean nothing); the chord is the
// fallback when the march does not reach the lips.
//
// The section centre is found without boundary detection: `rays` rays are cast in the plane from the current
// midline point with EmbreeScene; when every ray hits, the centre is the area centroid of the star polygon of the
// hit points; otherwise (the point lies outside the lumen, or the section opens) the mean of the hit points. Hits on
// the back of a triangle (the ray leaves an articulator: the point is inside tissue, or behind an open sheet's
// back) are skipped by re-casting past them, so a point that starts inside the tongue still sees the air beyond.
// The displacement field is smoothed along the midline before it is applied: one bad section cannot kink the line,
// and smoothing displacements rather than positions does not shrink the line's curvature.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <vtrecon/cavity/estimate_symmetry_plane.hpp>
#include <vtrecon/cavity/trace_clearance_path.hpp>
#include <vtrecon/geom/plane.hpp>

#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

// How the first guess is made when no landmarks.midline is given (see the header comment and
// trace_clearance_path.hpp).
enum class MidlineFirstGuess {
  automatic,       // the march, or the clearance path when the march does not reach the lips; when the estimate
                   // from the march does not converge (or is longer than max_length_ratio allows: it wandered),
                   // again from the clearance path, kept when that one converges
  clearance_path,  // the minimal path of ds / clearance^p in the mid-sagittal plane; the march when the scene is not
                   // mirror-symmetric (no plane to lay the grid in) or no such path exists
  march,           // the step-by-step march from the glottis only
};

struct MidlineEstimateOptions {
  double spacing_mm = 2.0;      // between midline points (= the slicing planes of each iteration); as the grid's
  int rays = 64;                // in-plane rays per plane
  double max_radius_mm = 40.0;  // hits farther count as escaped (the section opens there); as window_radius_mm
  int max_iterations = 100;
  double tolerance_mm = 0.01;  // converged when no point moves more in an iteration; far below the 2 mm spacing
  double relaxation = 0.5;     // fraction of the way to the section centre moved per iteration, (0, 1]
  int smoothing_passes = 4;    // (1/4, 1/2, 1/4) passes over the displacement field per iteration
  double max_move_mm = 1.0;    // the largest move of one point per iteration; half spacing_mm: stays between neighbours
  bool skip_back_faces = true;  // see the header comment
  // Landmarks farther than this outside the scene's bounds are an input error. 5 mm: a landmark may sit just past
  // an open end of the model (the lips), but not in another coordinate frame or unit.
  double bounds_margin_mm = 5.0;
  // Fans with escaped rays (walls missing in the data) are closed by the chord across each escaped run before the
  // centroid is taken (see centre() in estimate_midline.cpp); off: the mean of the hits, as for a point outside.
  bool bridge_open_fans = true;
  // From iteration damping_after on, the relaxation shrinks by `damping` per iteration (a damped fixed-point
  // iteration): on real data a section's centre can flip between two nearby values as a seal or a side region
  // comes and goes, and the undamped iteration then cycles at that amplitude for ever. 0: no damping.
  int damping_after = 15;
  double damping = 0.8;
  // Bilateral symmetry: heads are mirror-symmetric about the mid-sagittal plane, and the tract's midline lies in it.
  // The plane through the glottis and lip landmarks that makes the articulators most mirror-symmetric is found
  // (estimate_symmetry_plane below) and the midline is kept in it, so the estimate cannot wander round the tongue
  // through the lateral channels a model without cheeks leaves open. Only when the scene is that symmetric:
  // mean mirror distance at most symmetric_max_error_mm; otherwise the midline moves freely (and the report says so).
  bool symmetric = true;
  // 2 mm: ten times Badin's mean mirror distance (0.18 mm, docs/reconstruct.md), so a real head passes.
  double symmetric_max_error_mm = 2.0;
  // A midline longer than this many times the glottis-lips distance is not accepted as converged: it has left the
  // lumen (looped through the tongue or round a side cavity). A tract turns by about a right angle between the
  // glottis and the lips, so its length is at most about sqrt(2) times that distance for two straight legs and less
  // for a rounded bend (Badin: 175 mm for 102 mm, 1.71, its pharynx leaning back); 2.0 leaves room for a wavy path and
  // still catches a loop. The damped iteration always stops moving, so without this check a wandering estimate
  // would be reported converged. 0 = no check.
  double max_length_ratio = 2.0;
  // The first guess without landmarks.midline. Automatic by default: the march, whose estimates are the ones
  // measured on Badin and its rotations, and the clearance path when the march's estimate fails. A global route is
  // not sent through the tongue by one wrong turn at a side pocket, as the march was on Badin scaled by 0.9; but
  // the damped iteration stops wherever it is, and from the clearance path it stopped elsewhere on rotated copies
  // of Badin (volumes 0 to +27 % off, one uncertified, against 0 to +21 % from the march), so it is the fallback.
  MidlineFirstGuess first_guess = MidlineFirstGuess::automatic;
  ClearancePathOptions clearance_path;
  // Passes of (1/4, 1/2, 1/4) smoothing over the clearance path's points once resampled at `spacing_mm`: the path
  // steps from cell to cell, so it zigzags by up to half a grid step, which tilts central-difference plane normals
  // by several degrees. 4 passes average over about 4 spacings, short against the radius of the tract's bend.
  int clearance_path_smoothing = 4;
};

struct MidlineEstimate {
  std::vector<Eigen::Vector3d> midline;  // glottis .. lips, equally spaced, mm
  int iterations = 0;
  std::vector<double> change;            // per iteration: the largest point displacement, mm
  bool converged = false;
  int unenclosed_points = 0;             // last iteration: interior points whose ray fan did not close
  int rays_cast = 0;                     // over the march and all iterations
  int tracking_steps = 0;                // steps of the first-guess march (0 when landmarks.midline was given)
  // What the iteration started from: "landmarks.midline", "clearance_path", "march" or "chord" (the march failed).
  std::string first_guess;
  ClearancePath clearance_path;          // when it was traced (first_guess clearance_path, or tried and failed)
  std::vector<Eigen::Vector3d> first_guess_points;  // the polyline the kept estimate's iterations started from, mm
  double seconds = 0.0;
  std::string message;                   // why it did not converge, when it did not
  // Last iteration: the largest distance between a midline point and the centre of its section (mm), before
  // smoothing. What "centred" means after the damping has stopped the iteration.
  double residual = 0.0;
  bool used_sections = false;            // centres from a SectionCentre callback, not ray fans
  double length_ratio = 0.0;             // the midline's length over the glottis-lips distance
  std::optional<SymmetryPlane> symmetry;  // when the midline was kept in the mid-sagittal plane
};

// The centre of the air section in `plane` seen from `seed` (plane coordinates), e.g. the centroid of the section a
// boundary method finds there; nullopt when there is none. Lets the estimate centre on the same sections the
// reconstruction will use (sealed GC on real models) instead of on ray fans.
using SectionCentre = std::function<std::optional<Eigen::Vector2d>(const Plane& plane, const Eigen::Vector2d& seed)>;

// Throws InputError for non-finite or coincident landmarks, landmarks outside the scene's bounds (by more than
// bounds_margin_mm; the message names the landmark and the bounds), an empty scene, or options out of range; RunError
// when no interior plane sees any articulator (nothing to centre on).
MidlineEstimate estimate_midline(const EmbreeScene& scene, const Landmarks& landmarks,
                                 const MidlineEstimateOptions& options = {});
// The same with section centres from `centre` (when it returns nullopt for a plane, the ray fan is used there).
MidlineEstimate estimate_midline(const EmbreeScene& scene, const Landmarks& landmarks,
                                 const MidlineEstimateOptions& options, const SectionCentre& centre);

}  // namespace vtrecon
