#include "fish/fsi/run.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "fish/fsi/coupling.hpp"
#include "fish/fsi/series.hpp"
#include "fish/geometry/case_shapes.hpp"
#include "fish/kinematics/fin_ray.hpp"
#include "fish/mbd/case_model.hpp"
#include "fish/mbd/integrator.hpp"

namespace fish::fsi {

namespace fs = std::filesystem;

namespace {

void prepare_folder(const fs::path& dir, bool force) {
  if (fs::exists(dir) && !fs::is_directory(dir)) throw FolderError("'" + dir.string() + "' exists and is not a folder");
  // fishmesh writes mesh/ first (the pipeline shares the folder); anything else is an earlier run.
  if (fs::exists(dir) && !force)
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().filename() != "mesh")
        throw FolderError("the run folder '" + dir.string() + "' already holds " + entry.path().filename().string() +
                          " (use --force to write into it)");
  fs::create_directories(dir);
}

// Writes text to dir/name through a temporary file and a rename: never a torn file.
void write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path tmp = dir / (name + ".tmp");
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, dir / name);
}

// A deforming body's surface: rest vertices (body frame), each vertex's ray angle, the law.
struct Surface {
  int body = -1;
  kinematics::FinRayLaw law;
  double root[3] = {0, 0, 1};
  std::vector<double> rest, angles;
  std::vector<double> position, velocity;              // body frame, at the current time
  std::vector<double> earth_position, earth_velocity;  // what the backend gets
};

kinematics::RayLaw ray_law(const cases::RayLawSpec& s) {
  return s.cosine ? kinematics::RayLaw::cosine(s.offset, s.amplitude, s.omega) : kinematics::RayLaw::polynomial(s.coefficients);
}

std::vector<Surface> deforming_surfaces(const cases::Case& c, const mbd::Model& model) {
  std::vector<Surface> out;
  for (const cases::Body& b : c.bodies) {
    if (!b.deformation) continue;
    const geometry::BodyGeometry g = geometry::body_geometry(c, b);
    Surface s;
    s.body = model.body_index(b.name);
    s.law = {ray_law(b.deformation->amplitude), ray_law(b.deformation->phase), b.deformation->omega,
             b.deformation->degrees, b.deformation->symmetric};
    const auto& fin = b.shape["fin"];
    const mbd::Vec3 root = mbd::Vec3(fin["root_direction"][0], fin["root_direction"][1], fin["root_direction"][2]).normalized();
    for (int i = 0; i < 3; ++i) s.root[i] = root[i];
    for (const auto& p : g.mesh.vertices) s.rest.insert(s.rest.end(), {p.x(), p.y(), p.z()});
    s.angles = g.ray_angles;
    s.position.resize(s.rest.size()), s.velocity.resize(s.rest.size());
    s.earth_position.resize(s.rest.size()), s.earth_velocity.resize(s.rest.size());
    out.push_back(std::move(s));
  }
  return out;
}

// The deformed surfaces at t in the earth frame: x = R x_b + p, v = v_O + omega x (R x_b) + R v_b.
void deform(std::vector<Surface>& surfaces, const mbd::Data& data, double t, std::vector<fish_body_motion>& motion) {
  for (Surface& s : surfaces) {
    s.law.deform_about(s.root, s.angles, s.rest, t, s.position, s.velocity);
    const mbd::Placement& T = data.pose[s.body];
    const mbd::Vec6 v = mbd::earth_twist(data, s.body);
    for (std::size_t i = 0; i < s.rest.size(); i += 3) {
      const mbd::Vec3 r = T.rotation * mbd::Vec3(s.position[i], s.position[i + 1], s.position[i + 2]);
      const mbd::Vec3 x = r + T.translation;
      const mbd::Vec3 u = mbd::linear(v) + mbd::angular(v).cross(r) +
                          T.rotation * mbd::Vec3(s.velocity[i], s.velocity[i + 1], s.velocity[i + 2]);
      for (int a = 0; a < 3; ++a) s.earth_position[i + a] = x[a], s.earth_velocity[i + a] = u[a];
    }
    motion[s.body].vertex_positions = s.earth_position.data();
    motion[s.body].vertex_velocities = s.earth_velocity.data();
  }
}

