#include "fish/fsi/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <stdexcept>

#include <ctime>
#include <set>
#include <tuple>

#include "fish/case/run_files.hpp"
#include "fish/fsi/checkpoint.hpp"
#include "fish/fsi/coupling.hpp"
#include "fish/fsi/files.hpp"
#include "fish/fsi/jitter.hpp"
#include "fish/fsi/model.hpp"
#include "fish/fsi/series.hpp"
#include "fish/fsi/tree_added_mass.hpp"
#include "fish/mbd/case_model.hpp"
#include "fish/mbd/dynamics.hpp"
#include "fish/mbd/integrator.hpp"
#include "motion.hpp"

namespace fish::fsi {

namespace fs = std::filesystem;

namespace {

// Makes the folder a new run's, held by lock (taken before anything in it is looked at or removed).
void prepare_folder(const fs::path& dir, bool force, std::optional<FolderLock>& lock) {
  if (fs::exists(dir) && !fs::is_directory(dir)) throw FolderError("'" + dir.string() + "' exists and is not a folder");
  fs::create_directories(dir);
  lock.emplace(dir);
  // fishmesh writes mesh/ first (the pipeline shares the folder); anything else is an earlier run.
  if (!force)
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().filename() != run_files::mesh && entry.path().filename() != run_files::lock)
        throw FolderError("the run folder '" + dir.string() + "' already holds " + entry.path().filename().string() +
                          " (use --force to write into it)");
  // With force, an earlier run's outputs go first: its frame files would otherwise count as this
  // run's first frame (the new files of a frame are those the folder did not hold) and its
  // checkpoints would be what --resume takes up. Everything else (mesh/, post/) stays.
  for (const char* name : run_files::run_outputs) fs::remove_all(dir / name);
  std::vector<fs::path> torn;  // an atomic write's leftovers (*.tmp)
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".tmp") torn.push_back(entry.path());
  for (const fs::path& p : torn) fs::remove(p);
}

// Added-mass stabilisation: M_a (the backend's estimate, body frame) sits in the multibody
// inertia, so that each body's own equation is M a = F - M_a a + H, and H, held over a step, is
// the impulse M_a a took from the body over the step before (the RK4 stages' sum, in the earth
// frame: force, and moment about the earth origin), over that step. Where the backend's
// added-mass force is -M_a times that same acceleration (the lagged force explicit coupling
// sees), H meets it and the step is stable; and what M_a a takes over one step H gives back over
// the next, so the stabilisation adds no momentum (held in the body frame as M_a (eta(t) - eta(t -
// dt)) / dt, as until 2026-12-25, it turned with the body and missed by a first-order error in
// dt: 11 % of the three-link swimmer's initial momentum over two periods at T/500, 5.5 % at
// T/1000, in the periodic box of coupled_step's comment).
// Implicit coupling sets H from each sub-iteration's step, so the converged step is the
// backend's alone (M a = F). With coupling.added_mass: tree the reference body's M_a also holds
// the whole tree's excess over the bodies' estimates (tree_added_mass.hpp), fixed at the initial
// pose: any M_a leaves the answer where H meets M_a a (and an implicit step's converged one), so
// it need not follow the shape.
struct AddedMass {
  bool on = false;
  std::vector<mbd::Mat6> matrix;
  std::vector<mbd::Vec6> held;  // H per body: earth-frame force, moment about the earth origin
};

void set_loads(const mbd::Model& model, mbd::Data& data, const std::vector<fish_wrench>& loads,
               const AddedMass& added) {
  for (int k = 0; k < model.size(); ++k) {
    mbd::Vec3 force(loads[k].force), moment(loads[k].moment);
    if (added.on) {
      const mbd::Vec6& h = added.held[static_cast<std::size_t>(k)];
      force += mbd::linear(h);
      moment += mbd::moment_about(mbd::angular(h), mbd::linear(h), mbd::Vec3::Zero(), data.pose[k].translation);
    }
    data.external[k] = mbd::earth_to_body_wrench(data, k, force, moment);
  }
}

// The step that lands a run on time.end (t_end - t = r, h the step the backend allows): r over
// the whole number of steps of h it needs, rounded up, as OpenFOAM's adjustable time step lands
// on its write times. Each step is then at most h and at least h (m - 1) / m with m steps left,
// and the steps stay equal once on that schedule, so the step changes by a fraction 1/m at most
// (a sudden change of the step is felt by the immersed-boundary backend: measured, a last step
// 11 % short raised the DFG 2D-2 cylinder's drag 2 % at that row). A remainder within 1e-8 steps
// of a whole number is round-off in t (t = t0 + n dt, its error about 1e-16 n steps) and keeps
// h, so a time.end that is a whole number of steps takes them all of h. `lands`: this step ends
// on time.end.
struct Landing {
  double h;
  bool lands;
};
Landing landing_step(double h, double r) {
  constexpr double tol = 1e-8;
  const double k = r / h;
  if (k <= tol) return {h, false};
  const double whole = std::round(k);
  if (whole >= 1 && std::abs(k - whole) <= tol) return {h, whole == 1};
  const double m = std::ceil(k);
  return {r / m, m == 1};
}

std::string where(long step, double t) { return "step " + std::to_string(step) + ", t = " + format_number(t) + " s"; }

