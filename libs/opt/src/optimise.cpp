#include "fish/opt/optimise.hpp"

#include <nlopt.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "fish/case/diagnostic.hpp"
#include "fish/fsi/files.hpp"
#include "fish/fsi/run.hpp"
#include "fish/opt/journal.hpp"
#include "fish/post/plot.hpp"

namespace fish::opt {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

nlopt_algorithm algorithm_of(const std::string& name) { return nlopt_algorithm_from_string(name.c_str()); }

// Algorithms that take inequality constraints themselves (the others get AUGLAG around them).
bool takes_constraints(nlopt_algorithm a) {
  return a == NLOPT_LN_COBYLA || a == NLOPT_GN_ISRES || a == NLOPT_GN_ORIG_DIRECT || a == NLOPT_GN_ORIG_DIRECT_L ||
         a == NLOPT_GN_AGS || a == NLOPT_AUGLAG || a == NLOPT_LN_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_LN_AUGLAG_EQ;
}
bool needs_local(nlopt_algorithm a) {
  return a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS;
}

std::string result_name(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "MAXTIME_REACHED";
    case NLOPT_FAILURE: return "FAILURE";
    case NLOPT_INVALID_ARGS: return "INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "FORCED_STOP";
    default: return "UNKNOWN";
  }
}

// Whether objective a is better than b (or than nothing yet) in the study's sense.
bool better(const Study& s, double a, const std::optional<double>& b) {
  return !b || (s.objective.maximise ? a > *b : a < *b);
}

// Exact key of a point: its bits.
std::string key_of(const std::vector<double>& x) {
  return std::string(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(double));
}

// What the starts share.
struct Shared {
  Shared(const Study& s, const Evaluator& e, Journal& j, const OptimiseOptions& o)
      : study(s), evaluator(e), journal(j), options(o) {}
  const Study& study;
  const Evaluator& evaluator;
  Journal& journal;
  const OptimiseOptions& options;
  std::mutex mutex;                                  // guards everything below
  std::map<std::string, Evaluation> done;            // by point: journaled and new
  std::vector<Evaluation> evaluations;
  long next_id = 0, new_evaluations = 0, journaled = 0;
  std::optional<double> best_objective;              // feasible, the study's sense
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::optional<Clock::time_point> deadline;
  bool out_of_time = false;
  std::atomic<int> interrupted{0};  // the signal that stops the study

  void interrupt(int signal) {
    int none = 0;
    interrupted.compare_exchange_strong(none, signal);
  }
};

// One start: its NLopt run and the bookkeeping of its callbacks.
struct Start {
  Start(Shared& s, int i, nlopt_opt o) : shared(s), index(i), opt(o) {}
  Shared& shared;
  int index = 0;
  nlopt_opt opt = nullptr;
  std::optional<double> worst;     // its worst objective (minimised sense) among successes
  std::optional<Evaluation> last;  // the last point's evaluation, for the constraints
  int calls = 0;

