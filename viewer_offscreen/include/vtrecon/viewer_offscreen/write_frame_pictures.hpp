#pragma once
// The pictures of one reconstructed frame (what `vtrecon reconstruct --render` writes): write_standard_pictures
// with the frame's section plots, the cavity shown, and the ground truth's area function when there is one.
#include <filesystem>
#include <vector>
#include <vtrecon/cavity/compare_sections.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

// lateral.png, frontal.png, cavity_lateral.png, cavity_oblique.png, the contact sheet of sections (each
// articulator's cut with the detected region) and the area function, in `dir`. The cavity shown is
// `stretch_union` when it has faces (every certified stretch), else frame.surface when it was certified, else
// none. With `truth_sections` the truth's areas in the same planes are drawn dashed as "ground truth (same
// planes)". Returns the files written.
std::vector<std::filesystem::path> write_frame_pictures(const Scene& scene, const FrameResult& frame,
                                                        const SectionsComparison* truth_sections,
                                                        const TriMesh& stretch_union, const std::filesystem::path& dir);

}  // namespace vtrecon
