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

}  // namespace vtrecon
