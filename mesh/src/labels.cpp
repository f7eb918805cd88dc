#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {

std::string surface_label_name(int label) {
  using namespace surface_label;
  if (label == inlet) return "inlet";
  if (label == outlet) return "outlet";
  if (label == bridge) return "bridge";
  if (label == cap) return "cap";
  if (is_wall(label)) return "wall_" + std::to_string(wall_articulator(label));
  return "unknown";
}

int surface_label_from_name(const std::string& name) {
  using namespace surface_label;
  if (name == "inlet") return inlet;
  if (name == "outlet") return outlet;
  if (name == "bridge") return bridge;
  if (name == "cap") return cap;
  if (name == "wall") return wall(0);
  const std::string prefix = "wall_";
  if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0) {
    int k = 0;
    for (size_t i = prefix.size(); i < name.size(); ++i) {
      if (name[i] < '0' || name[i] > '9' || k > 100000) return -1;
      k = 10 * k + (name[i] - '0');
    }
    return wall(k);
  }
  return -1;
}

}  // namespace vtrecon