  // The evaluation at scaled point u: from the journal, or run now.
  const Evaluation& at(const double* u) {
    const Study& s = shared.study;
    std::vector<double> x(s.parameters.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = s.parameters[i].value(std::clamp(u[i], 0.0, 1.0));
    if (last && last->x == x) return *last;
    const std::string key = key_of(x);
    {
      std::lock_guard lock(shared.mutex);
      if (const auto it = shared.done.find(key); it != shared.done.end()) {
        ++shared.journaled;
        return *(last = it->second);
      }
    }
    if (shared.options.interrupt)
      if (const int signal = shared.options.interrupt()) {
        shared.interrupt(signal);
        throw nlopt_stop{};
      }
    if (shared.deadline && Clock::now() > *shared.deadline) {
      std::lock_guard lock(shared.mutex);
      shared.out_of_time = true;
      throw nlopt_stop{};
    }
    long id;
    {
      std::lock_guard lock(shared.mutex);
      id = shared.next_id++;
    }
    Evaluation e;
    try {
      e = shared.evaluator.evaluate(x, id, index);
    } catch (const fsi::Interrupted& stopped) {
      shared.interrupt(stopped.signal);
      throw nlopt_stop{};
    }
    shared.journal.append(to_json(e, s));
    std::lock_guard lock(shared.mutex);
    ++shared.new_evaluations;
    if (e.feasible && e.objective &&
        better(s, *e.objective, shared.best_objective))
      shared.best_objective = e.objective;
    if (shared.options.progress) {
      char line[256];
      if (e.status == "ok")
        std::snprintf(line, sizeof line, "evaluation %ld (start %d): %s = %.6g%s, best %.6g, %.2f s", id, index,
                      s.objective.metric.c_str(), *e.objective, e.feasible ? "" : " (infeasible)",
                      shared.best_objective.value_or(NAN), e.wall_seconds);
      else
        std::snprintf(line, sizeof line, "evaluation %ld (start %d) failed: %.150s", id, index, e.message.c_str());
      shared.options.progress(line);
    }
    shared.evaluations.push_back(e);
    shared.done[key] = e;
    return *(last = std::move(e));
  }

  struct nlopt_stop {};

  // NLopt minimises: the objective's sign follows the goal; failures get the penalty.
  double objective(const double* u) {
    ++calls;
    const Evaluation& e = at(u);
    if (!e.objective) return worst ? *worst + std::abs(*worst) + 1 : 1e6;
    const double f = shared.study.objective.maximise ? -*e.objective : *e.objective;
    if (!worst || f > *worst) worst = f;
    return f;
  }

  // Constraint k as g(u) <= 0; a failed point violates every constraint.
  double constraint(std::size_t k, const double* u) {
    const Evaluation& e = at(u);
    const Constraint& c = shared.study.constraints[k / 2];
    const bool upper = k % 2 == 1;
    const double bound = upper ? c.max.value_or(0) : c.min.value_or(0);
    if (e.constraints.size() <= k / 2) return 1 + std::abs(bound);
    const double v = e.constraints[k / 2];
    return upper ? v - bound : bound - v;
  }
};

// The C callbacks: every exception stops the run; evaluation failures never reach here.
struct ConstraintData {
  Start* start;
  std::size_t k;
};

template <class F>
double guarded(Start* s, F&& f) {
  if (s->shared.stop) {
    nlopt_force_stop(s->opt);
    return HUGE_VAL;
  }
  try {
    return f();
  } catch (const Start::nlopt_stop&) {
  } catch (...) {
    std::lock_guard lock(s->shared.mutex);
    if (!s->shared.error) s->shared.error = std::current_exception();
    s->shared.stop = true;
  }
  nlopt_force_stop(s->opt);
  return HUGE_VAL;
}

extern "C" double objective_callback(unsigned, const double* u, double*, void* data) {
  auto* s = static_cast<Start*>(data);
  return guarded(s, [&] { return s->objective(u); });
}

extern "C" double constraint_callback(unsigned, const double* u, double*, void* data) {
  auto* c = static_cast<ConstraintData*>(data);
  return guarded(c->start, [&] { return c->start->constraint(c->k, u); });
}

// The first point of each start: the initial point for start 0, random points (seeded) for the rest.
std::vector<double> start_point(const Study& s, const Evaluator& e, int start) {
  std::vector<double> u;
  if (start == 0) {
    for (std::size_t i = 0; i < s.parameters.size(); ++i) u.push_back(s.parameters[i].scaled(e.initial()[i]));
    return u;
  }
  std::mt19937_64 random(static_cast<std::uint64_t>(s.seed) * 1000003u + start);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (std::size_t i = 0; i < s.parameters.size(); ++i) u.push_back(uniform(random));
  return u;
}

StartResult run_start(Shared& shared, int index, std::string& algorithm_text) {
  const Study& s = shared.study;
  const unsigned n = static_cast<unsigned>(s.parameters.size());
  nlopt_srand(static_cast<unsigned long>(s.seed) * 7919u + index);  // thread-local in NLopt
  nlopt_algorithm main = algorithm_of(s.algorithm);
  const bool wrap = !s.constraints.empty() && !takes_constraints(main);
  nlopt_opt opt = nlopt_create(wrap ? NLOPT_AUGLAG : main, n);
  nlopt_opt local = nullptr;
  if (wrap || needs_local(main)) {
    local = nlopt_create(wrap ? main : algorithm_of(s.local), n);
    nlopt_set_xtol_rel(local, s.xtol_rel);
    if (s.ftol_rel > 0) nlopt_set_ftol_rel(local, s.ftol_rel);
    nlopt_set_local_optimizer(opt, local);
  }
  algorithm_text = wrap ? "AUGLAG + " + s.algorithm : needs_local(main) ? s.algorithm + " + " + s.local : s.algorithm;
  Start start(shared, index, opt);
  const std::vector<double> lower(n, 0.0), upper(n, 1.0), step(n, s.initial_step);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, objective_callback, &start);
  nlopt_set_xtol_rel(opt, s.xtol_rel);
  if (s.ftol_rel > 0) nlopt_set_ftol_rel(opt, s.ftol_rel);
  nlopt_set_initial_step(opt, step.data());
  const int budget = s.evaluations / s.starts + (index < s.evaluations % s.starts ? 1 : 0);
  nlopt_set_maxeval(opt, budget);
  std::vector<ConstraintData> data;
  data.reserve(2 * s.constraints.size());
  for (std::size_t k = 0; k < s.constraints.size(); ++k)
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? !s.constraints[k].min : !s.constraints[k].max) continue;
      data.push_back({&start, 2 * k + side});
      nlopt_add_inequality_constraint(opt, constraint_callback, &data.back(), s.constraints[k].tolerance);
    }
  std::vector<double> u = start_point(s, shared.evaluator, index);
  double f = 0;
  const nlopt_result r = nlopt_optimize(opt, u.data(), &f);
  StartResult result;
  result.start = index;
  result.result = r != NLOPT_FORCED_STOP ? result_name(r)
                  : shared.interrupted ? "INTERRUPTED"
                  : shared.out_of_time ? "WALL_TIME_REACHED"
                                       : result_name(r);
  result.evaluations = start.calls;
  if (r < 0 && r != NLOPT_FORCED_STOP && r != NLOPT_ROUNDOFF_LIMITED) result.result += std::string(": ") + nlopt_get_errmsg(opt);
  if (local) nlopt_destroy(local);
  nlopt_destroy(opt);
  return result;
}

