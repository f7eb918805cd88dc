#pragma once
// The cross-section plots of a reconstructed frame: each plane's detected region with every articulator's cut.
#include <vector>

#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/scene.hpp>
#include <vtrecon/viewer_offscreen/plot_section.hpp>

namespace vtrecon {

// One plot per section of `frame` (pointing into frame.sections: keep `frame` alive), with the plane's cut chains
// (frame.slices, empty for LoS) and the scene's articulator roles (colours) and names (legend).
std::vector<SectionPlot> frame_section_plots(const FrameResult& frame, const Scene& scene);

}  // namespace vtrecon
