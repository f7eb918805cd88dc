#pragma once
// The gate every reconstructed surface passes before it leaves the library: mesh/check.hpp's check_mesh, plus
// labels on every face. A surface that fails is never handed on as if it were good.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct CertifyOptions {
  CheckOptions check;          // self-intersection test on by default
  bool require_labels = true;  // one label per face (inlet/outlet/bridge/cap/wall_k)
};

struct Certification {
  MeshCheck check;
  std::vector<std::string> problems;  // empty when certified
  bool certified() const { return problems.empty(); }
};

// Runs the checks and reports; never throws for a bad surface.
Certification check_surface(const TriMesh& surface, const CertifyOptions& options = {});

// Runs the checks and throws RunError when the surface is not certified; the message starts with `what`, lists
// the failed criteria and carries the full check report as JSON. Returns the check report otherwise.
MeshCheck certify_surface(const TriMesh& surface, const std::string& what = "surface",
                          const CertifyOptions& options = {});

nlohmann::json to_json(const Certification& certification);

}  // namespace vtrecon