// Best feasible evaluation in the study's sense.
std::optional<Evaluation> best_of(const std::vector<Evaluation>& all, const Study& s) {
  std::optional<Evaluation> best;
  for (const auto& e : all)
    if (e.feasible && e.objective && better(s, *e.objective, best ? best->objective : std::nullopt))
      best = e;
  return best;
}

nlohmann::json parameters_json(const Study& s, const std::vector<double>& x) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < s.parameters.size(); ++i) j[s.parameters[i].name] = x[i];
  return j;
}

void convergence_plot(const Study& s, const std::vector<Evaluation>& all, const fs::path& file) {
  post::Curve each{"each evaluation", {}, {}, true, false}, best{"best feasible so far", {}, {}, false, true};
  std::optional<double> so_far;
  for (const auto& e : all) {
    if (!e.objective) continue;
    each.x.push_back(e.id + 1), each.y.push_back(*e.objective);
    if (e.feasible && better(s, *e.objective, so_far)) so_far = e.objective;
    if (so_far) best.x.push_back(e.id + 1), best.y.push_back(*so_far);
  }
  post::draw_panels({{"evaluation", s.objective.metric, {each, best}}},
                    s.name + ": " + (s.objective.maximise ? "maximise " : "minimise ") + s.objective.metric, file);
}

}  // namespace

int openmp_threads_per_start(int available, int starts_at_once) {
  return std::max(1, available / std::max(1, starts_at_once));
}

