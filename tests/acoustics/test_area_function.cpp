// Area functions: CSV formats, section-to-segment conversion, volume-preserving resampling, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include <test_paths.hpp>
#include <vtrecon/acoustics/area_function.hpp>
#include <vtrecon/error.hpp>

using namespace vtrecon::acoustics;
namespace fs = std::filesystem;

namespace {
fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::current_path() / name;
  std::ofstream(p) << text;
  return p;
}

// The InputError message for a CSV, or "" if it loads.
std::string error_of(const std::string& text) {
  const fs::path p = write_file("bad_area_function.csv", text);
  try {
    read_area_function_csv(p);
  } catch (const vtrecon::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(AreaFunction, ReferenceFormatCentresToSegments) {
  const auto p = write_file("ref_af.csv", "x_cm_from_glottis,area_cm2\n0.25,1.0\n0.75,2.0\n1.25,3.0\n");
  const AreaFunction af = read_area_function_csv(p);
  ASSERT_EQ(af.size(), 3);
  for (double l : af.length) EXPECT_NEAR(l, 0.005, 1e-12);
  EXPECT_NEAR(af.area[0], 1e-4, 1e-16);
  EXPECT_NEAR(af.area[2], 3e-4, 1e-16);
  EXPECT_NEAR(af.total_length(), 0.015, 1e-12);
  EXPECT_NEAR(af.volume(), 6e-4 * 0.005, 1e-15);
  EXPECT_NEAR(af.perimeter_of(0), 2.0 * std::sqrt(std::numbers::pi * 1e-4), 1e-12);
}

TEST(AreaFunction, Story1996TableHasPaperSectionLength) {
  VTRECON_REQUIRE_SHARED();
  const AreaFunction af =
      read_area_function_csv(vtrecon::test::shared_dir() / "reference/areafunctions/story1996_aa.csv");
  ASSERT_EQ(af.size(), 44);
  for (double l : af.length) EXPECT_NEAR(l, 0.396825e-2, 2e-7);
  EXPECT_NEAR(af.total_length() * 100.0, 17.4603, 2e-4);
}

TEST(AreaFunction, SectionsBecomeCellsAndKeepTrapezoidVolume) {
  const auto p = write_file("sec_af.csv", "s_mm,area_mm2\n0,100\n10,200\n20,300\n40,100\n");
  const AreaFunction af = read_area_function_csv(p);
  ASSERT_EQ(af.size(), 4);
  const double expect_len[] = {5e-3, 10e-3, 15e-3, 10e-3};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(af.length[k], expect_len[k], 1e-12) << k;
  EXPECT_NEAR(af.total_length(), 0.040, 1e-12);
  // trapezoid rule: (100+200)/2*10 + (200+300)/2*10 + (300+100)/2*20 = 1500+2500+4000 mm^3
  EXPECT_NEAR(af.volume() * 1e9, 8000.0, 1e-6);
  EXPECT_TRUE(af.perimeter.empty());

  const auto q = write_file("sec_af_p.csv", "s_mm,area_mm2,perimeter_mm\n0,100,40\n10,200,60\n");
  const AreaFunction ap = read_area_function_csv(q);
  ASSERT_EQ(ap.perimeter.size(), 2u);
  EXPECT_NEAR(ap.perimeter_of(1), 0.060, 1e-12);
}

TEST(AreaFunction, ReconstructionCsvWithExtraColumnsAndLeakedPlanes) {
  // The header `vtrecon reconstruct` writes; the leaked plane (area 0) is left out, its neighbours span it.
  const auto p = write_file("rec_af.csv",
                            "s_mm,area_mm2,main_area_mm2,polygons,perimeter_mm,leaked\n"
                            "0,100,100,1,40,0\n10,200,150,2,70,0\n20,0,0,0,0,1\n30,300,300,1,80,0\n");
  const AreaFunction af = read_area_function_csv(p);
  ASSERT_EQ(af.size(), 3);
  EXPECT_EQ(af.dropped_sections, 1);
  EXPECT_NEAR(af.length[0], 5e-3, 1e-12);
  EXPECT_NEAR(af.length[1], 15e-3, 1e-12);  // from 5 to 20 mm: the midpoint with s = 30
  EXPECT_NEAR(af.length[2], 10e-3, 1e-12);
  EXPECT_NEAR(af.area[1], 200e-6, 1e-15);
  ASSERT_EQ(af.perimeter.size(), 3u);
  EXPECT_NEAR(af.perimeter[2], 0.080, 1e-12);
}

TEST(AreaFunction, ResamplingPreservesVolumeAndLength) {
  AreaFunction af;
  af.length = {0.01, 0.03, 0.02, 0.005};
  af.area = {1e-4, 4e-4, 0.5e-4, 2e-4};
  const AreaFunction r = resample_area_function(af, 37);
  ASSERT_EQ(r.size(), 37);
  EXPECT_NEAR(r.total_length(), af.total_length(), 1e-14);
  EXPECT_NEAR(r.volume(), af.volume(), 1e-15);
  for (double l : r.length) EXPECT_NEAR(l, af.total_length() / 37, 1e-14);
  // A segment entirely inside the second old segment keeps its area.
  EXPECT_NEAR(r.area[10], 4e-4, 1e-15);
}

TEST(AreaFunction, BadInputGivesClearErrors) {
  EXPECT_NE(error_of("x_cm_from_glottis,area_cm2\n0.25,1\n0.75,0\n").find("expected a finite area > 0"),
            std::string::npos);
  EXPECT_NE(error_of("x_cm_from_glottis,area_cm2\n0.25,1\n0.75,-2\n").find("row 3"), std::string::npos);
  EXPECT_NE(error_of("x_cm_from_glottis,area_cm2\n0.25,nan\n0.75,1\n").find("finite area"), std::string::npos);
  EXPECT_NE(error_of("x_cm_from_glottis,area_cm2\n0.25,1\n").find("at least two"), std::string::npos);
  EXPECT_NE(error_of("s_mm,area_mm2\n0,10\n5,10\n5,10\n").find("does not increase"), std::string::npos);
  EXPECT_NE(error_of("s_mm,area_mm2\n0,10\n5,abc\n").find("is not a number"), std::string::npos);
  EXPECT_NE(error_of("pos,area\n0,1\n1,1\n").find("unknown header"), std::string::npos);
  EXPECT_NE(error_of("s_mm,area_mm2\n0,10,3\n1,10\n").find("columns"), std::string::npos);
  EXPECT_THROW(read_area_function_csv("/nonexistent/af.csv"), vtrecon::InputError);
  EXPECT_THROW(sections_to_area_function({0.0, 1.0}, {1.0, std::nan("")}), vtrecon::InputError);
  EXPECT_THROW(uniform_tube(0.1, 1e-4, 1), vtrecon::InputError);
}