// Every body's pose and twist (earth frame) for the backend.
std::vector<fish_body_motion> body_motion(const mbd::Model& model, const mbd::Data& data) {
  std::vector<fish_body_motion> motion(model.bodies.size());
  for (int k = 0; k < model.size(); ++k) {
    fish_body_motion& m = motion[k];
    const mbd::Placement& T = data.pose[k];
    const mbd::Quat q(T.rotation);
    for (int i = 0; i < 3; ++i) m.position[i] = T.translation[i];
    m.orientation[0] = q.w(), m.orientation[1] = q.x(), m.orientation[2] = q.y(), m.orientation[3] = q.z();
    const mbd::Vec6 v = mbd::earth_twist(data, k);
    for (int i = 0; i < 3; ++i) m.linear_velocity[i] = v[i], m.angular_velocity[i] = v[3 + i];
    m.vertex_positions = nullptr;  // deforming surfaces: with the meshes of fishmesh
    m.vertex_velocities = nullptr;
  }
  return motion;
}

// Added-mass stabilisation: M_a (the backend's estimate, body frame) sits in the multibody
// inertia, and M_a times the acceleration of the last step, a_last = (eta(t) - eta(t - dt)) / dt
// in the body frame, is added to the loads, so that (M + M_a) a = F + M_a a_last. Where the
// backend's added-mass force is -M_a times that same acceleration (the lagged force explicit
// coupling sees), the two cancel and the step is stable; where a = a_last nothing changes.
struct AddedMass {
  bool on = false;
  std::vector<mbd::Mat6> matrix;
  std::vector<mbd::Vec6> last;    // body-frame acceleration over the last step
  std::vector<mbd::Vec6> before;  // body twists at the start of the step
};

void set_loads(const mbd::Model& model, mbd::Data& data, const std::vector<fish_wrench>& loads,
               const AddedMass& added) {
  for (int k = 0; k < model.size(); ++k) {
    data.external[k] = mbd::earth_to_body_wrench(data, k, mbd::Vec3(loads[k].force), mbd::Vec3(loads[k].moment));
    if (added.on) data.external[k] += added.matrix[k] * added.last[k];
  }
}

void check_finite(const mbd::Model& model, const mbd::State& s, const std::vector<fish_wrench>& loads, long step, double t) {
  auto fail = [&](const std::string& what) {
    throw RunFailure("step " + std::to_string(step) + ", t = " + format_number(t) + ": " + what +
                     " is not finite; the run stops here (series.csv holds the steps before)");
  };
  if (!s.position.allFinite() || !s.orientation.coeffs().allFinite() || !s.twist.allFinite())
    fail("the reference body's state");
  if (!s.angle.allFinite() || !s.rate.allFinite()) fail("a joint angle or rate");
  for (int k = 0; k < model.size(); ++k)
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(loads[k].force[i]) || !std::isfinite(loads[k].moment[i]))
        fail("the load on body " + model.bodies[k].name);
}

// The backend's index of a body (the case order) from its name.
int description_index(const backend::ModelDescription& d, const std::string& name) {
  for (std::size_t i = 0; i < d.bodies.size(); ++i)
    if (d.bodies[i].name == name) return static_cast<int>(i);
  throw std::logic_error("body " + name + " is not in the backend's model");
}

// The backend numbers bodies in case order, the multibody model parents first: solve with the
// motion in model order, loads back in model order.
struct BackendOrder {
  std::vector<int> of_model;  // backend index of model body k
};

BackendOrder backend_order(const mbd::Model& model, const backend::ModelDescription& d) {
  BackendOrder o;
  for (const mbd::Body& b : model.bodies) o.of_model.push_back(description_index(d, b.name));
  return o;
}

std::vector<fish_wrench> solve_in_model_order(backend::Instance& backend, const BackendOrder& order, double t, double dt,
                                              const std::vector<fish_body_motion>& motion) {
  std::vector<fish_body_motion> theirs(motion.size());
  for (std::size_t k = 0; k < motion.size(); ++k) theirs[static_cast<std::size_t>(order.of_model[k])] = motion[k];
  std::vector<fish_wrench> answer, ours(motion.size());
  backend.solve(t, dt, theirs, answer);
  for (std::size_t k = 0; k < motion.size(); ++k) ours[k] = answer[static_cast<std::size_t>(order.of_model[k])];
  return ours;
}

Eigen::VectorXd flatten(const std::vector<fish_wrench>& loads) {
  Eigen::VectorXd x(6 * static_cast<Eigen::Index>(loads.size()));
  for (std::size_t k = 0; k < loads.size(); ++k)
    for (int i = 0; i < 3; ++i) x[6 * k + i] = loads[k].force[i], x[6 * k + 3 + i] = loads[k].moment[i];
  return x;
}

