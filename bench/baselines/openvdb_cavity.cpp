// Baseline (not library API): the voxel pipeline a user would write with OpenVDB. Each articulator becomes a
// narrow-band level set; the union is closed morphologically (dilate by r, erode by r) so that gaps narrower than
// about 2r between articulators are sealed; the air is flood-filled (6-connected) from the scene's midline points
// inside the slab between the glottis and lip planes (the open ends closed the way a user would); the cavity is
// the zero level of max(-tissue, slab) on the filled voxels, extracted with volumeToMesh.
//
//   openvdb_cavity SCENE --voxel 0.5 --closing 0.5 [--threads 1] --out cavity.ply
// prints one JSON line: per-step and total compute time, peak memory, voxels filled, faces, volume.
#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>

#include "baseline_cli.hpp"

namespace {

using Clock = std::chrono::steady_clock;

int run(const std::string& scene_file, double voxel, double closing, const std::string& out) {
  openvdb::initialize();
  const vtrecon::Scene scene = vtrecon::load_scene(scene_file);
  const auto& mid = scene.landmarks.midline;
  if (mid.size() < 3)
    throw vtrecon::InputError(scene_file + ": /landmarks/midline: expected at least 3 points (the seeds)");
  nlohmann::json steps;
  const auto t_all = Clock::now();

  // 1. Level sets, union. The band must hold the closing's dilation.
  auto t = Clock::now();
  const float half_width = static_cast<float>(std::max(3.0, std::ceil(closing / voxel) + 3.0));
  const auto xf = openvdb::math::Transform::createLinearTransform(voxel);
  openvdb::FloatGrid::Ptr tissue;
  for (const vtrecon::Articulator& a : scene.articulators) {
    std::vector<openvdb::Vec3s> pts(static_cast<size_t>(a.mesh.num_vertices()));
    std::vector<openvdb::Vec3I> tris(static_cast<size_t>(a.mesh.num_faces()));
    for (int i = 0; i < a.mesh.num_vertices(); ++i)
      pts[static_cast<size_t>(i)] = openvdb::Vec3s(static_cast<float>(a.mesh.V(i, 0)),
                                                   static_cast<float>(a.mesh.V(i, 1)),
                                                   static_cast<float>(a.mesh.V(i, 2)));
    for (int f = 0; f < a.mesh.num_faces(); ++f)
      tris[static_cast<size_t>(f)] = openvdb::Vec3I(static_cast<uint32_t>(a.mesh.F(f, 0)),
                                                    static_cast<uint32_t>(a.mesh.F(f, 1)),
                                                    static_cast<uint32_t>(a.mesh.F(f, 2)));
    auto g = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xf, pts, tris, half_width);
    if (!tissue)
      tissue = g;
    else
      openvdb::tools::csgUnion(*tissue, *g);
  }
  steps["level_sets_union_s"] = vtrecon::baseline::seconds_since(t);