OptimiseResult optimise(const Study& study, const backend::Registry& registry, const OptimiseOptions& options) {
  const auto t0 = Clock::now();
  const fs::path out = options.output;
  fs::create_directories(out / "runs");
  const Evaluator evaluator(study, registry, out / "runs", options.interrupt);
  if (options.warning)
    for (const cases::Diagnostic& n : evaluator.notices()) options.warning(n.format());
  Journal journal(out / "journal.jsonl");
  Shared shared(study, evaluator, journal, options);
  std::map<std::string, Evaluation> journaled_verifications;  // by point, on options.verify_with
  if (study.wall_seconds) shared.deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*study.wall_seconds));
  if (options.resume) {
    const std::vector<nlohmann::json> lines = journal.read();
    for (std::size_t n = 0; n < lines.size(); ++n) {
      Evaluation e;
      try {
        e = evaluation_from_json(lines[n], study);
      } catch (const std::exception& error) {  // a key missing, a value of the wrong type or range
        throw cases::InputError({journal.file().string(), static_cast<int>(n + 1), 0}, "",
                                std::string("not an evaluation of this study as fishopt writes them (") + error.what() +
                                    "): move the line out of the journal to go on without it");
      }
      if (e.backend) {  // a verification: kept for this run's own, if on the same backend
        if (e.backend == options.verify_with) journaled_verifications[key_of(e.x)] = e;
        continue;
      }
      shared.next_id = std::max(shared.next_id, e.id + 1);
      shared.done[key_of(e.x)] = e;
      shared.evaluations.push_back(e);
    }
  }
  const int threads = std::max(1, std::min(study.starts, options.threads ? *options.threads
                                                         : study.threads > 0 ? study.threads
                                                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))));
  std::vector<StartResult> starts(study.starts);
  std::vector<std::string> algorithms(study.starts);
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  const int inner = openmp_threads_per_start(omp_get_max_threads(), threads);
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      omp_set_num_threads(inner);  // this thread's own (OpenMP's nthreads-var is per thread)
      for (int i = next++; i < study.starts && !shared.stop && !shared.interrupted; i = next++) {
        try {
          starts[i] = run_start(shared, i, algorithms[i]);
        } catch (...) {
          std::lock_guard lock(shared.mutex);
          if (!shared.error) shared.error = std::current_exception();
          shared.stop = true;
        }
      }
    });
  for (auto& t : pool) t.join();
  if (shared.error) std::rethrow_exception(shared.error);

  OptimiseResult r;
  r.interrupted = shared.interrupted;
  for (int i = 0; i < study.starts; ++i)
    if (starts[i].result.empty()) starts[i].start = i, starts[i].result = "INTERRUPTED";  // not begun
  r.algorithm = algorithms.front();
  r.evaluations = shared.evaluations;
  std::sort(r.evaluations.begin(), r.evaluations.end(), [](const Evaluation& a, const Evaluation& b) { return a.id < b.id; });
  r.starts = starts;
  r.new_evaluations = shared.new_evaluations, r.journaled = shared.journaled;
  for (const auto& e : r.evaluations) r.failed += e.status != "ok";
  for (auto& s : r.starts) {
    for (const auto& e : r.evaluations)
      if (e.start == s.start && e.feasible && e.objective &&
          better(study, *e.objective, s.best))
        s.best = e.objective;
  }
  r.best = best_of(r.evaluations, study);
  for (const auto& e : r.evaluations)
    if (e.start == 0) { r.initial = e; break; }

  // Verification on another backend: the best distinct feasible candidates, then the initial
  // point (the baseline, so that the gain can be read on both backends), each answered from the
  // journal where a resumed study verified it on that backend before.
  if (options.verify_with && r.best && !r.interrupted) {
    std::vector<Evaluation> feasible;
    for (const auto& e : r.evaluations)
      if (e.feasible && e.objective) feasible.push_back(e);
    std::stable_sort(feasible.begin(), feasible.end(), [&](const Evaluation& a, const Evaluation& b) {
      return better(study, *a.objective, b.objective);
    });
    std::vector<std::pair<Evaluation, bool>> chosen;  // (candidate, is the initial point)
    const std::string initial_key = r.initial ? key_of(r.initial->x) : std::string();
    std::set<std::string> seen;
    for (const auto& e : feasible) {
      if (static_cast<int>(chosen.size()) == options.verify_best) break;
      if (seen.insert(key_of(e.x)).second) chosen.emplace_back(e, r.initial && key_of(e.x) == initial_key);
    }
    if (r.initial && seen.insert(initial_key).second) chosen.emplace_back(*r.initial, true);
    for (const auto& [e, initial] : chosen) {
      Evaluation v;
      if (const auto it = journaled_verifications.find(key_of(e.x)); it != journaled_verifications.end()) {
        v = it->second;
        ++r.verifications_journaled;
      } else {
        try {
          v = evaluator.evaluate(e.x, e.id, e.start, options.verify_with);
        } catch (const fsi::Interrupted& stopped) {
          r.interrupted = stopped.signal;
          break;
        }
        journal.append(to_json(v, study));
      }
      if (options.progress)
        options.progress("verified evaluation " + std::to_string(v.id) + (initial ? " (the initial point)" : "") + " on " +
                         *options.verify_with + ": " + (v.objective ? std::to_string(*v.objective) : "failed: " + v.message));
      r.verified.push_back({e, v, initial});
    }
  }

  r.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.evaluations_per_second = r.wall_seconds > 0 ? r.new_evaluations / r.wall_seconds : 0;

  // The results.
  nlohmann::json starts_json = nlohmann::json::array();
  for (const auto& s : r.starts)
    starts_json.push_back({{"start", s.start}, {"result", s.result}, {"evaluations", s.evaluations},
                           {"best", s.best ? nlohmann::json(*s.best) : nlohmann::json(nullptr)}});
  nlohmann::json verified = nlohmann::json::array();
  const auto number_or_null = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  for (const auto& [a, b, initial] : r.verified)
    verified.push_back({{"id", a.id}, {"initial", initial}, {"parameters", parameters_json(study, a.x)},
                        {"objective", number_or_null(a.objective)}, {"constraints", a.constraints}, {"feasible", a.feasible},
                        {"verified_objective", number_or_null(b.objective)}, {"verified_constraints", b.constraints},
                        {"verified_feasible", b.feasible}, {"verified_status", b.status}, {"verified_message", b.message},
                        {"backend", *options.verify_with}});
  r.summary = {
      {"study", study.name},
      {"objective", {{"metric", study.objective.metric}, {"goal", study.objective.maximise ? "maximise" : "minimise"}}},
      {"algorithm", r.algorithm},
      {"starts", starts_json},
      {"evaluations", r.evaluations.size()},
      {"new_evaluations", r.new_evaluations},
      {"answered_from_journal", r.journaled},
      {"failed", r.failed},
      {"wall_seconds", r.wall_seconds},
      {"threads", threads},
      {"evaluations_per_second", r.evaluations_per_second},
      {"verified", verified},
      {"interrupted", r.interrupted ? nlohmann::json(r.interrupted) : nlohmann::json(nullptr)},
  };
  if (r.initial)
    r.summary["initial"] = {{"id", r.initial->id}, {"parameters", parameters_json(study, r.initial->x)},
                            {"objective", r.initial->objective ? nlohmann::json(*r.initial->objective) : nlohmann::json(nullptr)},
                            {"feasible", r.initial->feasible}, {"metrics", r.initial->metrics}};
  if (r.best) {
    r.summary["best"] = {{"id", r.best->id}, {"start", r.best->start}, {"parameters", parameters_json(study, r.best->x)},
                         {"objective", *r.best->objective}, {"constraints", r.best->constraints}, {"metrics", r.best->metrics}};
    const cases::Case c = evaluator.case_for(r.best->x);
    const auto exact = [](double v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", v);
      return std::string(buf);
    };
    std::string header = "# fishopt: the best case of study '" + study.name + "' (evaluation " +
                         std::to_string(r.best->id) + "): " + study.objective.metric + " = " + exact(*r.best->objective) +
                         "\n# parameters:";
    for (std::size_t i = 0; i < study.parameters.size(); ++i)
      header += " " + study.parameters[i].name + " = " + exact(r.best->x[i]);
    fsi::write_file_atomically(out / "best.yaml", header + "\n" + cases::resolved_yaml(c));
  } else {
    r.summary["best"] = nullptr;
  }
  fsi::write_file_atomically(out / "summary.json", r.summary.dump(2) + "\n");
  if (!r.evaluations.empty()) convergence_plot(study, r.evaluations, out / "convergence.png");
  return r;
}

}  // namespace fish::opt
