#pragma once
// Nearest point of a silo floor: the plane z = floor.z minus its open holes. One wall with holes
// instead of floor pieces tiled around the gates, because tiles share edges and a grain resting
// on a seam would touch two pieces and feel its weight twice.
#include "silosense/dem/wall.h"

namespace silosense::dem {

// Distance and normal from the floor to the centre x, with `open[k]` telling whether hole k is
// open (a closed hole is floor). Exact for convex polygon and circular holes: outside every open
// hole the nearest point is the projection; inside one it lies on that hole's rim.
WallProximity floor_proximity(const FloorWall& floor, const std::vector<char>& open, const Vec3& x);

}  // namespace silosense::dem
