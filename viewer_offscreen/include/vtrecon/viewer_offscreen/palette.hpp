#pragma once
// The fixed colour palette of every picture VTRecon draws. Documented in docs/render.md.
// Articulator roles use Paul Tol's "muted" scheme (distinguishable under the common colour-vision deficiencies and
// in greyscale print by lightness); the cavity, bridges and planes use Okabe-Ito colours that contrast with it.
#include <cstdint>
#include <string>

#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8&) const = default;
};

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1
  static Rgb from_hex(std::uint32_t hex) {
    return {((hex >> 16) & 0xff) / 255.0, ((hex >> 8) & 0xff) / 255.0, (hex & 0xff) / 255.0};
  }
  Rgb8 to8() const;
  bool operator==(const Rgb&) const = default;
};

Rgb role_color(Role role);
std::string role_label(Role role);   // "tongue", "hard palate", ... for legends

namespace palette {
inline const Rgb background = Rgb::from_hex(0xFFFFFF);
inline const Rgb cavity = Rgb::from_hex(0x0072B2);     // Okabe-Ito blue: the air, in every picture
inline const Rgb bridge = Rgb::from_hex(0xD55E00);     // Okabe-Ito vermillion: gap bridges
inline const Rgb plane = Rgb::from_hex(0x009E73);      // Okabe-Ito bluish green: slicing planes
inline const Rgb outline = Rgb::from_hex(0x000000);    // section outlines in 3D, axes, text
inline const Rgb reference = Rgb::from_hex(0x777777);  // ground truth in plots
inline const Rgb inlet = Rgb::from_hex(0xF0E442);      // Okabe-Ito yellow: glottis cap of a cavity
inline const Rgb outlet = Rgb::from_hex(0xE69F00);     // Okabe-Ito orange: lip cap of a cavity
}  // namespace palette

// Documented lighting of the 3D renderer: one directional light fixed to the camera, no specular term, so a surface
// of colour c whose normal makes angle theta with the light direction is drawn as c * (ambient + diffuse * cos theta).
namespace lighting {
inline constexpr double ambient = 0.35;
inline constexpr double diffuse = 0.65;
// Direction towards the light in camera coordinates (x right, y up, z towards the viewer); unit length.
inline constexpr double light_dir_camera[3] = {-0.3333333333333333, 0.3333333333333333, 0.8819171036881969};
}  // namespace lighting

}  // namespace vtrecon
