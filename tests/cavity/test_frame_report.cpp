// What the reconstruct tool reports, computed in the library (issue 14): the tract polygon, stretch volumes by
// sections, stretch records, sections.json and the ground-truth loader.
#include <gtest/gtest.h>

#include <fstream>

#include <vtrecon/cavity/compare_stretch_volume.hpp>
#include <vtrecon/cavity/load_ground_truth.hpp>
#include <vtrecon/cavity/sections_file_json.hpp>
#include <vtrecon/cavity/stretch_report.hpp>
#include <vtrecon/cavity/tract_polygon.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>

#include "test_paths.hpp"

using namespace vtrecon;

namespace {
SectionPolygon square(double x0, double side) {
  SectionPolygon p;
  p.shape.outer = {{x0, 0}, {x0 + side, 0}, {x0 + side, side}, {x0, side}};
  p.area = side * side;
  return p;
}
Section section(double s, double area) {
  Section sec;
  sec.s = s;
  sec.area = area;
  return sec;
}
}  // namespace

TEST(TractPolygon, SeedHolderElseLargest) {
  Section s;
  s.polygons = {square(0, 1), square(10, 3)};
  s.seed = {0.5, 0.5};
  EXPECT_EQ(tract_polygon(s), &s.polygons[0]);  // holds the seed although smaller
  s.seed = {-5, -5};
  EXPECT_EQ(tract_polygon(s), &s.polygons[1]);  // no seed holder: the largest
  s.polygons.clear();
  EXPECT_EQ(tract_polygon(s), nullptr);
}

TEST(CompareStretchVolume, TrapezoidsOverTheRunOnly) {
  const std::vector<Section> sections = {section(0, 100), section(2, 100), section(4, 200), section(6, 999)};
  SectionsComparison truth;
  for (double a : {0.0, 100.0, 100.0, 5.0}) {
    SectionTruth st;
    st.truth_area = a;
    truth.sections.push_back(st);
  }
  const auto c = compare_stretch_volume(sections, truth, PlaneRun{1, 2}, 321.0);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->sections_mm3, 2 * (100 + 200) / 2.0);  // planes 1..2 only
  EXPECT_DOUBLE_EQ(c->truth_sections_mm3, 200.0);
  EXPECT_DOUBLE_EQ(c->error, (300.0 - 200.0) / 200.0);
  EXPECT_DOUBLE_EQ(c->surface_mm3, 321.0);
  EXPECT_EQ(to_json(*c).at("truth_sections_mm3").get<double>(), 200.0);
  truth.sections.pop_back();  // not one truth entry per section: no comparison
  EXPECT_FALSE(compare_stretch_volume(sections, truth, PlaneRun{1, 2}, 0.0));
}

TEST(StretchReport, KeysOfTheContract) {
  Stretch st;
  st.first_plane = 3;
  st.last_plane = 9;
  st.s_begin = 6;
  st.s_end = 18;
  st.loft_error = "no polygon";
  const nlohmann::json j = stretch_report_json(st, 2, true);
  EXPECT_EQ(j.at("index"), 2);
  EXPECT_EQ(j.at("planes"), 7);
  EXPECT_EQ(j.at("s_end_mm"), 18.0);
  EXPECT_EQ(j.at("longest"), true);
  EXPECT_EQ(j.at("certified"), false);
  EXPECT_EQ(j.at("loft_error"), "no polygon");
  EXPECT_FALSE(j.contains("trimmed_from"));
  EXPECT_FALSE(j.contains("surface"));
  StretchComparison c;
  c.reference_faces_in_range = 5;
  c.stretch_to_reference.p95 = 0.25;
  EXPECT_EQ(to_json(c).at("stretch_to_reference").at("p95_mm"), 0.25);
}

TEST(SectionsFileJson, UnitsNamesAndOneEntryPerSection) {
  std::vector<Section> sections(2);
  sections[1].polygons = {square(0, 2)};
  update_measures(sections[1]);
  const nlohmann::json j = sections_file_json(sections, {"tongue", "palate"});
  EXPECT_EQ(j.at("units").at("area"), "mm^2");
  EXPECT_EQ(j.at("articulators").size(), 2u);
  EXPECT_EQ(j.at("sections").size(), 2u);
}

TEST(LoadGroundTruth, UnitsAndErrors) {
  const auto dir = test::scratch_dir("load_ground_truth");
  TriMesh tri;
  tri.V.resize(3, 3);
  tri.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  tri.F.resize(1, 3);
  tri.F << 0, 1, 2;
  save_mesh(tri, dir / "cavity.ply");
  std::ofstream(dir / "gt.json") << R"({"files": {"cavity": "cavity.ply", "mesh_units": "cm"}})";
  const TriMesh m = load_ground_truth_cavity(dir / "gt.json", "scene.json: /reconstruction/ground_truth");
  ASSERT_EQ(m.num_vertices(), 3);
  EXPECT_DOUBLE_EQ(m.V.col(0).maxCoeff(), 10.0);  // cm -> mm
  EXPECT_THROW(load_ground_truth_cavity(dir / "missing.json", "x"), InputError);
  std::ofstream(dir / "bad.json") << R"({"files": {}})";
  try {
    load_ground_truth_cavity(dir / "bad.json", "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected /files/cavity"), std::string::npos);
  }
}
