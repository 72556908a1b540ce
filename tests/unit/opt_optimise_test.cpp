// The whole path from a study file to best.yaml on the optimum test backend, whose total force is
// 1 - (x - 0.3)^2 - 2 (y + 0.2)^2 and propulsive force x (tests/plugins/optimum.cpp): the optimum
// is known, unconstrained (0.3, -0.2) and under F_P <= 0.1 (0.1, -0.2), value 0.96.
#include "fish/opt/optimise.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <omp.h>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"
#include "fish/case/diagnostic.hpp"
#include "fish/opt/journal.hpp"
#include "temp_path.hpp"

namespace fish::opt {
namespace {

namespace fs = std::filesystem;
const fs::path study_file = fs::path(FISHKIT_SOURCE_DIR) / "tests/data/opt/optimum.study.yaml";

backend::Registry& registry() {
  static backend::Registry r = backend::Registry::discover(backend::plugin_search_path({FISHKIT_TEST_PLUGIN_DIR}));
  return r;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fish::test::temp_path("opt_test_" + name);
  fs::remove_all(d);
  return d;
}

OptimiseResult run(const Study& s, const fs::path& out, bool resume = false, std::function<void(const std::string&)> progress = {}) {
  OptimiseOptions o;
  o.output = out;
  o.resume = resume;
  o.progress = std::move(progress);
  return optimise(s, registry(), o);
}

TEST(Optimise, FindsTheKnownOptimumAndWritesARunnableBestCase) {
  const Study s = load_study(study_file);
  const fs::path out = fresh("unconstrained");
  const OptimiseResult r = run(s, out);
  ASSERT_TRUE(r.best);
  EXPECT_NEAR(r.best->x[0], 0.3, 1e-3);
  EXPECT_NEAR(r.best->x[1], -0.2, 1e-3);
  EXPECT_NEAR(*r.best->objective, 1.0, 1e-6);
  ASSERT_TRUE(r.initial);
  EXPECT_NEAR(*r.initial->objective, 1 - 0.09 - 0.08, 1e-12);  // the middle of the bounds
  // best.yaml is a complete case: it loads, and carries the optimum's values.
  cases::LoadOptions lo;
  lo.backend_schemas = registry().config_schemas();
  const cases::Case c = cases::load_case(out / "best.yaml", lo);
  EXPECT_NEAR(c.backend_config["x"].get<double>(), r.best->x[0], 0);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "convergence.png"));
  EXPECT_EQ(Journal(out / "journal.jsonl").read().size(), r.evaluations.size());
}

TEST(Optimise, ConstraintsAreRespected) {
  for (const char* algorithm : {"LN_COBYLA", "LN_BOBYQA"}) {  // BOBYQA takes no constraints: AUGLAG around it
    const Study s = load_study(study_file, {"constraints=[{metric: propulsive_force, max: 0.1}]",
                                            std::string("algorithm.name=") + algorithm, "budget.evaluations=300"});
    const OptimiseResult r = run(s, fresh(std::string("constrained_") + algorithm));
    ASSERT_TRUE(r.best) << algorithm;
    EXPECT_LE(r.best->x[0], 0.1) << algorithm;  // feasible: exactly, the best is chosen among feasible points
    EXPECT_NEAR(r.best->x[0], 0.1, 2e-3) << algorithm;
    EXPECT_NEAR(r.best->x[1], -0.2, 2e-3) << algorithm;
    EXPECT_NEAR(*r.best->objective, 0.96, 1e-3) << algorithm;
    if (std::string(algorithm) == "LN_BOBYQA") {
      EXPECT_EQ(r.algorithm, "AUGLAG + LN_BOBYQA");
    }
  }
}

TEST(Optimise, AFailingEvaluationIsJournaledWithItsMessageAndPenalised) {
  // x > 0.9 fails; COBYLA starts where it is told (BOBYQA would move the start a step inside the bounds).
  const Study s = load_study(study_file, {"parameters.0.initial=0.95", "algorithm.name=LN_COBYLA", "budget.evaluations=200"});
  const fs::path out = fresh("failing");
  const OptimiseResult r = run(s, out);
  const auto lines = Journal(out / "journal.jsonl").read();
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0]["status"], "failed");
  EXPECT_NE(lines[0]["message"].get<std::string>().find("above fail_above"), std::string::npos) << lines[0].dump();
  EXPECT_GE(r.failed, 1);
  EXPECT_TRUE(fs::exists(out / "runs/eval-000000"));  // kept for a look
  ASSERT_TRUE(r.best);
  EXPECT_NEAR(*r.best->objective, 1.0, 1e-4);
}

