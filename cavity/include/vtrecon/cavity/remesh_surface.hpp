#pragma once
// Optional isotropic remeshing of a certified, labelled cavity surface to a target edge length (CGAL PMP).
// Labels are kept as face patches and the rims where two labels meet (cap rims, wall/bridge borders) are
// constrained edges, so the inlet and outlet stay planar with sharp rims; the result is certified again. Where
// remeshing would make the surface self-intersect, the input is kept as it was around the crossings.
#include <nlohmann/json.hpp>

#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct RemeshOptions {
  double target_edge_mm = 1.0;
  int iterations = 3;
  // Edges whose dihedral angle deviates from flat by more than this (degrees) are kept as well; 0 keeps only
  // the rims between labels.
  double feature_angle_deg = 60.0;
  // Where the remeshed surface self-intersects (relaxation through a nearly touching sheet), keep the input faces
  // around the crossings as they are and remesh the rest again, at most this many times.
  int max_retries = 3;
  bool certify = true;  // certify the result (throws RunError when it fails)
};

struct RemeshDiagnostics {
  int faces_before = 0, faces_after = 0;
  int vertices_before = 0, vertices_after = 0;
  int constrained_edges = 0;  // rims between labels and feature edges of the input
  int retries = 0;            // remeshings repeated because the previous one self-intersected
  int kept_faces = 0;         // input faces left as they were (around those self-intersections)
  double seconds = 0;
};

struct RemeshResult {
  TriMesh mesh;
  MeshCheck check;  // filled when options.certify
  RemeshDiagnostics diagnostics;
};

// Throws InputError when the input has no labels per face, is not a closed 2-manifold, or an option is out of
// range; RunError when the remeshed surface fails certification.
RemeshResult remesh_surface(const TriMesh& surface, const RemeshOptions& options = {});

nlohmann::json to_json(const RemeshDiagnostics& diagnostics);

}  // namespace vtrecon
