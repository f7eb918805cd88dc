#include <array>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

namespace {
constexpr std::array<std::pair<Role, const char*>, 14> kRoles{{
    {Role::tongue, "tongue"}, {Role::mandible, "mandible"}, {Role::maxilla, "maxilla"},
    {Role::hard_palate, "hard_palate"}, {Role::velum, "velum"}, {Role::pharynx, "pharynx"},
    {Role::larynx, "larynx"}, {Role::epiglottis, "epiglottis"}, {Role::lips, "lips"}, {Role::face, "face"},
    {Role::cheeks, "cheeks"}, {Role::teeth, "teeth"}, {Role::hyoid, "hyoid"}, {Role::other, "other"},
}};
}  // namespace

std::string role_name(Role r) {
  for (const auto& [role, name] : kRoles)
    if (role == r) return name;
  return "other";
}

std::optional<Role> role_from_name(const std::string& s) {
  for (const auto& [role, name] : kRoles)
    if (s == name) return role;
  return std::nullopt;
}

double units_to_mm(Units u) {
  switch (u) {
    case Units::mm: return 1.0;
    case Units::cm: return 10.0;
    case Units::m: return 1000.0;
  }
  return 1.0;
}

}  // namespace vtrecon
