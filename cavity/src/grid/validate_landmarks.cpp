#include <vtrecon/cavity/validate_landmarks.hpp>

#include <cmath>
#include <sstream>
#include <vector>

#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

std::string text(const Eigen::Vector3d& p) {
  std::ostringstream o;
  o << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return o.str();
}

// The articulator containing p by the ray test of the header, or -1.
int containing_articulator(const EmbreeScene& bvh, const Eigen::Vector3d& p, int inside_rays) {
  std::vector<Eigen::Vector3d> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) dirs.push_back(Eigen::Vector3d(sx, sy, sz).normalized());
  std::vector<Ray> rays(dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i) {
    rays[i].origin = p;
    rays[i].direction = dirs[i];
  }
  std::vector<RayHit> hits(rays.size());
  bvh.intersect(rays, hits);
  std::vector<int> back(bvh.num_geometries(), 0);
  for (size_t i = 0; i < hits.size(); ++i)
    if (hits[i].hit() && hits[i].normal.dot(rays[i].direction) > 0) ++back[hits[i].geometry];
  for (int g = 0; g < static_cast<int>(back.size()); ++g)
    if (back[g] >= inside_rays) return g;
  return -1;
}

}  // namespace

void validate_landmarks(const Scene& scene, const EmbreeScene& bvh, int inside_rays) {
  const std::string where = scene.source.empty() ? std::string("scene") : scene.source.string();
  const Landmarks& lm = scene.landmarks;
  for (const auto& [name, p] : {std::pair<const char*, Eigen::Vector3d>{"glottis", lm.glottis}, {"lips", lm.lips}})
    if (!p.allFinite()) throw InputError(where + ": /landmarks/" + name + ": expected finite coordinates");
  const Eigen::AlignedBox3d box = bvh.bounds();
  if (box.isEmpty()) return;
  const double diagonal = box.diagonal().norm();
  const double apart = (lm.lips - lm.glottis).norm();
  if (apart > diagonal)
    throw InputError(where + ": /landmarks: glottis " + text(lm.glottis) + " and lips " + text(lm.lips) + " are " +
                     std::to_string(apart) + " mm apart, more than the scene's diagonal " + std::to_string(diagonal) +
                     " mm (units? a landmark typo?)");
  for (const auto& [name, p] : {std::pair<const char*, Eigen::Vector3d>{"glottis", lm.glottis}, {"lips", lm.lips}}) {
    const int g = containing_articulator(bvh, p, inside_rays);
    if (g >= 0)
      throw InputError(where + ": /landmarks/" + name + " " + text(p) + " lies inside articulator \"" +
                       (g < static_cast<int>(scene.articulators.size()) ? scene.articulators[g].name
                                                                        : std::to_string(g)) +
                       "\" (expected a point in the air of the tract)");
  }
}

}  // namespace vtrecon
