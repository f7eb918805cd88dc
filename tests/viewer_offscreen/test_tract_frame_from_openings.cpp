// tract_frame_from_openings (issue 14: the view of `vtrecon acoustics3d`'s |p| pictures, out of the tool): the
// frame from the glottis and lip caps of a labelled box, and the documented fallback when the caps say nothing.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/viewer_offscreen/tract_frame_from_openings.hpp>

#include "render_test_shapes.hpp"

using namespace vtrecon;

namespace {

// make_box's faces, two triangles each: 0-1 z = lo, 2-3 z = hi, 4-5 y = lo, 6-7 y = hi, 8-9 x = lo, 10-11 x = hi.
enum BoxFace { z_lo = 0, z_hi = 2, y_lo = 4, y_hi = 6, x_lo = 8, x_hi = 10 };

TriMesh labelled_box(std::initializer_list<BoxFace> inlet, std::initializer_list<BoxFace> outlet) {
  TriMesh m = test::make_box({0, 0, 0}, {10, 20, 30});
  m.labels = Eigen::VectorXi::Constant(m.num_faces(), surface_label::wall(0));
  for (BoxFace f : inlet) m.labels[f] = m.labels[f + 1] = surface_label::inlet;
  for (BoxFace f : outlet) m.labels[f] = m.labels[f + 1] = surface_label::outlet;
  return m;
}

void expect_frame(const AnatomicalFrame& f, const Eigen::Vector3d& superior, const Eigen::Vector3d& anterior,
                  const Eigen::Vector3d& left) {
  EXPECT_TRUE(f.from_landmarks);
  EXPECT_LT((f.superior - superior).norm(), 1e-12) << f.superior.transpose();
  EXPECT_LT((f.anterior - anterior).norm(), 1e-12) << f.anterior.transpose();
  EXPECT_LT((f.left - left).norm(), 1e-12) << f.left.transpose();
  EXPECT_LT((f.anterior.cross(f.left) - f.superior).norm(), 1e-12);  // right-handed, as AnatomicalFrame promises
}

void expect_fallback(const AnatomicalFrame& f) {
  const AnatomicalFrame convention;
  EXPECT_FALSE(f.from_landmarks);
  EXPECT_EQ(f.superior, convention.superior);
  EXPECT_EQ(f.anterior, convention.anterior);
  EXPECT_EQ(f.left, convention.left);
}

}  // namespace

TEST(TractFrameFromOpenings, SuperiorAgainstTheGlottisAnteriorAlongTheLips) {
  // Glottis cap on y = 0 (outward -y): superior is +y. Lips on x = 10 (outward +x): anterior +x; left = y x x = -z.
  expect_frame(tract_frame_from_openings(labelled_box({y_lo}, {x_hi})), Eigen::Vector3d::UnitY(),
               Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ());
  // The lip cap's normal is made orthogonal to superior: lips over x = 0 and the top z = 30 (normal sum
  // 600 (-x) + 200 (+z), tilted up) with the glottis at the bottom still give anterior -x, the scene convention's
  // axes, now found from the caps.
  expect_frame(tract_frame_from_openings(labelled_box({z_lo}, {x_lo, z_hi})), Eigen::Vector3d::UnitZ(),
               -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY());
}

TEST(TractFrameFromOpenings, FollowsARotatedMesh) {
  TriMesh m = labelled_box({z_lo}, {x_lo});
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  m.V = (m.V * R.transpose()).eval();
  expect_frame(tract_frame_from_openings(m), R * Eigen::Vector3d::UnitZ(), R * -Eigen::Vector3d::UnitX(),
               R * -Eigen::Vector3d::UnitY());
}

TEST(TractFrameFromOpenings, DegenerateCapsGiveTheSceneConvention) {
  expect_fallback(tract_frame_from_openings(labelled_box({z_lo}, {z_hi})));          // parallel caps: no anterior left
  expect_fallback(tract_frame_from_openings(labelled_box({z_lo}, {})));              // no lip cap
  expect_fallback(tract_frame_from_openings(labelled_box({}, {x_lo})));              // no glottis cap
  expect_fallback(tract_frame_from_openings(test::make_box({0, 0, 0}, {1, 1, 1})));  // no labels at all
  // Lips all but parallel to the glottis: a top face sloped by 0.05 leaves 1/20 of its normal sideways, under the
  // 1/10 threshold; sloped by 0.2 it leaves 0.196, enough to tell anterior (-x, where the slope faces).
  auto sloped_top = [](double slope) {
    TriMesh m = labelled_box({z_lo}, {z_hi});
    for (int v : {4, 5, 6, 7}) m.V(v, 2) += slope * m.V(v, 0);
    return m;
  };
  expect_fallback(tract_frame_from_openings(sloped_top(0.05)));
  expect_frame(tract_frame_from_openings(sloped_top(0.2)), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX(),
               -Eigen::Vector3d::UnitY());
}
