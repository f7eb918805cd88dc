#pragma once
// GC, growing circles (thesis ch. 8.1 C; Dabbaghchian 2018): a disk grows from the seed until it touches a boundary;
// new disks are spawned on the free part of the union's border (where a border point is neither inside another
// disk nor on a boundary), and only disks whose free radius is at least `r_min_mm` are kept. A sample whose free
// radius is just short of r_min_mm is pushed away from its nearest boundary point to slide into passages at least
// 2*r_min_mm wide. The region is the union of the disks, traced on a grid (marching squares on the distance to the
// union), with every contour vertex within `snap_factor * r_min_mm` of an articulator moved onto its nearest boundary
// point: the contour lies on the true boundary where the disks touch it and crosses gaps narrower than 2*r_min_mm with
// straight bridge edges (label kBridgeEdge, listed in diagnostics.bridges). So r_min_mm is the gap-closing scale and
// side cavities wider than 2*r_min_mm are found. Results may hold several polygons (find_enclosed) and polygons with
// holes (an articulator section inside the air). Open chains are walls like any other. Plain double precision, no CGAL.
// The rings are always simple, disjoint and nested correctly (outer CCW, holes CW): a vertex whose snap would make
// edges cross or touch (or leave a spike sharper than 15 degrees) keeps its traced position; a ring that cannot be
// made simple that way keeps its whole traced contour, and diagnostics.message says so.
#include <vtrecon/cavity/detect_boundary_gb.hpp>
#include <vtrecon/geom/embree_scene.hpp>

namespace vtrecon {

struct GcOptions {
  BoundaryWindow window;
  // The smallest disk: passages narrower than 2 r_min_mm are not entered. 0.5 mm: finer than the narrowest
  // constriction the tract keeps open (~1 mm), coarse enough to stay out of tessellation cracks between meshes.
  double r_min_mm = 0.5;
  int samples_per_disk = 24;   // border points tried per disk
  int max_disks = 50000;       // per plane; exceeding it is a RunError (r_min_mm far too small for the window)
  double grid_step_mm = 0.0;   // contour tracing grid; 0: automatic (about r_min_mm / 4, at most 512 cells across)
  // Budget of the contour grid: more cells than this (over the box of the region's disks) is a RunError naming
  // the plane's grid size. 4M = 2000 x 2000, 16 times the automatic grid's most (512 x 512); only an explicit
  // grid_step_mm far below r_min_mm / 4 reaches it (the grid's memory grows as 1 / grid_step_mm^2).
  int max_grid_cells = 4'000'000;
  double snap_factor = 2.0;  // contour vertices closer than snap_factor * r_min_mm to an articulator are snapped
  // Also grow regions from every enclosed free area of the window that the seed's region does not reach (side
  // cavities that are separate in this plane, e.g. the piriform fossae below the aryepiglottic folds). Regions
  // that reach the window are outside air and are dropped.
  bool find_enclosed = false;
  // With find_enclosed: enclosed regions farther than this (gap between disks) from the seed's region are air
  // outside the tract (between outer faces of articulators) and are dropped. 5 mm: a side cavity of the tract lies
  // across a wall of a few mm from it; air between outer faces lies farther.
  double enclosed_max_distance_mm = 5.0;
  // With a 3D scene given: a disk centre must also have a 3D clearance (distance to the nearest articulator
  // surface, EmbreeScene::closest_point) of at least r_min_mm. A seam of width w that the plane crosses at angle a
  // looks w / sin(a) wide in the cut; in 3D it stays w, so seams narrower than 2 * r_min_mm are never entered, whatever
  // the angle, and a plane lying inside a slit is not flooded through it. The disk keeps its in-plane radius, so the
  // contour still reaches the cut where the walls are. Off by default: on the default phantom it rejects disks
  // along walls that meet the planes obliquely and the contour no longer reaches them (max distance 0.43 -> 4.8 mm);
  // until the disks keep their reach there, it is a setting for scenes with grazing seams (gc.clearance_3d).
  bool clearance_3d = false;
  // An open chain in the cut is a surface the data stops on (a bone cropped at the top, a one-sided sheet such as a
  // posterior pharynx wall): the air lies on one side of it. A region whose disks touch both sides of one open chain
  // has gone round its end or through a hole, into tissue or outside air, and is treated as a leak (escape route
  // from the seed to that disk) for sealing to close. Orientation-free: the side first touched, nearest the seed,
  // is the air side, so inverted normals do not matter. On by default: closed meshes give closed chains and are
  // unaffected; only a thin open sheet with air on both sides (an open velum as a sheet) is cut at its end, which is
  // where the nasal branch would be ended anyway.
  bool open_chain_sides = true;
  // With find_enclosed and a 3D scene: an enclosed side region is dropped when every disk of it is at least twice as
  // wide in the cut as its 3D clearance and that clearance is under r_min_mm (a seam cut obliquely: a sliver of false
  // air). Off by default: on the seam defect phantom rotated 45 degrees it takes the maximum distance from 6.6 mm to
  // 0.66 mm, but on the default phantom it also drops part of a thin side branch (mean 0.021 -> 0.026 mm, volume
  // -0.19 % -> -0.32 %).
  bool enclosed_clearance_3d = false;
  // A part of the seed's region joined to the rest only through a neck narrower than this fraction of the widest
  // disk on either side, and smaller than the seed's side, is a pocket beside the tract (the vestibule behind a slit
  // between the teeth, a cheek pocket) and is left out. The neck is measured on the widest path from the seed over
  // the overlapping disks (their smaller radius). 0 disables. Off by default: in a plane a pocket of outside air
  // and a side branch of the tract (a piriform fossa joined through a narrow channel) look alike. On the vestibule
  // defect phantom 0.5 takes the surface from mean 0.13 / max 6.4 mm / +1.4 % to 0.026 / 1.7 mm / -0.16 %, and on
  // Badin the median area error against the lumen from 55 % to 47 %, but on the default phantom it cuts side
  // branches off where they join through narrow channels (max 0.43 -> 7.2 mm, volume -0.19 % -> -1.2 %).
  double pocket_neck_ratio = 0.0;
};

// Throws InputError for non-finite input, a seed outside the window or options out of range; RunError when the seed
// lies inside an articulator or no disk of radius r_min_mm fits at the seed. A region reaching the window is a leak:
// a Section without polygons, with diagnostics.leaked, leak_point and message set. A plane that cuts no articulator
// leaks at once.
Section detect_boundary_gc(const PlaneSlice& slice, const Point2& seed, const GcOptions& options = {});
// The same with 3D clearances against `scene` (see GcOptions::clearance_3d); `scene` must hold the articulators
// whose cut `slice` is (geometry id == articulator index). Chains with an articulator index beyond the scene's
// geometries (virtual walls, e.g. the seals of detect_boundary_sealed) are walls in the plane only.
Section detect_boundary_gc(const PlaneSlice& slice, const Point2& seed, const GcOptions& options,
                           const EmbreeScene& scene);

}  // namespace vtrecon