// What of a multibody state is not finite ("" if all is).
std::string not_finite(const mbd::State& s) {
  if (!s.position.allFinite() || !s.orientation.coeffs().allFinite() || !s.twist.allFinite()) return "the reference body's state";
  if (!s.angle.allFinite() || !s.rate.allFinite()) return "a joint angle or rate";
  return "";
}

std::string not_finite_failure(const std::string& what, long step, double t) {
  return where(step, t) + ": " + what + " is not finite; the run stops here (series.csv holds the steps before)";
}

// A multibody step (a trial of the coupling) whose state is not finite: thrown before the backend
// is handed it (it would read a body at nan as one off its grid), and told with the step's place
// by the time loop.
struct TrialNotFinite {
  std::string what;
};

// Which body's load is not finite ("" if none is).
std::string not_finite(const mbd::Model& model, const std::vector<fish_wrench>& loads) {
  for (int k = 0; k < model.size(); ++k)
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(loads[k].force[i]) || !std::isfinite(loads[k].moment[i])) return "the load on body " + model.bodies[k].name;
  return "";
}

void check_finite(const mbd::Model& model, const mbd::State& s, const std::vector<fish_wrench>& loads, long step, double t) {
  for (const std::string& what : {not_finite(s), not_finite(model, loads)})
    if (!what.empty()) throw RunFailure(not_finite_failure(what, step, t));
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

// Each body's power as the backend reports it (its power entry), in the model's order.
BodyPower power_in_model_order(backend::Instance& backend, const BackendOrder& order) {
  const auto theirs = backend.power();
  BodyPower ours(theirs.size());
  for (std::size_t k = 0; k < ours.size(); ++k) ours[k] = theirs[static_cast<std::size_t>(order.of_model[k])];
  return ours;
}

// The initial motion handed to the backend (contract: solve with dt = 0, then accept) and its
// loads at t = 0; data holds the kinematics at t = 0 after it. A backend refusing the bodies where
// they start (off its grid, across an outlet) is the case's error, marked at reference.initial.
std::vector<fish_wrench> start_loads(const cases::Case& c, const mbd::Model& model, mbd::Data& data, const mbd::State& state,
                                     std::vector<Surface>& surfaces, backend::Instance& backend, const BackendOrder& order) {
  mbd::forward_kinematics(model, data, state, 0.0);
  std::vector<fish_body_motion> motion = body_motion(model, data);
  deform(surfaces, data, 0.0, motion);
  try {
    return solve_in_model_order(backend, order, 0.0, 0.0, motion);
  } catch (const backend::BackendError& e) {
    throw cases::InputError(c.document.value_mark("/reference/initial"), "reference.initial",
                            std::string("the bodies where they start: ") + e.what());
  }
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

// The loads held over a step as the multibody side gets them: body-frame wrenches (in the frames
// of the state at t, moments about the bodies' origins there), flattened.
Eigen::VectorXd held(const mbd::Data& data) {
  Eigen::VectorXd y(6 * static_cast<Eigen::Index>(data.external.size()));
  for (std::size_t k = 0; k < data.external.size(); ++k) y.segment<6>(6 * static_cast<Eigen::Index>(k)) = data.external[k];
  return y;
}

// One coupled step from (state, loads) at t to t + dt; state and loads are replaced by the new
// ones, the backend's trial is the accepted one's, added.held the impulse of the accepted step's
// M_a a over dt. Implicit coupling iterates on the held loads y (the backend's, plus H with
// added-mass stabilisation, from the iterate's step): y -> MBD step -> backend -> y', accelerated
// by IQN-ILS or Aitken, until the free accelerations settle. At the fixed point H meets M_a a on
// the multibody side, so the converged step is that of the backend's loads alone (M a = F).
// A backend's load is its mean over the step in the earth frame (the momentum it exchanged, over
// dt), so each RK4 stage takes y as that earth-frame force, and its moment about the earth point
// where it was measured, in the stage's own body frames and about the stage's origins (H is an
// earth-frame one too). Held in the frames of t instead,
// as until 2026-12-25, a body turning at omega felt its load turned by omega dt / 2 on average:
// a first-order error in dt in the momentum the swimmer and the fluid exchange (the three-link
// swimmer in a periodic box gained 9 % of its initial momentum over two periods at T/500).
// Explicit coupling holds the last step's answer, measured over measured_dt (0 for the loads at
// t = 0: held as they are), over this step of dt: it delivers that step's impulse, y scaled by
// measured_dt / dt, H with it (an impulse over the last step too). Held as a force where the step
// changed, the swimmer got F (dt - measured_dt) more than the fluid gave: with the CFL limit
// lengthening the step 8 % over the three-link swimmer's impulsive start, 30 % of its initial
// momentum (the periodic box above). An implicit iterate is this step's own answer: scale 1.
// `implicit`: this step is sub-iterated (coupling.scheme implicit, or one of explicit coupling's
// first coupling.implicit_start steps). An impulsive start (joints turning at t = 0, the fluid's
// reaction all in the first step or two) is what explicit coupling takes worst: the held loads
// are the start's, the stabilisation's estimate is not the articulated swimmer's added mass, and
// the difference rings on for tens of steps (the three-link swimmer's reference body: lateral
// speed 0.26 a per unit time at t = 0.11 against the implicit answer's 0.146, 0.08 at t = 0.22
// against 0.154; with 3 steps sub-iterated 4 % off at t = 0.17, with 10 within 0.7 % throughout,
// measured 2026-12-25); explicit steps after a converged start follow the implicit answer.
StepResult coupled_step(const cases::Case& c, const mbd::Model& model, mbd::Data& data, backend::Instance& backend,
                        const BackendOrder& order, std::vector<Surface>& surfaces, LoadAccelerator& accelerator,
                        AddedMass& added, mbd::State& state, std::vector<fish_wrench>& loads, double measured_dt, double t,
                        double dt, bool implicit) {
  const double next = t + dt;
  const auto n = static_cast<std::size_t>(model.size());
  // The bodies' frames at t, and their origins at t + dt in the last trial (where that trial's
  // answer has its moments).
  std::vector<mbd::Placement> start(n);
  std::vector<mbd::Vec3> end_origin(n);
  mbd::forward_kinematics(model, data, state, t);
  for (std::size_t k = 0; k < n; ++k) start[k] = data.pose[k];
  // The impulse M_a a takes from each body over a trial's step (earth frame, as H).
  std::vector<mbd::Vec6> absorbed(n);
  const mbd::StageObserver absorb = [&](const mbd::Model&, const mbd::Data& d, double weight) {
    for (std::size_t k = 0; k < n; ++k)
      absorbed[k] += weight * mbd::force_to_parent(d.pose[k], added.matrix[k] * d.acceleration[k]);  // to the earth frame
  };
  // MBD step with the held loads y (times scale), then the backend at the new state.
  auto trial = [&](const Eigen::VectorXd& y, double scale, mbd::State& out) {
    out = state;
    const mbd::LoadFunction stage = [&](const mbd::Model&, mbd::Data& d, const mbd::State&, double) {
      for (std::size_t k = 0; k < n; ++k) {
        const mbd::Vec6 w = y.segment<6>(6 * static_cast<Eigen::Index>(k));
        const mbd::Vec3 force = start[k].rotation * mbd::linear(w);
        const mbd::Vec3 moment = mbd::moment_about(start[k].rotation * mbd::angular(w), force, start[k].translation, d.pose[k].translation);
        d.external[k] = scale * mbd::earth_to_body_wrench(d, static_cast<int>(k), force, moment);
      }
    };
    absorbed.assign(n, mbd::Vec6::Zero());
    mbd::rk4_step(model, data, out, t, dt, stage, added.on ? absorb : mbd::StageObserver{});
    if (std::string what = not_finite(out); !what.empty()) throw TrialNotFinite{std::move(what)};
    if (added.on)  // H of this trial's step, for the next (or the next iterate's)
      for (std::size_t k = 0; k < n; ++k) added.held[k] = absorbed[k] / dt;
    mbd::forward_kinematics(model, data, out, next);
    for (std::size_t k = 0; k < n; ++k) end_origin[k] = data.pose[k].translation;
    std::vector<fish_body_motion> motion = body_motion(model, data);
    deform(surfaces, data, next, motion);
    std::vector<fish_wrench> answer = solve_in_model_order(backend, order, t, dt, motion);
    // Told as the load's, before an implicit iterate would carry it into the next trial's state.
    if (std::string what = not_finite(model, answer); !what.empty()) throw TrialNotFinite{std::move(what)};
    return answer;
  };
  // The held loads of the backend's answer, in the body frames at t, its moments moved to the
  // origins at t (from those at t + dt of the last trial, for a trial's answer, after which data
  // is at t again; the loads the step starts from were measured at t, where data is).
  auto hold = [&](std::vector<fish_wrench> answer, bool of_trial) {
    if (of_trial) {
      for (std::size_t k = 0; k < n; ++k) {
        const mbd::Vec3 force(answer[k].force), moment(answer[k].moment);
        const mbd::Vec3 moved = mbd::moment_about(moment, force, end_origin[k], start[k].translation);
        for (int i = 0; i < 3; ++i) answer[k].moment[i] = moved[i];
      }
      mbd::forward_kinematics(model, data, state, t);
    }
    set_loads(model, data, answer, added);
    return held(data);
  };
  StepResult result;
  mbd::State candidate;
  Eigen::VectorXd y = hold(loads, false);
  if (!implicit) {
    loads = trial(y, measured_dt > 0 ? measured_dt / dt : 1.0, candidate);
    state = candidate;
    return result;
  }
  accelerator.start_step();
  Eigen::VectorXd previous;
  for (int k = 1;; ++k) {
    const std::vector<fish_wrench> answer = trial(y, 1.0, candidate);  // data is at (candidate, next)
    // Convergence on the free accelerations of the new state with the backend's answer.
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
    y = accelerator.next(y, hold(answer, true));
  }
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

// The files of a folder (names), empty when it does not exist.
std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// Resuming: series.csv cut back to the checkpoint's length, and the frame files written after it
// (or torn by a kill) removed, so that the resumed run writes them again exactly. header: the
// column names this fishkit writes, which the series' first line must be for the rows appended
// to fit (a folder from a fishkit whose series had other columns, as before ref.power.* came on
// 2026-12-24, cannot go on).
void rewind_folder(const fs::path& dir, const Checkpoint& cp, const std::string& header) {
  const fs::path series = dir / run_files::series;
  if (!fs::exists(series) || fs::file_size(series) < cp.series_bytes)
    throw FolderError("'" + series.string() + "' is shorter than at the checkpoint of step " + std::to_string(cp.step) +
                      ": the run folder was changed, it cannot be resumed");
  {
    std::ifstream in(series, std::ios::binary);
    std::string first;
    std::getline(in, first);
    if (first != header)
      throw FolderError("the columns of '" + series.string() +
                        "' are not the ones this fishkit writes (a run folder from another version of fishkit): it "
                        "cannot be resumed; run the case again");
  }
  fs::resize_file(series, cp.series_bytes);
  for (const auto& [sub, listing, frames] :
       {std::tuple{run_files::surfaces, run_files::surfaces_pvd, &cp.surfaces}, std::tuple{run_files::fields, run_files::fields_pvd, &cp.fields}}) {
    std::set<std::string> keep;
    for (const Frame& f : *frames)
      for (const auto& file : f.files) keep.insert(fs::path(file).filename().string());
    for (const auto& name : files_in(dir / sub))
      if (!keep.count(name)) fs::remove(dir / sub / name);
    const fs::path pvd = dir / listing;
    if (!frames->empty()) write_file_atomically(pvd, pvd_text(*frames));
    else fs::remove(pvd);
  }
  for (const auto& name : files_in(dir))
    if (fs::path(name).extension() == ".tmp") fs::remove(dir / name);
}

}  // namespace

RunSummary run(const cases::Case& c, const backend::Plugin& plugin, const backend::ModelDescription& description,
               const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path& dir = options.output;
  std::optional<StoredCheckpoint> stored;
  // The backend first: a case it refuses (its section, the model) leaves the folder as it was,
  // an earlier run's outputs too under --force.
  const mbd::Model model = mbd::build_model(c);
  std::optional<backend::Instance> made;
  create_backend(made, c, plugin, description);
  backend::Instance& backend = *made;
  std::optional<FolderLock> lock;  // this run's hold on the folder, to its end
  if (options.resume) {
    if (!fs::is_directory(dir)) throw FolderError("'" + dir.string() + "' is not a run folder");
    lock.emplace(dir);
    stored = latest_checkpoint(dir);
    if (!stored) throw FolderError("the run folder '" + dir.string() + "' holds no checkpoint to resume from");
  } else {
    prepare_folder(dir, options.force, lock);
  }
  // Every warning is printed (options.warning) and kept in meta.json's "warnings", each line once
  // (a resumed run's backend warns again of what it warned of at create); those before meta.json
  // is read or begun wait in early_warnings.
  nlohmann::json meta = options.meta;
  auto write_meta = [&] { write_file_atomically(dir / run_files::meta, meta.dump(2) + "\n"); };
  bool meta_begun = false;
  std::vector<std::string> early_warnings;
  auto keep = [&](const std::string& line) {
    nlohmann::json& kept = meta["warnings"];
    if (std::find(kept.begin(), kept.end(), line) == kept.end()) kept.push_back(line);
  };
  auto warn = [&](const std::string& line) {
    if (options.warning) options.warning(line);
    if (!meta_begun) return early_warnings.push_back(line);
    keep(line);
    write_meta();
  };
  for (const cases::Diagnostic& n : c.notices) warn(n.format());
  for (const std::string& w : backend.warnings()) warn(w);
  // What the backend chose and runs with: meta.json's backend.settings, or a resumption's.
  const nlohmann::json settings = backend.settings();
  const std::string resolved = cases::resolved_yaml(c);
  const std::string build = options.meta.value("fishkit", std::string()) + " " + options.meta.value("git", std::string());
  // meta.json's description of the run (a new run's, or a resumed one's whose meta.json is lost).
  const auto describe = [&] {
    meta["case"] = c.name;
    meta["backend"] = {{"name", c.backend}, {"version", plugin.api().version}};
    if (!settings.empty()) meta["backend"]["settings"] = settings;
    meta["dt"] = c.time.dt;
  };

  mbd::Data data(model);
  std::vector<Surface> surfaces = deforming_surfaces(c, model);
  const BackendOrder order = backend_order(model, description);
  AddedMass added;
  // auto: explicit coupling of a backend with an estimate (implicit coupling converges by itself).
  const std::string& stabilise = c.coupling.added_mass;
  if (stabilise == "backend" || stabilise == "tree" ||
      (stabilise == "auto" && c.coupling.scheme != "implicit" && backend.has_added_mass())) {
    if (!backend.has_added_mass())
      throw cases::InputError(c.document.value_mark("/coupling/added_mass"), "coupling.added_mass",
                              "backend '" + c.backend + "' gives no added-mass estimate (use none)");
    added.on = true;
    added.held.assign(model.bodies.size(), mbd::Vec6::Zero());
    for (int k = 0; k < model.size(); ++k) {
      double m[36];
      backend.added_mass(order.of_model[static_cast<std::size_t>(k)], m);
      added.matrix.push_back(Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(m));
    }
    if (stabilise == "tree") {  // the whole tree's excess on the reference body, at the initial pose
      mbd::Data initial(model);
      mbd::forward_kinematics(model, initial, mbd::initial_state(model), 0.0);
      added.matrix[0] += tree_added_mass_excess(model, initial, added.matrix, c.dimension, c.fluid.density);
    }
    for (int k = 0; k < model.size(); ++k) data.added_mass[k] = added.matrix[static_cast<std::size_t>(k)];
  }

  // The loop's whole state is a checkpoint: cp.
  Checkpoint cp;
  std::ofstream series_file;
  // series.csv's first line, as this fishkit writes it (a resumed run's folder must have it).
  const auto series_header = [&] {
    std::string header;
    for (const Column& column : series_columns(model, c.dimension, backend.has_power()))
      header += (header.empty() ? "" : ",") + column.name;
    return header;
  };
  // Where this invocation stops: time.end, or --until's time before it, or after --steps steps.
  const auto end_from_options = [&] {
    cp.end = options.until ? std::min(c.time.end, *options.until) : c.time.end;
    if (options.until && *options.until > c.time.end && std::isfinite(*options.until))
      warn("--until " + format_number(*options.until) + " s is past time.end (" + format_number(c.time.end) +
           " s): the run stops at time.end (--until end says so; a case runs to its time.end at most, and a longer run is a new one, e.g. with -s time.end=...)");
    cp.max_steps = options.steps;
  };
  if (stored) {
    cp = std::move(stored->checkpoint);
    std::ifstream case_in(dir / run_files::resolved_case, std::ios::binary);
    const std::string case_text((std::istreambuf_iterator<char>(case_in)), std::istreambuf_iterator<char>());
    if (cp.case_hash != text_hash(case_text))
      throw FolderError("the case in '" + dir.string() + "' is not the one the checkpoint of step " + std::to_string(cp.step) +
                        " was written for (case.resolved.yaml changed)");
    if (cp.state.angle.size() != model.size() || cp.state.rate.size() != model.size() || cp.loads.size() != model.bodies.size() ||
        (added.on && cp.added_held.size() != model.bodies.size()))
      throw FolderError("the checkpoint of step " + std::to_string(cp.step) + " does not fit the case's model");
    if (cp.build != build)
      warn("the checkpoint was written by fishkit " + cp.build + ", this is " + build +
           ": the resumed run is not guaranteed to match an uninterrupted one bit for bit");
    backend.load(stored->backend_file);
    if (added.on) added.held = cp.added_held;
    rewind_folder(dir, cp, series_header());
    std::ifstream in(dir / run_files::meta);
    meta = nlohmann::json::parse(in, nullptr, false);
    if (meta.is_discarded() || !meta.is_object()) {
      warn(std::string("meta.json ") + (in.is_open() ? "is not a JSON object" : "is missing") +
           ": a new one is written, without the record of the invocations before this one");
      meta = options.meta;
      describe();
    }
    nlohmann::json resumption = {{"command_line", options.meta.value("command_line", std::string())}, {"from_step", cp.step}, {"at", utc_now()}};
    if (!settings.empty()) resumption["settings"] = settings;  // this invocation's
    meta["resumed"].push_back(std::move(resumption));
    meta["status"] = "running";
    // The end the run was given goes on, unless this invocation gives one: --until or --steps
    // then replaces both (a run paused with --steps 30 and resumed with --until 2 stops at t = 2,
    // not at step 30).
    if (options.until || options.steps) end_from_options();
    series_file.open(dir / run_files::series, std::ios::binary | std::ios::app);
  } else {
    write_file_atomically(dir / run_files::resolved_case, resolved);
    describe();
    meta["started"] = utc_now();
    meta["status"] = "running";
    cp.state = mbd::initial_state(model);
    cp.stretch_dt = c.time.dt;
    end_from_options();
    cp.case_hash = text_hash(resolved);
    cp.build = build;
    series_file.open(dir / run_files::series, std::ios::binary | std::ios::trunc);
  }
  // Wall time: the sum over the invocations that ended by themselves (a kill -9 records none).
  const double previous_wall = stored ? meta.value("wall_seconds", 0.0) : 0.0;
  if (!meta.contains("warnings") || !meta["warnings"].is_array()) meta["warnings"] = nlohmann::json::array();
  for (const std::string& w : early_warnings) keep(w);
  meta_begun = true;
  write_meta();
  if (!series_file) throw cases::write_error(dir / run_files::series);
  SeriesWriter series(series_file, model, c.dimension, !stored, backend.has_power());
  int last_iterations = 0;   // of the step just taken, for its series row
  double last_residual = 0;

  // The .pvd collections list the frames: rewritten at most once a second while running (a
  // rewrite per frame costs O(frames) each, O(frames^2) in all), and always at checkpoints, at
  // the end and on a failure; a resumed run rewrites them from its checkpoint.
  auto last_collections = std::chrono::steady_clock::now();
  std::size_t listed_surfaces = cp.surfaces.size(), listed_fields = cp.fields.size();
  auto collections = [&](bool now) {
    const auto clock = std::chrono::steady_clock::now();
    if (!now && clock - last_collections < std::chrono::seconds(1)) return;
    last_collections = clock;
    if (cp.surfaces.size() != listed_surfaces) write_file_atomically(dir / run_files::surfaces_pvd, pvd_text(cp.surfaces));
    if (cp.fields.size() != listed_fields) write_file_atomically(dir / run_files::fields_pvd, pvd_text(cp.fields));
    listed_surfaces = cp.surfaces.size(), listed_fields = cp.fields.size();
  };
  // Output at the step just taken (or at t = 0).
  auto surfaces_frame = [&] {
    fs::create_directories(dir / run_files::surfaces);
    char name[64];
    std::snprintf(name, sizeof name, "surfaces/surfaces_%06zu.vtp", cp.surfaces.size());
    mbd::forward_kinematics(model, data, cp.state, cp.time);
    write_file_atomically(dir / name, surfaces_vtp(model, data, description, order, surfaces, cp.time));
    cp.surfaces.push_back({cp.time, {name}});
    collections(false);
  };
  // The field files listed so far (the backend's new files of a frame are those not yet known).
  std::set<std::string> known_fields;
  for (const Frame& f : cp.fields) known_fields.insert(f.files.begin(), f.files.end());
  auto fields_frame = [&] {
    const fs::path fields = dir / run_files::fields;
    fs::create_directories(fields);
    backend.write_fields(fields, static_cast<int64_t>(cp.fields.size()));
    Frame frame{cp.time, {}};
    for (const auto& name : files_in(fields))
      if (known_fields.insert("fields/" + name).second) frame.files.push_back("fields/" + name);
    cp.fields.push_back(frame);
    collections(false);
  };
  auto outputs = [&](bool last) {
    set_loads(model, data, cp.loads, added);
    if (cp.step % c.output.series_every == 0 || last) {
      mbd::hybrid_dynamics(model, data, cp.state, cp.time);
      series.write(cp.time, model, data, cp.state, cp.loads, last_iterations, last_residual,
                   backend.has_power() ? power_in_model_order(backend, order) : BodyPower{});
    }
    // Frames every N steps, and at the run's last step (as the series' last row): the final state,
    // and the backend's per-body power files covering the run to its end (fishpost summary's
    // deforming-body power needs frames up to the end of the cycles it averages).
    if (c.output.surfaces_every > 0 && (cp.step % c.output.surfaces_every == 0 || last)) surfaces_frame();
    if (c.output.fields_every > 0 && (cp.step % c.output.fields_every == 0 || last)) fields_frame();
  };
  // A paused run that goes on: the row and frames its last invocation wrote off their schedule
  // at this step go (so that the folder ends as an uninterrupted run's: before 2026-12-24 a run
  // paused by --until kept an extra row and an extra frame at the pause). The checkpoint is
  // rewritten without them first and the folder then rewound to it, so that a kill at any point
  // leaves a checkpoint that describes the folder (and its next resumption rewinds the rest).
  auto reopen = [&] {
    const auto off = [&](long every) { return every > 0 && cp.step % every != 0; };
    if (off(c.output.series_every)) {  // the last row's start: read back from the end, a block at a time
      const fs::path file = dir / run_files::series;
      std::ifstream in(file, std::ios::binary);
      std::size_t row = std::string::npos;
      for (std::uintmax_t block = 4096, end = cp.series_bytes > 0 ? cp.series_bytes - 1 : 0; end > 0 && row == std::string::npos; block *= 2) {
        const std::uintmax_t from = end > block ? end - block : 0;
        std::string text(end - from, '\0');
        in.seekg(static_cast<std::streamoff>(from));
        if (!in.read(text.data(), static_cast<std::streamsize>(text.size()))) break;
        if (const std::size_t at = text.rfind('\n'); at != std::string::npos) row = from + at;
        end = from;
      }
      if (row == std::string::npos)
        throw FolderError("'" + file.string() + "' is shorter than at the checkpoint of step " + std::to_string(cp.step) +
                          ": the run folder was changed, it cannot be resumed");
      cp.series_bytes = row + 1;
    }
    for (auto [frames, every] : {std::pair{&cp.surfaces, c.output.surfaces_every}, std::pair{&cp.fields, c.output.fields_every}})
      if (off(every) && !frames->empty() && frames->back().time == cp.time) {
        for (const auto& f : frames->back().files) known_fields.erase(f);
        frames->pop_back();
      }
    cp.closing = false;
    write_checkpoint(dir, cp, [&](const fs::path& file) { backend.save(file); });
    series_file.close();
    rewind_folder(dir, cp, series_header());  // the row cut, the frames' files removed, the .pvd rewritten
    series_file.open(dir / run_files::series, std::ios::binary | std::ios::app);  // at the new end
    listed_surfaces = cp.surfaces.size(), listed_fields = cp.fields.size();
  };
  long checkpoint_step = stored ? cp.step : -1;
  auto checkpoint = [&] {
    series_file.flush();
    if (!series_file) throw cases::write_error(dir / run_files::series);
    cp.series_bytes = static_cast<std::uintmax_t>(series_file.tellp());
    if (added.on) cp.added_held = added.held;
    collections(true);
    write_checkpoint(dir, cp, [&](const fs::path& file) { backend.save(file); });
    checkpoint_step = cp.step;
  };
  auto kept = [&] {
    return checkpoint_step < 0 ? std::string("; no checkpoint was written")
                               : "; the last good checkpoint (step " + std::to_string(checkpoint_step) + ") stays in checkpoint/";
  };
  // A failure after fishrun's warning of a coupling instability names it: the failure (a load
  // not finite, a step below time.min_dt) is then most likely that instability's end.
  long unstable_since = -1;
  auto failed = [&] {
    return (unstable_since < 0 ? std::string()
                               : "; the coupling instability warned of at step " + std::to_string(unstable_since) + " came first") +
           kept();
  };
  auto fail = [&](const std::string& what) {
    collections(true);
    meta["status"] = "failed";
    meta["failure"] = what;
    meta["wall_seconds"] = previous_wall + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_meta();
    return RunFailure(what);
  };
  // The step the backend allows at its accepted state: dt, or less (down to time.min_dt), and
  // shortened to land on time.end (landing_step); lands_next: the step it gives ends there.
  bool lands_next = false;
  auto step_size = [&]() {
    double h = c.time.dt;
    if (backend.has_max_dt()) {
      const double limit = backend.max_dt();
      if (std::isnan(limit)) throw fail(where(cp.step, cp.time) + ": the backend reports max_dt = nan" + failed());
      if (limit < h) {  // 0 where its limit underflowed (a viscosity of 1e308 m^2/s, say)
        if (limit < c.time.min_dt)
          throw fail(where(cp.step, cp.time) + ": the backend needs dt <= " + format_number(limit) + " s, below time.min_dt = " +
                     format_number(c.time.min_dt) + " s" + failed());
        h = limit;
      }
    }
    Landing l = landing_step(h, c.time.end - cp.time);
    // Equal steps to the end: this one is the last one's up to round-off, and keeps its stretch.
    if (l.h != h && std::abs(l.h - cp.stretch_dt) <= 1e-9 * h) l.h = cp.stretch_dt;
    lands_next = l.lands;
    return l.h;
  };
  auto finished = [&](double h) { return (cp.max_steps && cp.step >= *cp.max_steps) || cp.end - cp.time <= 0.5 * h; };

  // What ends the run (from a catch block): a RunFailure as a failure with the checkpoint kept;
  // any other error too (a backend's, a write refused by a full disk), meta.json saying "failed"
  // and why as far as the folder still takes a write, instead of "running"; a refused write also
  // names the checkpoint to go on from once room is made.
  auto stopped_by = [&](const std::exception_ptr& error) {
    auto record = [&](const std::string& what) {  // fail's record, what the disk takes of it
      if (meta.value("status", "") == "failed") return;
      try {
        fail(what);
      } catch (const std::exception&) {
      }
    };
    try {
      std::rethrow_exception(error);
    } catch (const RunFailure& e) {
      if (meta.value("status", "") == "failed") throw;
      throw fail(std::string(e.what()) + failed());
    } catch (const Interrupted&) {
      throw;
    } catch (const cases::WriteError& e) {
      record(e.what() + kept());
      throw cases::WriteError(e.what() + kept());
    } catch (const std::exception& e) {
      record(e.what());
      throw;
    }
  };
  double next_dt = 0;
  try {
    if (!stored) {
      cp.loads = start_loads(c, model, data, cp.state, surfaces, backend, order);
      backend.accept();
      for (const std::string& w : backend.warnings()) warn("step 0: " + w);
      check_finite(model, cp.state, cp.loads, 0, 0.0);
    }
    next_dt = step_size();
    if (!stored) {
      cp.closing = finished(next_dt);
      outputs(cp.closing);
      checkpoint();
    } else if (cp.closing && !finished(next_dt)) {
      reopen();
    }
  } catch (...) {
    stopped_by(std::current_exception());
  }
  if (stored && finished(next_dt) && options.warning) {
    const bool at_end = c.time.end - cp.time <= 0.5 * next_dt;
    const std::string at = "t = " + format_number(cp.time) + " s, step " + std::to_string(cp.step);
    if (at_end)
      options.warning("nothing to run: the run already reached time.end (t = " + format_number(cp.time) + " s)");
    else if (options.until || options.steps)  // this invocation's end, at or before where the run is
      options.warning("nothing to run: the run is already at " + at + ", at or past the end given (" +
                      (options.until ? "--until " + format_number(*options.until) : "--steps " + std::to_string(*options.steps)) +
                      "); a run is not taken back: a later --until or more --steps goes on");
    else
      options.warning("nothing to run: the run already reached the end it was given (" + at + "); --until or --steps sets a new one (--until end: time.end)");
  }
  const long first_step = cp.step;
  // The share of the run done: by time, or by steps where --steps stops it sooner.
  auto done_fraction = [&] {
    double f = cp.time / cp.end;
    if (cp.max_steps && *cp.max_steps > 0) f = std::max(f, static_cast<double>(cp.step) / static_cast<double>(*cp.max_steps));
    return std::min(f, 1.0);
  };
  const double first_fraction = done_fraction();

  LoadAccelerator accelerator(LoadAccelerator::parse(c.coupling.method), c.coupling.relaxation);
  // Not in the checkpoint: a resumed run watches from its first step on (a warning only).
  JitterWatch jitter(model.bodies.size());
  auto last_report = start;
  bool warned_cap = false;
  std::deque<long> capped_steps;  // the steps implicit coupling stopped at coupling.max_iterations, the jitter watch's last
  try {
    while (!finished(next_dt)) {
      const double h = next_dt;
      if (h != cp.stretch_dt) cp.stretch_time = cp.time, cp.stretch_step = cp.step, cp.stretch_dt = h;
      const double t = cp.time;
      const double next =
          lands_next ? c.time.end : cp.stretch_time + static_cast<double>(cp.step + 1 - cp.stretch_step) * cp.stretch_dt;
      StepResult r;
      // Explicit coupling's first coupling.implicit_start steps are sub-iterated (coupled_step).
      const bool implicit = c.coupling.scheme == "implicit" || cp.step < c.coupling.implicit_start;
      try {
        r = coupled_step(c, model, data, backend, order, surfaces, accelerator, added, cp.state, cp.loads, cp.loads_dt, t, h, implicit);
        cp.loads_dt = h;
        backend.accept();
        for (const std::string& w : backend.warnings()) warn("step " + std::to_string(cp.step + 1) + ": " + w);
      } catch (const backend::BackendError& e) {
        if (e.code() != FISH_UNSTABLE) throw;
        throw fail(where(cp.step + 1, next) + ": the backend reports an instability: " + e.what() + failed());
      } catch (const TrialNotFinite& e) {
        throw fail(not_finite_failure(e.what, cp.step + 1, next) + failed());
      }
      cp.iterations += r.iterations;
      last_iterations = r.iterations, last_residual = r.residual;
      ++cp.step;
      cp.time = next;
      if (r.iterations >= c.coupling.max_iterations && implicit && r.residual > c.coupling.tolerance) {
        ++cp.capped;
        capped_steps.push_back(cp.step);
        while (capped_steps.front() <= cp.step - jitter.steps()) capped_steps.pop_front();
        if (!warned_cap)
          warn("step " + std::to_string(cp.step) + ": implicit coupling stopped at coupling.max_iterations = " +
               std::to_string(c.coupling.max_iterations) + " with the accelerations still changing by " + format_number(r.residual) +
               " (relative; tolerance " + format_number(c.coupling.tolerance) + "); the series marks every such step by its coupling.iterations");
        warned_cap = true;
      }
      // (The step's state and loads were checked in coupled_step's trial: TrialNotFinite above.)
      if (const auto j = jitter.add(cp.loads)) {
        unstable_since = cp.step;
        while (!capped_steps.empty() && capped_steps.front() <= cp.step - j->steps) capped_steps.pop_front();  // the growth's steps
        const bool converging = 2 * static_cast<long>(capped_steps.size()) < j->steps;  // most steps of the growth did
        char figures[160];
        std::snprintf(figures, sizeof figures, "%.2g times in %d steps, its changes from step to step %.2g times its size",
                      j->growth, j->steps, j->share);
        warn("step " + std::to_string(cp.step) + ": the load on body '" + model.bodies[j->body].name +
             "' swings over a few steps and grows (" + figures + "): an instability of the coupling, not of the flow; " +
             (c.coupling.scheme == "explicit"
                  ? "explicit coupling diverges where the fluid's added mass outweighs a body (a light body, or a thin fin "
                    "immersed several cells thick on a coarse grid), and coupling.scheme: implicit holds it where the backend "
                    "gives a step's whole reaction within the step (the ib backend: with projection: weighted, fishkit-ib(7))"
              : !converging
                  ? "implicit coupling that does not converge in its coupling.max_iterations, or a time.dt too long for the "
                    "backend"
                  : "most implicit steps converge, so the coupled scheme itself is unstable: a backend that gives part of a "
                    "body's reaction a step late leaves that part explicit (the ib backend's plain projection, the "
                    "pressure's impulse: projection: weighted holds it, fishkit-ib(7)), or time.dt is too long for the backend"));
      }
      next_dt = step_size();
      const bool last = finished(next_dt);
      outputs(last);
      cp.closing = last;
      const int signal = options.interrupt ? options.interrupt() : 0;
      if ((c.output.checkpoint_every > 0 && cp.step % c.output.checkpoint_every == 0) || last || signal) checkpoint();
      if (signal) {
        meta["status"] = "interrupted";
        meta["steps"] = cp.step;
        meta["end_time"] = cp.time;
        meta["wall_seconds"] = previous_wall + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        write_meta();
        throw Interrupted(signal, "interrupted at " + where(cp.step, cp.time) + "; checkpoint written: resume with fishrun --resume " +
                                      dir.string());
      }
      const auto now = std::chrono::steady_clock::now();
      if (options.progress && now - last_report > std::chrono::duration<double>(options.progress_interval)) {
        // percent, simulated time, steps per second, time left, forward speed of the reference body
        last_report = now;
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double rate = static_cast<double>(cp.step - first_step) / std::max(elapsed, 1e-9);
        const double fraction = done_fraction();
        const double left = fraction > first_fraction ? elapsed * (1 - fraction) / (fraction - first_fraction) : 0;
        char line[200];
        std::snprintf(line, sizeof line, "%5.1f %%  t = %.6g s  step %ld  %.0f steps/s  %.0f s left  U = %.4g m/s", 100.0 * fraction,
                      cp.time, cp.step, rate, left, mbd::earth_twist(data, 0)[0]);
        options.progress(line);
      }
    }
  } catch (...) {
    stopped_by(std::current_exception());
  }
  series_file.close();
  if (!series_file) throw cases::write_error(dir / run_files::series);

  RunSummary summary;
  summary.steps = cp.step;
  summary.time = cp.time;
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.mean_iterations = cp.step > 0 ? static_cast<double>(cp.iterations) / static_cast<double>(cp.step) : 0;
  summary.capped_steps = cp.capped;
  summary.resumed_from = stored ? std::optional<long>(first_step) : std::nullopt;
  meta["status"] = "finished";
  meta["steps"] = summary.steps;
  meta["end_time"] = summary.time;
  meta["ended"] = utc_now();
  meta["wall_seconds"] = previous_wall + summary.wall_seconds;
  meta["coupling"] = {{"scheme", c.coupling.scheme}, {"mean_iterations", summary.mean_iterations}, {"capped_steps", cp.capped}};
  if (c.coupling.scheme == "explicit") meta["coupling"]["implicit_start"] = c.coupling.implicit_start;
  write_meta();
  return summary;
}

std::vector<fish_wrench> initial_loads(const cases::Case& c, backend::Instance& backend, const backend::ModelDescription& model) {
  const mbd::Model built = mbd::build_model(c);
  mbd::Data data(built);
  std::vector<Surface> surfaces = deforming_surfaces(c, built);
  return start_loads(c, built, data, mbd::initial_state(built), surfaces, backend, backend_order(built, model));
}

}  // namespace fish::fsi