// Interrupted after 9 evaluations (an exception from inside the objective: it surfaces with its
// own message, not NLopt's), then resumed: the journal ends as an uninterrupted run's, and no
// point was evaluated twice.
TEST(Optimise, ResumeRepeatsNoEvaluation) {
  const Study s = load_study(study_file);
  const OptimiseResult whole = run(s, fresh("whole"));
  const fs::path out = fresh("resumed");
  int seen = 0;
  try {
    run(s, out, false, [&](const std::string&) {
      if (++seen == 9) throw std::runtime_error("interrupted by the test after 9 evaluations");
    });
    FAIL() << "the exception was swallowed";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "interrupted by the test after 9 evaluations");
  }
  EXPECT_EQ(Journal(out / "journal.jsonl").read().size(), 9u);
  const OptimiseResult resumed = run(s, out, true);
  EXPECT_EQ(resumed.new_evaluations, static_cast<long>(whole.evaluations.size()) - 9);
  const auto lines = Journal(out / "journal.jsonl").read();
  ASSERT_EQ(lines.size(), whole.evaluations.size());
  std::set<std::pair<double, double>> points;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const double x = lines[i]["parameters"]["x"], y = lines[i]["parameters"]["y"];
    EXPECT_TRUE(points.insert({x, y}).second) << "evaluated twice: " << x << ", " << y;
    EXPECT_EQ(x, whole.evaluations[i].x[0]);
    EXPECT_EQ(y, whole.evaluations[i].x[1]);
  }
  EXPECT_EQ(resumed.best->x, whole.best->x);
  // A journal cut short by a crash mid-line loses only that line.
  std::ofstream(out / "journal.jsonl", std::ios::app) << "{\"id\": 99, \"start";
  EXPECT_EQ(Journal(out / "journal.jsonl").read().size(), whole.evaluations.size());
}

// A signal (OptimiseOptions::interrupt, which fishopt ties to SIGINT, SIGTERM and SIGHUP) arriving
// in the middle of the 10th evaluation's run: that run stops at its next step and is dropped (no
// journal line, no run folder), the study ends with the 9 finished ones (summary.json saying so,
// best.yaml of those), and a resume gives the uninterrupted study's evaluations, none twice.
TEST(Optimise, ASignalStopsTheStudyAndDropsTheRunItStopped) {
  const Study s = load_study(study_file);
  const OptimiseResult whole = run(s, fresh("whole_signal"));
  const fs::path out = fresh("signalled");
  OptimiseOptions o;
  o.output = out;
  int lines = 0, polls_since = 0;
  o.progress = [&](const std::string&) { ++lines, polls_since = 0; };
  // The 10th evaluation's first poll is the study's own, before it starts; from the third on,
  // they come from inside its run, after its steps (20 in all, tests/data/opt/optimum.study.yaml).
  o.interrupt = [&] { return lines == 9 && ++polls_since >= 5 ? SIGTERM : 0; };
  const OptimiseResult r = optimise(s, registry(), o);
  EXPECT_EQ(r.interrupted, SIGTERM);
  EXPECT_EQ(polls_since, 5);  // stopped where it was asked to, mid-run
  EXPECT_EQ(lines, 9);
  ASSERT_EQ(r.evaluations.size(), 9u);
  EXPECT_EQ(Journal(out / "journal.jsonl").read().size(), 9u);
  EXPECT_TRUE(fs::is_empty(out / "runs")) << "the stopped run's folder was left";
  ASSERT_EQ(r.starts.size(), 1u);
  EXPECT_EQ(r.starts[0].result, "INTERRUPTED");
  nlohmann::json summary;
  std::ifstream(out / "summary.json") >> summary;
  EXPECT_EQ(summary["interrupted"], SIGTERM);
  EXPECT_EQ(summary["evaluations"], 9);
  ASSERT_TRUE(r.best);
  EXPECT_TRUE(fs::exists(out / "best.yaml"));

  const OptimiseResult resumed = run(s, out, true);
  EXPECT_EQ(resumed.interrupted, 0);
  EXPECT_EQ(resumed.starts[0].result, whole.starts[0].result);
  const auto journal = Journal(out / "journal.jsonl").read();
  ASSERT_EQ(journal.size(), whole.evaluations.size());
  for (std::size_t i = 0; i < journal.size(); ++i) {
    EXPECT_EQ(journal[i]["parameters"]["x"].get<double>(), whole.evaluations[i].x[0]) << i;
    EXPECT_EQ(journal[i]["parameters"]["y"].get<double>(), whole.evaluations[i].x[1]) << i;
  }
  std::ifstream(out / "summary.json") >> summary;
  EXPECT_TRUE(summary["interrupted"].is_null());
  EXPECT_EQ(resumed.best->x, whole.best->x);
}

