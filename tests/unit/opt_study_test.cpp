#include "fish/opt/study.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fish/case/diagnostic.hpp"
#include "temp_path.hpp"

namespace fish::opt {
namespace {

namespace fs = std::filesystem;
const fs::path study_file = fs::path(FISHKIT_SOURCE_DIR) / "tests/data/opt/optimum.study.yaml";

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    load_study(study_file, overrides);
  } catch (const cases::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Study, ReadsTheTestStudyWithDefaults) {
  const Study s = load_study(study_file);
  EXPECT_EQ(s.name, "optimum-test");
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[0].key, "backends.optimum.x");
  EXPECT_EQ(s.cycles, 2);
  EXPECT_EQ(s.average, 1);
  EXPECT_TRUE(s.objective.maximise);
  EXPECT_EQ(s.starts, 1);
  EXPECT_EQ(s.evaluations, 60);
  EXPECT_EQ(s.base.root["name"], "optimum");  // the inline case
}

// The study's `set` entries keep where they are written, so that a bad value is reported at its
// line and column in the study (they read "<-s key=value>:1:1" before 2026-12-24).
TEST(Study, ItsSetEntriesAreMarkedInTheStudyFile) {
  const fs::path dir = fish::test::temp_folder("opt_set");
  const fs::path file = dir / "opt_set.study.yaml", base = dir / "opt_set.base.yaml";
  std::ofstream(base) << "name: b\n";  // read, not validated, by load_study
  std::ofstream(file) << "name: s\ncase: opt_set.base.yaml\nset:\n  - time.dt=0.01\n  - \"backends.ib.cells=[8, 8]\"\n"
                         "parameters:\n  - {name: a, key: params.a, lower: 0, upper: 1}\n"
                         "objective: {metric: speed, goal: maximise}\n";
  const Study s = load_study(file);
  ASSERT_EQ(s.set.size(), 2u);
  EXPECT_EQ(s.set[0].text(), "time.dt=0.01");
  ASSERT_TRUE(s.set[0].at && s.set[1].at);
  EXPECT_EQ(s.set[0].at->file, file.string());
  EXPECT_EQ(s.set[0].at->line, 4);
  EXPECT_EQ(s.set[0].at->column, 5);
  EXPECT_EQ(s.set[1].at->line, 5);
  EXPECT_EQ(s.set[1].at->column, 6);  // after the quote
  fs::remove_all(dir);
}

TEST(Study, ParametersMapToTheUnitIntervalAndBack) {
  Parameter lin;
  lin.lower = -1, lin.upper = 3;
  EXPECT_DOUBLE_EQ(lin.value(0.25), 0.0);
  EXPECT_DOUBLE_EQ(lin.scaled(0.0), 0.25);
  Parameter log;
  log.lower = 0.01, log.upper = 100, log.log = true;
  EXPECT_NEAR(log.value(0.5), 1.0, 1e-12);
  EXPECT_NEAR(log.scaled(10), 0.75, 1e-12);
}

TEST(Study, BadStudiesAreRefusedWithTheirPlace) {
  EXPECT_NE(error_of({"algorithm.name=LN_COBYLAA"}).find("did you mean 'LN_COBYLA'"), std::string::npos);
  EXPECT_NE(error_of({"algorithm.name=LD_MMA"}).find("needs gradients"), std::string::npos);
  EXPECT_NE(error_of({"parameters.0.upper=-2"}).find("the upper bound must be above the lower bound (-1)"), std::string::npos);
  EXPECT_NE(error_of({"parameters.0.initial=1.5"}).find("parameters.0.initial: 1.5 is outside the bounds [-1, 1]"), std::string::npos)
      << error_of({"parameters.0.initial=1.5"});
  EXPECT_NE(error_of({"parameters.1.log=true"}).find("positive bounds"), std::string::npos);
  EXPECT_NE(error_of({"links=[{key: params.a, parameter: z}]"}).find("no parameter named 'z'"), std::string::npos);
  EXPECT_NE(error_of({"constraints=[{metric: speed}]"}).find("needs min, max or both"), std::string::npos);
  EXPECT_NE(error_of({"run.average=3"}).find("more cycles"), std::string::npos);
  const std::string unknown = error_of({"budget.evaluation=3"});
  EXPECT_NE(unknown.find("did you mean 'evaluations'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("<-s budget.evaluation=3>"), std::string::npos) << unknown;  // where it came from
  // In a file: file:line:col.
  const fs::path bad = fish::test::temp_path("opt_bad.study.yaml");
  std::ofstream(bad) << "name: b\ncase: base.yaml\nparameters:\n  - {name: a, key: params.a, lower: 0, upper: 1}\n"
                        "objective: {metric: speed, goal: maximize}\n";
  try {
    load_study(bad);
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("opt_bad.study.yaml:5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("objective.goal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fish::opt