  // 2. Closing: LevelSetFilter::offset adds to phi, so a negative offset dilates the tissue.
  t = Clock::now();
  if (closing > 0) {
    openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*tissue);
    filter.offset(static_cast<float>(-closing));
    filter.offset(static_cast<float>(closing));
  }
  steps["closing_s"] = vtrecon::baseline::seconds_since(t);

  // 3. Flood fill of the air from the seeds, inside the slab between the end planes (dense visited array over the
  // tissue's bounding box).
  t = Clock::now();
  const Eigen::Vector3d g0 = mid.front(), gn = (mid[1] - mid[0]).normalized();
  const Eigen::Vector3d l0 = mid.back(), ln = (mid.back() - mid[mid.size() - 2]).normalized();
  auto slab = [&](const Eigen::Vector3d& p) { return std::max(-(p - g0).dot(gn), (p - l0).dot(ln)); };
  const openvdb::CoordBBox box = tissue->evalActiveVoxelBoundingBox();
  const openvdb::Coord lo = box.min(), dim = box.dim();
  const int64_t nx = dim.x(), ny = dim.y(), nz = dim.z();
  std::vector<uint8_t> state(static_cast<size_t>(nx * ny * nz), 0);  // 1 queued/filled
  auto index = [&](const openvdb::Coord& c) {
    return ((static_cast<int64_t>(c.z() - lo.z()) * ny) + (c.y() - lo.y())) * nx + (c.x() - lo.x());
  };
  auto world = [&](const openvdb::Coord& c) {
    const openvdb::Vec3d w = xf->indexToWorld(c);
    return Eigen::Vector3d(w.x(), w.y(), w.z());
  };
  auto acc = tissue->getConstAccessor();
  auto is_air = [&](const openvdb::Coord& c) { return acc.getValue(c) > 0 && slab(world(c)) < 0; };
  std::vector<openvdb::Coord> queue, filled;
  for (size_t i = 1; i + 1 < mid.size(); ++i) {
    const openvdb::Coord c = xf->worldToIndexCellCentered(openvdb::Vec3d(mid[i].x(), mid[i].y(), mid[i].z()));
    if (!box.isInside(c) || !is_air(c)) continue;
    if (state[static_cast<size_t>(index(c))]) continue;
    state[static_cast<size_t>(index(c))] = 1;
    queue.push_back(c);
  }
  if (queue.empty()) throw vtrecon::RunError("no midline seed lies in the air (after closing)");
  bool touched_box = false;
  static const openvdb::Coord nb[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!queue.empty()) {
    const openvdb::Coord c = queue.back();
    queue.pop_back();
    filled.push_back(c);
    for (const openvdb::Coord& d : nb) {
      const openvdb::Coord n = c + d;
      if (!box.isInside(n)) {
        touched_box = true;  // the air reached the bounding box: the fill leaked out of the tract
        continue;
      }
      uint8_t& s = state[static_cast<size_t>(index(n))];
      if (s || !is_air(n)) continue;
      s = 1;
      queue.push_back(n);
    }
  }
  steps["flood_fill_s"] = vtrecon::baseline::seconds_since(t);

  // 4. Cavity field on the filled voxels and their neighbours; everything else stays outside (background).
  t = Clock::now();
  const float background = half_width * static_cast<float>(voxel);
  auto cavity = openvdb::FloatGrid::create(background);
  cavity->setTransform(xf->copy());
  cavity->setGridClass(openvdb::GRID_LEVEL_SET);
  auto cacc = cavity->getAccessor();
  auto field = [&](const openvdb::Coord& c) {
    return std::max(-acc.getValue(c), static_cast<float>(slab(world(c))));
  };
  for (const openvdb::Coord& c : filled) {
    cacc.setValue(c, field(c));
    for (const openvdb::Coord& d : nb) {
      const openvdb::Coord n = c + d;
      if (box.isInside(n) && state[static_cast<size_t>(index(n))]) continue;
      cacc.setValue(n, std::max(field(n), 0.0f));
    }
  }
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*cavity, points, tris, quads, 0.0, 0.0);
  steps["extract_s"] = vtrecon::baseline::seconds_since(t);
  const double compute_s = vtrecon::baseline::seconds_since(t_all);

  vtrecon::TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(),
      points[i].z();
  m.F.resize(static_cast<Eigen::Index>(tris.size() + 2 * quads.size()), 3);
  Eigen::Index r = 0;
  for (const auto& f : tris) m.F.row(r++) << static_cast<int>(f[0]), static_cast<int>(f[1]), static_cast<int>(f[2]);
  for (const auto& q : quads) {
    m.F.row(r++) << static_cast<int>(q[0]), static_cast<int>(q[1]), static_cast<int>(q[2]);
    m.F.row(r++) << static_cast<int>(q[0]), static_cast<int>(q[2]), static_cast<int>(q[3]);
  }
  double volume = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    volume += a.dot(b.cross(c)) / 6.0;
  }
  if (volume < 0) {  // report the cavity with outward normals
    m.F.col(1).swap(m.F.col(2));
    volume = -volume;
  }
  if (m.num_faces() == 0) throw vtrecon::RunError("volumeToMesh produced no surface");
  vtrecon::save_mesh(m, out);
  return vtrecon::baseline::report(
      {{"tool", "openvdb_cavity"}, {"voxel_mm", voxel}, {"closing_mm", closing},
       {"threads", tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)},
       {"steps_s", steps}, {"compute_time_s", compute_s}, {"filled_voxels", filled.size()},
       {"leaked_to_bounding_box", touched_box}, {"faces", m.num_faces()}, {"volume_mm3", volume}, {"out", out}});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Baseline: the vocal-tract cavity by an OpenVDB voxel pipeline (level sets, closing, flood fill)"};
  std::string scene, out;
  double voxel = 0.5, closing = 0.5;
  int threads = 1;
  app.add_option("scene", scene, "Scene file (JSON)")->required();
  app.add_option("--voxel", voxel, "Voxel size, mm")->check(CLI::PositiveNumber);
  app.add_option("--closing", closing, "Morphological closing radius, mm (0: none)")->check(CLI::NonNegativeNumber);
  app.add_option("--threads", threads, "TBB threads OpenVDB may use (default 1: like VTRecon's single-thread figures)")
      ->check(CLI::PositiveNumber);
  app.add_option("-o,--out", out, "Output cavity mesh (.ply/.obj/.stl)")->required();
  return vtrecon::baseline::run_main(app, argc, argv, "openvdb_cavity", scene, [&] {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    return run(scene, voxel, closing, out);
  });
}
