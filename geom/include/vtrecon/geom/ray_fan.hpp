#pragma once
// A fan of rays in a plane, evenly spread around a point: what line-of-sight boundary detection (LoS) casts from
// its view point, and what `vtrecon bench` times as its ray floor.
#include <vector>
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/geom/plane.hpp>
#include <vtrecon/geom/polygon.hpp>

namespace vtrecon {

// The n unit directions in plane coordinates, direction i at angle 2 pi i / n from u towards v. With n a multiple of
// 4 the other quadrants are the first one turned by exact quarter turns (a quarter of the sin/cos calls; each
// direction within an ulp of the cos/sin of its own angle). n >= 1.
std::vector<Point2> fan_directions(int n);

// One ray per direction, from plane.to_3d(centre) along d.x u + d.y v (unit when d is), over t in [0, t_far] mm.
std::vector<Ray> ray_fan(const Plane& plane, const Point2& centre, const std::vector<Point2>& directions, double t_far);

}  // namespace vtrecon
