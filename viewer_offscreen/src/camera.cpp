#include <vtrecon/viewer_offscreen/camera.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace {
constexpr const char* kViewNames[] = {"lateral", "frontal", "superior", "posterior", "oblique"};
}

ViewPreset parse_view(const std::string& name) {
  for (int i = 0; i < 5; ++i)
    if (name == kViewNames[i]) return static_cast<ViewPreset>(i);
  throw InputError("unknown view '" + name + "'; expected one of: lateral, frontal, superior, posterior, oblique");
}

std::string view_name(ViewPreset v) { return kViewNames[static_cast<int>(v)]; }

AnatomicalFrame anatomical_frame(const Landmarks& lm) {
  AnatomicalFrame f;
  const Eigen::Vector3d S0 = f.superior;
  Eigen::Vector3d S = S0, L = f.left;
  bool lateral_from_midline = false;

  // Mid-sagittal plane from the midline (and the two end landmarks): its normal is the lateral axis. The sign
  // cannot come from landmarks on the midline, so it follows the documented convention.
  std::vector<Eigen::Vector3d> pts = lm.midline;
  if (pts.size() >= 3) {
    pts.push_back(lm.glottis);
    pts.push_back(lm.lips);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    Eigen::MatrixXd M(pts.size(), 3);
    for (std::size_t i = 0; i < pts.size(); ++i) M.row(i) = (pts[i] - mean).transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinV);
    const Eigen::Vector3d sv = svd.singularValues();
    const bool finite = M.allFinite();
    // Non-collinear (second direction present) and nearly planar (third much smaller): a real sagittal curve.
    if (finite && sv(0) > 0 && sv(1) > 1e-2 * sv(0) && sv(2) < 0.2 * sv(1)) {
      Eigen::Vector3d n = svd.matrixV().col(2).normalized();
      if (n.dot(f.left) < 0) n = -n;
      if (std::abs(n.dot(S0)) < 0.9) {
        L = n;
        S = (S0 - S0.dot(L) * L).normalized();
        lateral_from_midline = true;
      }
    }
  }

  const Eigen::Vector3d a = lm.lips - lm.glottis;
  if (!a.allFinite() || a.norm() < 1e-9) {
    if (lateral_from_midline) {
      f.left = L;
      f.superior = S;
      f.anterior = L.cross(S);
      f.from_landmarks = true;
    }
    return f;
  }
  Eigen::Vector3d A;
  if (lateral_from_midline) {
    A = L.cross(S);
    if (A.dot(a) < 0) A = -A;  // a mirrored model: keep the lips in front, stay right-handed by flipping left
  } else {
    A = a - a.dot(S) * S;
    if (A.norm() < 1e-6 * a.norm()) return f;  // lips straight above the glottis: nothing to learn
    A.normalize();
  }
  f.anterior = A;
  f.superior = S;
  f.left = S.cross(A);
  f.from_landmarks = true;
  return f;
}

void check_camera(const Camera& c, const std::string& what) {
  const Eigen::Vector3d d = c.target - c.eye;
  if (!c.eye.allFinite() || !c.target.allFinite() || !c.up.allFinite())
    throw InputError(what + ": camera eye, target and up must be finite numbers");
  if (d.norm() < 1e-9) throw InputError(what + ": camera eye and target coincide; expected distinct points");
  if (c.up.norm() < 1e-12 || d.normalized().cross(c.up.normalized()).norm() < 1e-6)
    throw InputError(what + ": camera up vector is zero or parallel to the view direction");
  if (!c.orthographic && !(c.fov_deg > 0.0 && c.fov_deg < 170.0))
    throw InputError(what + ": camera field of view " + std::to_string(c.fov_deg) +
                     " deg is out of range; expected 0 < fov < 170");
  if (c.orthographic && !(c.ortho_height > 0.0 && std::isfinite(c.ortho_height)))
    throw InputError(what + ": orthographic camera needs ortho_height > 0 (mm visible top to bottom)");
}

Camera fit_camera(ViewPreset view, const Eigen::AlignedBox3d& bounds_in, const AnatomicalFrame& f, double aspect,
                  bool orthographic, double margin) {
  Eigen::AlignedBox3d bounds = bounds_in;
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite())
    bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1));
  if (bounds.sizes().maxCoeff() < 1e-9) bounds.extend(bounds.min() - Eigen::Vector3d::Constant(1));
  if (!(aspect > 0) || !std::isfinite(aspect)) aspect = 1.0;
  margin = std::clamp(margin, 0.0, 0.9);

  Eigen::Vector3d back = f.left, up = f.superior;  // back: from the target towards the eye
  switch (view) {
    case ViewPreset::lateral: back = f.left; break;
    case ViewPreset::frontal: back = f.anterior; break;
    case ViewPreset::posterior: back = -f.anterior; break;
    case ViewPreset::superior:
      back = f.superior;
      up = f.anterior;
      break;
    case ViewPreset::oblique: back = (f.left + 0.7 * f.anterior + 0.5 * f.superior).normalized(); break;
  }
  back.normalize();
  const Eigen::Vector3d right = up.cross(back).normalized();
  up = back.cross(right).normalized();

  const Eigen::Vector3d centre = bounds.center();
  Camera cam;
  cam.target = centre;
  cam.up = up;
  cam.orthographic = orthographic;
  const double tan_v = std::tan(cam.fov_deg * M_PI / 360.0), tan_h = tan_v * aspect, k = 1.0 / (1.0 - margin);
  double dist = 0.0, half_h = 0.0, depth = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p =
        bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)) - centre;
    const double x = std::abs(p.dot(right)), y = std::abs(p.dot(up)), z = p.dot(back);
    dist = std::max({dist, z + k * y / tan_v, z + k * x / tan_h});
    half_h = std::max({half_h, k * y, k * x / aspect});
    depth = std::max(depth, std::abs(z));
  }
  if (orthographic) {
    cam.ortho_height = 2.0 * half_h;
    dist = 2.0 * depth + bounds.sizes().norm();
  }
  cam.eye = centre + dist * back;
  return cam;
}

}  // namespace vtrecon
