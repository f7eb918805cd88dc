// frame_section_plots: the plots `vtrecon reconstruct --render` draws (issue 14: moved out of the tool).
#include <gtest/gtest.h>

#include <vtrecon/viewer_offscreen/frame_section_plots.hpp>

using namespace vtrecon;

TEST(FrameSectionPlots, CutsRolesAndNamesPerSection) {
  FrameResult r;
  r.sections.resize(2);
  r.slices.resize(2);
  r.slices[1].chains.push_back({{{0, 0}, {1, 0}, {1, 1}}, true, 1});
  Scene scene;
  scene.articulators.resize(2);
  scene.articulators[0].name = "tongue";
  scene.articulators[1].name = "palate";
  scene.articulators[1].role = Role::hard_palate;
  const std::vector<SectionPlot> plots = frame_section_plots(r, scene);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(plots[1].section, &r.sections[1]);
  EXPECT_TRUE(plots[0].cuts.empty());
  ASSERT_EQ(plots[1].cuts.size(), 1u);
  EXPECT_EQ(plots[1].cuts[0].points.size(), 3u);
  EXPECT_TRUE(plots[1].cuts[0].closed);
  EXPECT_EQ(plots[1].cuts[0].articulator, 1);
  EXPECT_EQ(plots[0].names, (std::vector<std::string>{"tongue", "palate"}));
  EXPECT_EQ(plots[0].roles[1], Role::hard_palate);
}
