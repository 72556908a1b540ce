#include "fish/mbd/case_model.hpp"

#include "fish/geometry/case_shapes.hpp"
#include "fish/kinematics/midline.hpp"

namespace fish::mbd {

MotionLaw motion_law(const cases::TimeFunction& f) {
  return [f](double t) { return Motion{f.value(t), f.rate(t), f.acceleration(t)}; };
}

MotionLaw midline_law(const cases::MidlineDrive& d) {
  kinematics::CarlingMidline m;
  m.length = d.length, m.period = d.period, m.amplitude = d.amplitude, m.offset = d.offset, m.wavelength = d.wavelength;
  const kinematics::Ramp ramp{d.ramp};
  const int segments = d.segments, hinge = d.hinge;
  const kinematics::ChainFit fit = d.fit == cases::MidlineFit::arc_length ? kinematics::ChainFit::arc_length : kinematics::ChainFit::slope;
  return [m, ramp, segments, hinge, fit](double t) {
    const kinematics::HingeMotion h = kinematics::hinge_angles(m, segments, ramp, t, fit);
    return Motion{h.angle[hinge - 1], h.rate[hinge - 1], h.acceleration[hinge - 1]};
  };
}

namespace {
Vec3 vec(const cases::Vec3& v) { return {v[0], v[1], v[2]}; }
}  // namespace

ModelSpec model_spec(const cases::Case& c) {
  ModelSpec spec;
  spec.dimension = c.dimension;
  spec.fluid_density = c.fluid.density;
  if (c.gravity.enabled) spec.gravity = vec(c.gravity.acceleration);
  for (const cases::Body& b : c.bodies) {
    // Mass properties as given, or from the shape (rest shape for deforming bodies).
    const geometry::BodyGeometry g = geometry::body_geometry(c, b);
    BodySpec body;
    body.name = b.name;
    body.mass = g.mass.mass;
    body.center_of_mass = g.mass.center_of_mass;
    body.inertia = g.mass.inertia;
    body.volume = c.gravity.buoyancy ? g.volume : 0;
    body.center_of_buoyancy = g.center_of_buoyancy;
    body.deforming = b.deformation.has_value();
    for (const cases::Joint& j : c.joints) {
      if (j.child != b.name) continue;
      body.parent = j.parent;
      Joint& joint = body.joint;
      joint.name = j.name;
      joint.kind = j.type == cases::JointType::fixed ? JointKind::fixed : JointKind::revolute;
      joint.drive = j.drive == cases::JointDrive::passive ? Drive::passive : Drive::actuated;
      set_axis_placement(joint, vec(j.origin), vec(j.axis), vec(j.child_origin), j.zero_angle);
      if (joint.kind == JointKind::revolute && joint.drive == Drive::actuated)
        joint.motion = j.midline ? midline_law(*j.midline) : motion_law(j.angle);
      if (joint.drive == Drive::passive) {
        joint.stiffness = j.stiffness;
        joint.damping = j.damping;
        const cases::TimeFunction torque = j.torque;
        joint.torque = [torque](double t) { return torque.value(t); };
        joint.initial_angle = j.initial_angle;
        joint.initial_rate = j.initial_rate;
      }
    }
    spec.bodies.push_back(std::move(body));
  }
  Reference& r = spec.reference;
  for (int k = 0; k < 6; ++k) {
    const cases::ReferenceDof& d = c.reference.dofs[k];
    r.dofs[k].mode = d.mode == cases::DofMode::free     ? DofMode::free
                     : d.mode == cases::DofMode::locked ? DofMode::locked
                                                        : DofMode::prescribed;
    if (r.dofs[k].mode == DofMode::prescribed) r.dofs[k].motion = motion_law(d.motion);
    r.dofs[k].held_until = d.held_until;
  }
  r.position = vec(c.reference.position);
  r.orientation = vec(c.reference.orientation);
  r.velocity = vec(c.reference.velocity);
  r.angular_velocity = vec(c.reference.angular_velocity);
  return spec;
}

Model build_model(const cases::Case& c) { return build_model(model_spec(c)); }

}  // namespace fish::mbd