// A signal before a start begins: it never begins, and says so.
TEST(Optimise, StartsASignalCameBeforeAreMarkedInterrupted) {
  const Study s = load_study(study_file, {"algorithm.starts=3", "threads=1"});
  OptimiseOptions o;
  o.output = fresh("signalled_starts");
  int lines = 0;
  o.progress = [&](const std::string&) { ++lines; };
  o.interrupt = [&] { return lines >= 4 ? SIGINT : 0; };
  const OptimiseResult r = optimise(s, registry(), o);
  EXPECT_EQ(r.interrupted, SIGINT);
  EXPECT_EQ(r.evaluations.size(), 4u);
  ASSERT_EQ(r.starts.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.starts[i].start, i);
    EXPECT_EQ(r.starts[i].result, "INTERRUPTED") << i;
  }
  EXPECT_EQ(r.starts[1].evaluations, 0);
}

// A journal damaged inside (a line cut short in the middle, a key of the wrong type, a count that
// is not one, another study's parameters) is bad input at its file and line, not an internal error.
TEST(Optimise, ADamagedJournalIsRefusedAtItsLine) {
  const Study s = load_study(study_file);
  const fs::path out = fresh("damaged");
  run(s, out);
  std::vector<std::string> lines;
  {
    std::ifstream in(out / "journal.jsonl");
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_GE(lines.size(), 3u);
  const std::string file = (out / "journal.jsonl").string();
  for (const auto& [edit, says] : std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>>{
           {nullptr, ":2: not a line fishopt wrote (not JSON"},
           {[](nlohmann::json& j) { j["feasible"] = 3; }, ":2: not an evaluation of this study as fishopt writes them ("},
           {[](nlohmann::json& j) { j["id"] = -4; }, "'id' is not a count (got -4)"},
           {[](nlohmann::json& j) { j["start"] = 0.5; }, "'start' is not a count (got 0.5)"},
           {[](nlohmann::json& j) { j["status"] = "done"; }, "'status' is neither ok nor failed"},
           {[](nlohmann::json& j) { j["parameters"].erase("y"); }, "key 'y' not found"}}) {
    std::vector<std::string> damaged = lines;
    if (edit) {
      nlohmann::json j = nlohmann::json::parse(damaged[1]);
      edit(j);
      damaged[1] = j.dump();
    } else {
      damaged[1].resize(damaged[1].size() / 2);
    }
    {
      std::ofstream o(out / "journal.jsonl", std::ios::trunc);
      for (const auto& l : damaged) o << l << '\n';
    }
    try {
      run(s, out, true);
      ADD_FAILURE() << says;
    } catch (const cases::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file + ":2:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

TEST(Optimise, MultiStartInParallelAndAGlobalAlgorithm) {
  const Study s = load_study(study_file, {"algorithm.starts=3", "threads=2", "budget.evaluations=120"});
  const OptimiseResult r = run(s, fresh("multistart"));
  ASSERT_EQ(r.starts.size(), 3u);
  std::set<int> starts;
  for (const auto& e : r.evaluations) starts.insert(e.start);
  EXPECT_EQ(starts.size(), 3u);
  for (const auto& st : r.starts) {
    EXPECT_LE(st.evaluations, 40);
    ASSERT_TRUE(st.best);
    EXPECT_NEAR(*st.best, 1.0, 1e-4) << "start " << st.start;
  }
  const Study g = load_study(study_file, {"algorithm.name=GN_DIRECT_L", "budget.evaluations=150"});
  const OptimiseResult d = run(g, fresh("direct"));
  ASSERT_TRUE(d.best);
  EXPECT_NEAR(d.best->x[0], 0.3, 0.02);
  EXPECT_NEAR(d.best->x[1], -0.2, 0.02);
}

// The starts that run at once share the OpenMP threads (so that a backend that threads its work,
// ib or hydro, does not oversubscribe the cores): with 4 available, each of 2 starts' runs gets 2
// and a lone start's 4 (the optimum backend's settings entry reports what its run had).
TEST(Optimise, TheStartsRunningAtOnceShareTheOpenMPThreads) {
  EXPECT_EQ(openmp_threads_per_start(4, 2), 2);
  EXPECT_EQ(openmp_threads_per_start(16, 3), 5);
  EXPECT_EQ(openmp_threads_per_start(2, 3), 1);
  const int before = omp_get_max_threads();
  omp_set_num_threads(4);
  for (const auto& [threads, each] : {std::pair{2, 2}, std::pair{1, 4}}) {
    const Study s = load_study(study_file, {"algorithm.starts=2", "threads=" + std::to_string(threads),
                                            "budget.evaluations=4", "keep_runs=true"});
    const fs::path out = fresh("threads" + std::to_string(threads));
    const OptimiseResult r = run(s, out);
    ASSERT_EQ(r.evaluations.size(), 4u);
    int runs = 0;
    for (const auto& d : fs::directory_iterator(out / "runs")) {
      std::ifstream in(d.path() / "meta.json");
      const auto meta = nlohmann::json::parse(in);
      EXPECT_EQ(meta["backend"]["settings"]["threads"], each) << threads << " starts at once: " << d.path();
      ++runs;
    }
    EXPECT_EQ(runs, 4);
  }
  omp_set_num_threads(before);
}

// --verify-with: the best candidates and the initial point again on another backend (here vacuum:
// no force at all), each once; a resumed study answers them from its journal.
TEST(Optimise, VerificationRerunsTheBestAndTheInitialPointOnAnotherBackend) {
  const Study s = load_study(study_file);
  const fs::path out = fresh("verify");
  OptimiseOptions o;
  o.output = out;
  o.verify_with = "vacuum";
  o.verify_best = 2;
  const OptimiseResult r = optimise(s, registry(), o);
  ASSERT_EQ(r.verified.size(), 3u);
  EXPECT_EQ(r.verified[0].study.id, r.best->id);
  EXPECT_NE(r.verified[1].study.x, r.verified[0].study.x);  // distinct points
  EXPECT_FALSE(r.verified[0].initial);
  EXPECT_FALSE(r.verified[1].initial);
  EXPECT_TRUE(r.verified[2].initial);  // the baseline, last
  EXPECT_EQ(r.verified[2].study.x, r.initial->x);
  for (const auto& v : r.verified) {
    ASSERT_TRUE(v.verified.objective);
    EXPECT_EQ(*v.verified.objective, 0.0);
    EXPECT_EQ(v.verified.backend, "vacuum");
    EXPECT_EQ(v.verified.x, v.study.x);
  }
  EXPECT_EQ(r.verifications_journaled, 0);
  ASSERT_EQ(r.summary["verified"].size(), 3u);
  EXPECT_TRUE(r.summary["verified"][2]["initial"].get<bool>());
  EXPECT_EQ(r.summary["verified"][0]["verified_objective"].get<double>(), 0.0);
  // The journal has them, marked; a resume does not take them for the study's own evaluations...
  const std::size_t lines = Journal(out / "journal.jsonl").read().size();
  EXPECT_EQ(lines, r.evaluations.size() + 3);
  o.resume = true;
  const OptimiseResult again = optimise(s, registry(), o);
  EXPECT_EQ(again.new_evaluations, 0);
  EXPECT_EQ(again.best->x, r.best->x);
  // ... but answers the same verifications from it, running none again.
  EXPECT_EQ(again.verifications_journaled, 3);
  ASSERT_EQ(again.verified.size(), 3u);
  EXPECT_EQ(Journal(out / "journal.jsonl").read().size(), lines);
  // Verified on the study's own backend, a point gives its own figures again, to the bit.
  o.verify_with = "optimum";
  const OptimiseResult same = optimise(s, registry(), o);
  EXPECT_EQ(same.verifications_journaled, 0);
  ASSERT_EQ(same.verified.size(), 3u);
  for (const auto& v : same.verified) {
    ASSERT_TRUE(v.verified.objective && v.study.objective);
    EXPECT_EQ(*v.verified.objective, *v.study.objective);
  }
  o.verify_with.reset();
  const OptimiseResult plain = optimise(s, registry(), o);
  EXPECT_TRUE(plain.verified.empty());
}

// A signal during the verifications: the one it stops mid-run is dropped, those before it are
// journaled, and a resume runs only the rest.
TEST(Optimise, ASignalDuringTheVerificationsStopsThemAndAResumeRunsTheRest) {
  const Study s = load_study(study_file);
  OptimiseOptions o;
  o.output = fresh("verify_signalled");
  o.verify_with = "vacuum";
  o.verify_best = 2;
  int verified = 0;
  o.progress = [&](const std::string& line) { verified += line.rfind("verified", 0) == 0; };
  o.interrupt = [&] { return verified == 1 ? SIGINT : 0; };
  const OptimiseResult r = optimise(s, registry(), o);
  EXPECT_EQ(r.interrupted, SIGINT);
  ASSERT_EQ(r.verified.size(), 1u);
  EXPECT_EQ(r.summary["verified"].size(), 1u);
  EXPECT_EQ(r.summary["interrupted"], SIGINT);
  EXPECT_EQ(Journal(o.output / "journal.jsonl").read().size(), r.evaluations.size() + 1);
  EXPECT_TRUE(fs::is_empty(o.output / "runs"));
  o.interrupt = {};
  o.progress = {};
  o.resume = true;
  const OptimiseResult again = optimise(s, registry(), o);
  EXPECT_EQ(again.interrupted, 0);
  EXPECT_EQ(again.new_evaluations, 0);
  EXPECT_EQ(again.verifications_journaled, 1);
  EXPECT_EQ(again.verified.size(), 3u);
}

// budget.wall_seconds: no evaluation starts after the deadline; the study ends with what it has.
// (An evaluation here takes about 10 ms, 50 under the sanitizers: half a second allows some, and
// far fewer than the 100,000 the budget of evaluations would.)
TEST(Optimise, TheWallTimeBudgetStopsTheSearch) {
  const Study s = load_study(study_file, {"budget.wall_seconds=0.5", "budget.evaluations=100000", "algorithm.xtol_rel=0",
                                          "algorithm.name=GN_DIRECT_L"});
  const OptimiseResult r = run(s, fresh("wall"));
  ASSERT_EQ(r.starts.size(), 1u);
  EXPECT_EQ(r.starts[0].result, "WALL_TIME_REACHED");
  EXPECT_GE(r.evaluations.size(), 1u);
  EXPECT_LT(r.evaluations.size(), 2000u);
}

// What the base case tells of keys it leaves unused (cases::Case::notices) is told once for the
// study, not once an evaluation (each evaluation's meta.json keeps it too).
TEST(Optimise, TheBaseCasesNoticesAreToldOnce) {
  const Study s = load_study(study_file, {"case.coupling.tolerance=1e-6", "case.coupling.implicit_start=0", "budget.evaluations=4"});
  OptimiseOptions o;
  o.output = fresh("notices");
  std::vector<std::string> lines;
  o.warning = [&](const std::string& line) { lines.push_back(line); };
  const OptimiseResult r = optimise(s, registry(), o);
  EXPECT_EQ(r.evaluations.size(), 4u);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("coupling.tolerance: implicit coupling's key, unused"), std::string::npos) << lines[0];
}

// A metric may be a dotted path into fishpost's summary, so an unknown one is found only at the
// first evaluation; it is told where the study names it, as any input error (before 2026-12-24 as
// "metric: ..." without a place): an override's own mark, and a constraint's line and column in
// the study file, with the nearest known name.
TEST(Optimise, AnUnknownMetricStopsTheStudyWithItsName) {
  try {
    run(load_study(study_file, {"objective.metric=sped"}), fresh("metric"));
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("<-s objective.metric=sped>:1:1: objective.metric: no number 'sped' in the evaluation's "
                                          "metrics (",
                                          0),
              0u)
        << e.what();
  }
  const fs::path dir = fish::test::temp_folder("opt_test_constraint_metric");
  std::ifstream in(study_file);
  std::ofstream out(dir / "study.yaml");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("objective:", 0) == 0) out << "constraints:\n  - {max: 1, metric: propulsive_forse}\n";
    out << line << "\n";
  }
  out.close();
  try {
    run(load_study(dir / "study.yaml"), fresh("constraint_metric_run"));
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir / "study.yaml").string() + ":22:22: constraints.0.metric: no number 'propulsive_forse'", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("; did you mean 'propulsive_force'?"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fish::opt