std::vector<fish_wrench> unflatten(const Eigen::VectorXd& x) {
  std::vector<fish_wrench> loads(static_cast<std::size_t>(x.size() / 6));
  for (std::size_t k = 0; k < loads.size(); ++k)
    for (int i = 0; i < 3; ++i) loads[k].force[i] = x[6 * k + i], loads[k].moment[i] = x[6 * k + 3 + i];
  return loads;
}

// The free accelerations after hybrid_dynamics: the reference body's and the passive joints'.
Eigen::VectorXd free_accelerations(const mbd::Model& model, const mbd::Data& data) {
  std::vector<double> a(data.acceleration[0].data(), data.acceleration[0].data() + 6);
  for (int k = 1; k < model.size(); ++k)
    if (model.bodies[k].joint.kind == mbd::JointKind::revolute && model.bodies[k].joint.drive == mbd::Drive::passive)
      a.push_back(data.angular_acceleration[k]);
  return Eigen::Map<Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
}

struct StepResult {
  int iterations = 1;
  double residual = 0;
};

// One coupled step from (state, loads) at t to t + dt; state and loads are replaced by the new
// ones, the backend's trial is the accepted one's.
StepResult coupled_step(const cases::Case& c, const mbd::Model& model, mbd::Data& data, backend::Instance& backend,
                        const BackendOrder& order, std::vector<Surface>& surfaces, LoadAccelerator& accelerator,
                        const AddedMass& added, mbd::State& state, std::vector<fish_wrench>& loads, double t,
                        double dt) {
  const double next = t + dt;
  // MBD step with the given loads held (in the body frames of the state at t), then the backend.
  auto trial = [&](const std::vector<fish_wrench>& used, mbd::State& out) {
    out = state;
    mbd::forward_kinematics(model, data, state, t);  // the poses the loads are turned with
    set_loads(model, data, used, added);
    mbd::rk4_step(model, data, out, t, dt);
    mbd::forward_kinematics(model, data, out, next);
    std::vector<fish_body_motion> motion = body_motion(model, data);
    deform(surfaces, data, next, motion);
    return solve_in_model_order(backend, order, t, dt, motion);
  };
  StepResult result;
  mbd::State candidate;
  if (c.coupling.scheme != "implicit") {
    loads = trial(loads, candidate);
    state = candidate;
    return result;
  }
  accelerator.start_step();
  Eigen::VectorXd x = flatten(loads), previous;
  for (int k = 1;; ++k) {
    const std::vector<fish_wrench> answer = trial(unflatten(x), candidate);
    // Convergence on the free accelerations of the new state with the backend's answer.
    mbd::forward_kinematics(model, data, candidate, next);
    set_loads(model, data, answer, added);
    mbd::hybrid_dynamics(model, data, candidate, next);
    const Eigen::VectorXd a = free_accelerations(model, data);
    result.iterations = k;
    if (k > 1) {
      const double change = (a - previous).norm(), scale = a.norm();
      result.residual = scale > 0 ? change / scale : change;
      if (change <= c.coupling.tolerance * scale || k >= c.coupling.max_iterations) {
        state = candidate;
        loads = answer;
        return result;
      }
    }
    previous = a;
    x = accelerator.next(x, flatten(answer));
  }
}

}  // namespace

