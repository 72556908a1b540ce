// Distance queries for immersed-boundary backends (CGAL AABB tree over the triangles): closest
// point and its normal, unsigned distance, and for closed meshes the signed distance (negative
// inside) with the sign from angle-weighted pseudo-normals (Baerentzen and Aanaes 2005), so one
// tree query gives it. 2D polylines: the same over segments.
#pragma once

#include <memory>

#include "fish/geometry/mesh.hpp"

namespace fish::geometry {

struct Closest {
  Point point = Point::Zero();   // the closest point of the surface
  Point normal = Point::Zero();  // outward unit normal there (the face's; for sheets one side's)
  double distance = 0;           // unsigned
  double signed_distance = 0;    // closed shapes: negative inside; sheets: = distance
};

class DistanceField {
 public:
  explicit DistanceField(const Mesh& mesh);
  ~DistanceField();
  DistanceField(DistanceField&&) noexcept;
  DistanceField& operator=(DistanceField&&) noexcept;

  Closest closest(const Point& p) const;
  double signed_distance(const Point& p) const { return closest(p).signed_distance; }
  bool inside(const Point& p) const { return closest(p).signed_distance < 0; }
  bool closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fish::geometry
