#include <vtrecon/cavity/certify_surface.hpp>

#include <vtrecon/error.hpp>

namespace vtrecon {

Certification check_surface(const TriMesh& surface, const CertifyOptions& options) {
  Certification c;
  c.check = check_mesh(surface, options.check);
  c.problems = c.check.problems();
  if (options.check.self_intersections == false)
    c.problems.push_back("self-intersection test was not run (CheckOptions::self_intersections = false)");
  if (options.require_labels && !surface.has_labels())
    c.problems.push_back("no face labels (" + std::to_string(surface.labels.size()) + " labels for " +
                         std::to_string(surface.num_faces()) + " faces); expected one per face");
  return c;
}

MeshCheck certify_surface(const TriMesh& surface, const std::string& what, const CertifyOptions& options) {
  Certification c = check_surface(surface, options);
  if (!c.certified()) {
    std::string msg = what + " failed certification:";
    for (const std::string& p : c.problems) msg += " " + p + ";";
    msg += " report: " + to_json(c.check).dump();
    throw RunError(msg);
  }
  return c.check;
}

nlohmann::json to_json(const Certification& certification) {
  nlohmann::json j = to_json(certification.check);
  j["certified"] = certification.certified();
  j["problems"] = certification.problems;
  return j;
}

}  // namespace vtrecon