RunSummary run(const cases::Case& c, const backend::Plugin& plugin, const backend::ModelDescription& description,
               const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  prepare_folder(options.output, options.force);
  const mbd::Model model = mbd::build_model(c);
  backend::Instance backend(plugin, c.backend_config, description);

  write_file(options.output, "case.resolved.yaml", cases::resolved_yaml(c));
  nlohmann::json meta = options.meta;
  meta["case"] = c.name;
  meta["backend"] = {{"name", c.backend}, {"version", plugin.api().version}};
  meta["dt"] = c.time.dt;
  meta["status"] = "running";
  write_file(options.output, "meta.json", meta.dump(2) + "\n");

  const double dt = c.time.dt;
  double end = c.time.end;
  if (options.until) end = std::min(end, *options.until);
  long total = static_cast<long>(std::llround(end / dt));
  if (options.steps) total = std::min(total, *options.steps);

  mbd::Data data(model);
  mbd::State state = mbd::initial_state(model);
  std::vector<Surface> surfaces = deforming_surfaces(c, model);
  const BackendOrder order = backend_order(model, description);
  AddedMass added;
  if (c.coupling.added_mass) {
    if (!backend.has_added_mass())
      throw cases::InputError(c.document.value_mark("/coupling/added_mass"), "coupling.added_mass",
                              "backend '" + c.backend + "' gives no added-mass estimate (use none)");
    added.on = true;
    added.last.assign(model.bodies.size(), mbd::Vec6::Zero());
    for (int k = 0; k < model.size(); ++k) {
      double m[36];
      backend.added_mass(order.of_model[static_cast<std::size_t>(k)], m);
      added.matrix.push_back(Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(m));
      data.added_mass[k] = added.matrix.back();
    }
  }
  std::vector<fish_wrench> loads(model.bodies.size(), fish_wrench{});
  // The initial motion (backend contract: solve with dt = 0, then accept) and the loads at t = 0.
  {
    mbd::forward_kinematics(model, data, state, 0.0);
    std::vector<fish_body_motion> motion = body_motion(model, data);
    deform(surfaces, data, 0.0, motion);
    loads = solve_in_model_order(backend, order, 0.0, 0.0, motion);
    backend.accept();
    check_finite(model, state, loads, 0, 0.0);
    set_loads(model, data, loads, added);
  }
  std::ofstream series_file(options.output / "series.csv", std::ios::binary);
  SeriesWriter series(series_file, model, c.dimension);
  mbd::hybrid_dynamics(model, data, state, 0.0);
  series.write(0.0, model, data, state, loads, 0, 0.0);

  LoadAccelerator accelerator(LoadAccelerator::parse(c.coupling.method), c.coupling.relaxation);
  long iterations = 0, capped = 0;
  auto last_report = start;
  long step = 0;
  double t = 0;
  for (; step < total; ++step) {
    t = step * dt;
    const double next = (step + 1) * dt;
    if (added.on) {
      mbd::forward_kinematics(model, data, state, t);
      added.before = data.twist;
    }
    const StepResult r = coupled_step(c, model, data, backend, order, surfaces, accelerator, added, state, loads, t, dt);
    backend.accept();
    if (added.on) {
      mbd::forward_kinematics(model, data, state, next);
      for (int k = 0; k < model.size(); ++k) added.last[k] = (data.twist[k] - added.before[k]) / dt;
    }
    iterations += r.iterations;
    if (r.iterations >= c.coupling.max_iterations && c.coupling.scheme == "implicit" && r.residual > c.coupling.tolerance) {
      if (capped++ == 0 && options.warning)
        options.warning("step " + std::to_string(step + 1) + ": implicit coupling stopped at coupling.max_iterations = " +
                        std::to_string(c.coupling.max_iterations) + " with the accelerations still changing by " +
                        format_number(r.residual) + " (relative; tolerance " + format_number(c.coupling.tolerance) +
                        "); the series marks every such step by its coupling.iterations");
    }
    check_finite(model, state, loads, step + 1, next);
    set_loads(model, data, loads, added);
    if ((step + 1) % c.output.series_every == 0 || step + 1 == total) {
      mbd::hybrid_dynamics(model, data, state, next);
      series.write(next, model, data, state, loads, r.iterations, r.residual);
    }
    const auto now = std::chrono::steady_clock::now();
    if (options.progress && now - last_report > std::chrono::seconds(5)) {
      // percent, simulated time, steps per second, time left, forward speed of the reference body
      last_report = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = (step + 1) / std::max(elapsed, 1e-9);
      char line[200];
      std::snprintf(line, sizeof line, "%5.1f %%  t = %.6g s  %.0f steps/s  %.0f s left  U = %.4g m/s",
                    100.0 * (step + 1) / total, next, rate, (total - step - 1) / rate,
                    mbd::earth_twist(data, 0)[0]);
      options.progress(line);
    }
  }
  series_file.close();
  if (!series_file) throw std::runtime_error("cannot write " + (options.output / "series.csv").string());

  RunSummary summary;
  summary.steps = step;
  summary.time = step * dt;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.mean_iterations = step > 0 ? static_cast<double>(iterations) / static_cast<double>(step) : 0;
  summary.capped_steps = capped;
  meta["status"] = "finished";
  meta["steps"] = summary.steps;
  meta["end_time"] = summary.time;
  meta["coupling"] = {{"scheme", c.coupling.scheme}, {"mean_iterations", summary.mean_iterations}, {"capped_steps", capped}};
  write_file(options.output, "meta.json", meta.dump(2) + "\n");
  return summary;
}

}  // namespace fish::fsi
