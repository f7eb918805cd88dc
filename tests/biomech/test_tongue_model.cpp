// Loading the ArtiSynth hex tongue: mesh, orientation, muscles, attachments and the mapping onto tongue.obj.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include <vtrecon/biomech/read_muscle_macros.hpp>
#include <vtrecon/biomech/tongue_model.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/fem_io.hpp>

#include "test_paths.hpp"
#include "tongue_files.hpp"

using namespace vtrecon;
namespace fs = std::filesystem;

TEST(TongueModel, LoadsMeshMusclesAndAttachments) {
  VTRECON_REQUIRE_SHARED();
  const TongueModel m = load_tongue_model(badin_tongue_files());
  EXPECT_EQ(m.rest.rows(), 946);
  EXPECT_EQ(m.hexes.size(), 740u);
  EXPECT_GT(m.min_rest_jacobian, 0);
  ASSERT_EQ(m.muscles.size(), 21u);
  EXPECT_EQ(m.muscles[0].name, "GGP_L");
  EXPECT_EQ(m.muscles[20].name, "SL");
  EXPECT_EQ(m.muscles[0].fibres.size(), 12u);
  EXPECT_EQ(m.muscles[16].fibres.size(), 51u);  // TRANS_L
  EXPECT_DOUBLE_EQ(m.muscles[0].max_force, 37.0 / 2);
  EXPECT_DOUBLE_EQ(m.muscles[20].max_force, 19.0);
  EXPECT_EQ(m.jaw_nodes.size(), 59u);
  EXPECT_EQ(m.hyoid_nodes.size(), 56u);
  ASSERT_EQ(m.fixed_points.size(), 2u);
  // Styloglossus fibres end on the styloid point of their own side.
  for (const char* side : {"STY_L", "STY_R"}) {
    const auto& mu = *std::find_if(m.muscles.begin(), m.muscles.end(), [&](const TongueMuscle& x) { return x.name == side; });
    double ysum = 0;
    int anchor = 0;
    for (const auto& f : mu.fibres)
      for (int p : f) {
        if (p < 0) anchor = -1 - p;
        else ysum += m.rest(p, 1);
      }
    EXPECT_GT(m.fixed_points[static_cast<size_t>(anchor)].y() * ysum, 0) << side;
  }
}

// The rest posture is the scene's tongue.obj: every vertex is a node within 1e-6 mm, and every triangle of the obj
// lies on a boundary face of the hex mesh (same surface, same triangles).
TEST(TongueModel, RestPostureEqualsTongueObj) {
  VTRECON_REQUIRE_SHARED();
  const TongueModel m = load_tongue_model(badin_tongue_files());
  EXPECT_LE(m.surface_match_error, 1e-6);
  FemMesh fem;
  fem.nodes = m.rest;
  fem.cells = m.hexes;
  const FemSurface s = extract_fem_surface(fem);
  EXPECT_EQ(s.surface.num_faces(), m.surface.num_faces());
  EXPECT_EQ(s.used_nodes, m.surface.num_vertices());
  // Boundary face node sets of the hex mesh (quads), then each obj triangle must be inside one.
  static constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::map<std::set<int>, int> count;
  for (const auto& c : m.hexes)
    for (const auto& f : kFaces) count[{c[f[0]], c[f[1]], c[f[2]], c[f[3]]}]++;
  std::vector<std::set<int>> boundary;
  for (const auto& [k, v] : count)
    if (v == 1) boundary.push_back(k);
  int outside = 0;
  for (int t = 0; t < m.surface.num_faces(); ++t) {
    const std::set<int> tri{m.surface_nodes[m.surface.F(t, 0)], m.surface_nodes[m.surface.F(t, 1)],
                            m.surface_nodes[m.surface.F(t, 2)]};
    const bool on = std::any_of(boundary.begin(), boundary.end(), [&](const std::set<int>& b) {
      return std::includes(b.begin(), b.end(), tri.begin(), tri.end());
    });
    outside += on ? 0 : 1;
  }
  EXPECT_EQ(outside, 0);
  const TriMesh rest = tongue_surface(m, m.rest);
  EXPECT_LE((rest.V - m.surface.V).cwiseAbs().maxCoeff(), 1e-6);
}

namespace {

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path dir = vtrecon::test::scratch_dir("macros");
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(MuscleMacros, ParsesTheSubset) {
  const fs::path f = write_file("m.mac", "! c\nnb = 2\nmuscleName(1) = 'A_L'\nmuscleName(2)= 'B'\n"
                                         "ESEL,S,ELEM,,3\nESEL,A,ELEM,,10,14,2 \nCM,A_L,ELEM\nESEL,S,ELEM,,5,6\nCM,B,ELEM\r\n");
  const MuscleElementSets s = read_muscle_element_sets(f);
  ASSERT_EQ(s.names.size(), 2u);
  EXPECT_EQ(s.elements.at("A_L"), (std::vector<int>{3, 10, 12, 14}));
  EXPECT_EQ(s.elements.at("B"), (std::vector<int>{5, 6}));
  const fs::path g = write_file("f.mac", "/NOPR\n*DIM,FIBER,,2,1,1\nFIBER(1,1,1)=7\nFIBER(2,1,1)=9\n"
                                         "NB_NODES_FIBER(1,1)=2\nNB_FIBERS(1)=1\n");
  const MuscleFibres fb = read_muscle_fibres(g);
  ASSERT_EQ(fb.fibres.size(), 1u);
  EXPECT_EQ(fb.fibres[0][0], (std::vector<int>{7, 9}));
}

TEST(MuscleMacros, UnparsableLineNamesFileAndLine) {
  const fs::path f = write_file("bad.mac", "ESEL,S,ELEM,,3\nESEL,R,ELEM,,4\nCM,A,ELEM\n");
  const std::string e = error_of([&] { read_muscle_element_sets(f); });
  EXPECT_NE(e.find("bad.mac:2: cannot parse \"ESEL,R,ELEM,,4\""), std::string::npos) << e;
  const fs::path g = write_file("badf.mac", "FIBER(1,1,1)=7\nFIBER(2,1,1)=x9\n");
  const std::string e2 = error_of([&] { read_muscle_fibres(g); });
  EXPECT_NE(e2.find("badf.mac:2: cannot parse"), std::string::npos) << e2;
  const fs::path h = write_file("cnt.mac", "FIBER(1,1,1)=7\nFIBER(2,1,1)=8\nNB_NODES_FIBER(1,1)=3\n");
  EXPECT_NE(error_of([&] { read_muscle_fibres(h); }).find("cnt.mac:3: NB_NODES_FIBER says 3"), std::string::npos);
}

TEST(TongueModel, AttachmentIndexOutOfRangeNamesFileAndLine) {
  VTRECON_REQUIRE_SHARED();
  TongueModelFiles files = badin_tongue_files();
  const fs::path dir = vtrecon::test::scratch_dir("attach");
  std::ofstream(dir / "jaw.txt") << "1 2 3\n4 946 5\n";
  files.jaw_attachments = (dir / "jaw.txt").string();  // absolute: replaces the directory
  const std::string e = error_of([&] { load_tongue_model(files); });
  EXPECT_NE(e.find("jaw.txt:2: attachment node index 946 out of range, expected an integer 0..945"), std::string::npos)
      << e;
}
