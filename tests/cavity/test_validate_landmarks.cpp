// Landmark checks before any slicing: inside an articulator, or farther apart than the scene, is an InputError
// naming the landmark; a landmark in the air, or behind an open sheet, passes.
#include <gtest/gtest.h>

#include "slicing_test_shapes.hpp"
#include <vtrecon/cavity/validate_landmarks.hpp>
#include <vtrecon/error.hpp>

using namespace vtrecon;

namespace {

Scene two_boxes() {
  Scene s;
  s.source = "test_scene.json";
  for (const auto& [lo, hi] : {std::pair<Eigen::Vector3d, Eigen::Vector3d>{{0, 0, 0}, {10, 10, 10}},
                               {{20, 0, 0}, {30, 10, 10}}}) {
    const test::Shape b = test::box(lo, hi);
    Articulator a;
    a.name = s.articulators.empty() ? "tongue" : "palate";
    a.mesh.V = Eigen::Map<const MatrixX3d>(b.V.data(), b.num_vertices(), 3);
    a.mesh.F = Eigen::Map<const MatrixX3i>(b.F.data(), b.num_faces(), 3);
    s.articulators.push_back(a);
  }
  s.landmarks.glottis = {15, 5, 5};  // the air between the boxes
  s.landmarks.lips = {15, 5, 8};
  return s;
}

EmbreeScene bvh_of(const Scene& s) {
  std::vector<MeshView> v;
  for (const Articulator& a : s.articulators) v.push_back({a.mesh.V.data(), a.mesh.num_vertices(), a.mesh.F.data(), a.mesh.num_faces()});
  return EmbreeScene(v);
}

std::string message(const Scene& s) {
  try {
    validate_landmarks(s, bvh_of(s));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ValidateLandmarks, AirPasses) { EXPECT_EQ(message(two_boxes()), ""); }

TEST(ValidateLandmarks, InsideAnArticulatorIsNamed) {
  Scene s = two_boxes();
  s.landmarks.lips = {25, 5, 5};
  const std::string m = message(s);
  EXPECT_NE(m.find("/landmarks/lips"), std::string::npos) << m;
  EXPECT_NE(m.find("palate"), std::string::npos) << m;
  EXPECT_NE(m.find("test_scene.json"), std::string::npos) << m;
}

TEST(ValidateLandmarks, FartherApartThanTheSceneIsAnError) {
  Scene s = two_boxes();
  s.landmarks.lips = {15, 5, 1e6};  // a kilometre away
  const std::string m = message(s);
  EXPECT_NE(m.find("apart"), std::string::npos) << m;
}

TEST(ValidateLandmarks, NonFiniteIsAnError) {
  Scene s = two_boxes();
  s.landmarks.glottis.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(s).find("/landmarks/glottis"), std::string::npos);
}
