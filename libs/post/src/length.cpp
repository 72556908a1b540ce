// The swimmer's length for BL/s and Re when the case does not give post.length.
#include <algorithm>
#include <limits>

#include "fish/case/diagnostic.hpp"
#include "fish/geometry/case_shapes.hpp"
#include "fish/mbd/case_model.hpp"
#include "fish/mbd/dynamics.hpp"
#include "fish/post/summary.hpp"

namespace fish::post {

double swimmer_length(const cases::Case& c) {
  const mbd::Model model = mbd::build_model(c);
  mbd::Data data(model);
  const mbd::State state = mbd::initial_state(model);
  mbd::forward_kinematics(model, data, state, 0.0);
  const std::vector<geometry::BodyGeometry> shapes = geometry::case_geometry(c);
  const mbd::Vec3 axis = data.pose[model.body_index(c.reference.body)].rotation.col(0);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    const mbd::Placement& pose = data.pose[model.body_index(c.bodies[b].name)];
    for (const auto& v : shapes[b].mesh.vertices) {
      const double s = axis.dot(pose.rotation * v + pose.translation);
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
  }
  if (!(hi > lo))
    throw cases::InputError(c.document.value_mark("/post"), "post.length",
                            "the bodies have no shapes to measure the swimmer's length: set post.length "
                            "(or give fishpost --length)");
  return hi - lo;
}

}  // namespace fish::post
