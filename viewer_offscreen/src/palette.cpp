#include <vtrecon/viewer_offscreen/palette.hpp>

#include <algorithm>
#include <cmath>

namespace vtrecon {

Rgb8 Rgb::to8() const {
  auto q = [](double c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); };
  return {q(r), q(g), q(b)};
}

// Tol "muted" for the soft tissues that must be told apart (tongue, velum, pharynx, larynx, epiglottis, lips),
// light neutrals for bone and skin so the air and the soft tissue stand out against them.
Rgb role_color(Role role) {
  switch (role) {
    case Role::tongue: return Rgb::from_hex(0xCC6677);       // rose
    case Role::mandible: return Rgb::from_hex(0xDDCC77);     // sand
    case Role::maxilla: return Rgb::from_hex(0x999933);      // olive
    case Role::hard_palate: return Rgb::from_hex(0x117733);  // green
    case Role::velum: return Rgb::from_hex(0xAA4499);        // purple
    case Role::pharynx: return Rgb::from_hex(0x88CCEE);      // cyan
    case Role::larynx: return Rgb::from_hex(0x44AA99);       // teal
    case Role::epiglottis: return Rgb::from_hex(0x882255);   // wine
    case Role::lips: return Rgb::from_hex(0x332288);         // indigo
    case Role::face: return Rgb::from_hex(0xDDDDDD);         // pale grey
    case Role::cheeks: return Rgb::from_hex(0xC8C8C8);       // light grey
    case Role::teeth: return Rgb::from_hex(0xF2EFE0);        // ivory
    case Role::hyoid: return Rgb::from_hex(0xA08C6E);        // bone brown
    case Role::other: return Rgb::from_hex(0x999999);        // grey
  }
  return Rgb::from_hex(0x999999);
}

std::string role_label(Role role) {
  switch (role) {
    case Role::tongue: return "tongue";
    case Role::mandible: return "mandible";
    case Role::maxilla: return "maxilla";
    case Role::hard_palate: return "hard palate";
    case Role::velum: return "velum";
    case Role::pharynx: return "pharynx";
    case Role::larynx: return "larynx";
    case Role::epiglottis: return "epiglottis";
    case Role::lips: return "lips";
    case Role::face: return "face";
    case Role::cheeks: return "cheeks";
    case Role::teeth: return "teeth";
    case Role::hyoid: return "hyoid";
    case Role::other: return "other";
  }
  return "other";
}

}  // namespace vtrecon
