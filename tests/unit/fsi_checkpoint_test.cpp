// Checkpoints (libs/fsi/src/checkpoint.cpp) and resumption of the time loop (run.cpp): a checkpoint
// reads back bit for bit, a new one replaces the old without a moment where neither is complete,
// and a run interrupted at any step and resumed writes series.csv and its frames byte for byte as
// an uninterrupted run. (Kills from outside, kill -9 included, are tests/resume/kill-and-resume.)
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <optional>
#include <functional>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "file_bytes.hpp"
#include "file_size_limit.hpp"
#include "fish/case/diagnostic.hpp"
#include "fish/fsi/checkpoint.hpp"
#include "fish/fsi/model.hpp"
#include "fish/fsi/run.hpp"
#include "fsi_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using fish::fsi::Checkpoint;

fs::path fresh_dir(const std::string& name) { return fish::fsi::test::fresh_dir("fsi_checkpoint_test", name); }

std::string read(const fs::path& file) { return fish::test::file_bytes(file); }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Checkpoint awkward() {
  Checkpoint c;
  c.step = 123;
  c.time = 0.1 + 0.2;
  c.stretch_time = std::numbers::pi;
  c.stretch_step = 100;
  c.stretch_dt = 1.0 / 3.0;
  c.state.position = {-0.0, 4.9e-324, std::numeric_limits<double>::max()};
  c.state.orientation = fish::mbd::Quat(std::sqrt(0.5), 0, -std::sqrt(0.5), 1e-17);
  c.state.twist << 1e-300, -2.5, 3, std::numeric_limits<double>::min(), 5, 6;
  c.state.angle = Eigen::VectorXd::LinSpaced(3, 0.1, 0.7);
  c.state.rate = Eigen::VectorXd::Constant(3, -1.0 / 7.0);
  fish_wrench w{{1.0 / 3.0, -0.0, 7e22}, {2.0 / 3.0, 1e-12, -5}};
  c.loads = {w, w};
  c.loads_dt = 1.0 / 7.0;
  c.added_held = {fish::mbd::Vec6::Constant(1.0 / 9.0)};
  c.iterations = 777;
  c.capped = 3;
  c.series_bytes = 123456789;
  c.surfaces = {{0.0, {"surfaces/surfaces_000000.vtp"}}, {0.1, {"surfaces/surfaces_000001.vtp"}}};
  c.fields = {{0.05, {"fields/a_000000.vti", "fields/b_000000.vti"}}};
  c.end = 30.0 * 2 * std::numbers::pi;
  c.max_steps = 5000;
  c.case_hash = 0xfedcba9876543210ull;
  c.build = "0.1.0 abcdef";
  return c;
}

TEST(FsiCheckpoint, ReadsBackBitForBit) {
  const fs::path dir = fresh_dir("roundtrip");
  const Checkpoint c = awkward();
  fish::fsi::write_checkpoint(dir, c, [](const fs::path& f) { std::ofstream(f) << "backend state\n"; });
  const auto stored = fish::fsi::latest_checkpoint(dir);
  ASSERT_TRUE(stored);
  const Checkpoint& r = stored->checkpoint;
  EXPECT_EQ(read(stored->backend_file), "backend state\n");
  EXPECT_EQ(r.step, c.step);
  EXPECT_EQ(r.stretch_step, c.stretch_step);
  for (auto [a, b] : {std::pair{r.time, c.time}, {r.stretch_time, c.stretch_time}, {r.stretch_dt, c.stretch_dt}, {r.end, c.end},
                        {r.loads_dt, c.loads_dt}})
    EXPECT_TRUE(same_bits(a, b)) << a << " vs " << b;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(r.state.position[i], c.state.position[i])) << i;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(same_bits(r.state.orientation.coeffs()[i], c.state.orientation.coeffs()[i])) << i;
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(same_bits(r.state.twist[i], c.state.twist[i])) << i;
  ASSERT_EQ(r.state.angle.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(r.state.angle[i], c.state.angle[i]) && same_bits(r.state.rate[i], c.state.rate[i]));
  ASSERT_EQ(r.loads.size(), 2u);
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(same_bits(r.loads[1].force[i], c.loads[1].force[i]) && same_bits(r.loads[1].moment[i], c.loads[1].moment[i]));
  ASSERT_EQ(r.added_held.size(), 1u);
  EXPECT_TRUE(same_bits(r.added_held[0][5], c.added_held[0][5]));
  EXPECT_EQ(r.iterations, 777);
  EXPECT_EQ(r.capped, 3);
  EXPECT_EQ(r.series_bytes, 123456789u);
  ASSERT_EQ(r.fields.size(), 1u);
  EXPECT_EQ(r.fields[0].files, c.fields[0].files);
  EXPECT_EQ(r.surfaces.size(), 2u);
  EXPECT_EQ(r.max_steps, 5000);
  EXPECT_EQ(r.case_hash, c.case_hash);
  EXPECT_EQ(r.build, c.build);
  fs::remove_all(dir);
}

// A newer checkpoint replaces the older; a backend file without its JSON (a kill between the two
// renames) and temporaries do not count, so the older one is still found.
TEST(FsiCheckpoint, TheNewestCompleteOneCounts) {
  const fs::path dir = fresh_dir("newest");
  Checkpoint c = awkward();
  auto save = [](const fs::path& f) { std::ofstream(f) << "x"; };
  fish::fsi::write_checkpoint(dir, c, save);
  c.step = 200;
  fish::fsi::write_checkpoint(dir, c, save);
  EXPECT_FALSE(fs::exists(dir / "checkpoint" / "step-123.json"));
  std::ofstream(dir / "checkpoint" / "step-300.backend") << "x";  // the kill came before its JSON
  std::ofstream(dir / "checkpoint" / "step-400.json.tmp") << "{";
  const auto stored = fish::fsi::latest_checkpoint(dir);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->checkpoint.step, 200);
  EXPECT_FALSE(fish::fsi::latest_checkpoint(fresh_dir("none")));
  fs::remove_all(dir);
}


// A checkpoint edited or damaged by hand is bad input naming its file (found 2026-12-24 by
// mutating checkpoints: a hash out of range was "internal error: stoull", a negative step resumed).
TEST(FsiCheckpoint, ADamagedOneIsBadInputNamingItsFile) {
  const fs::path dir = fresh_dir("damaged");
  fish::fsi::write_checkpoint(dir, awkward(), [](const fs::path& f) { std::ofstream(f) << "x"; });
  const fs::path file = dir / "checkpoint" / "step-123.json";
  const std::string good = read(file);
  auto message = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::ofstream(file, std::ios::binary) << text.replace(at, from.size(), to);
    try {
      fish::fsi::latest_checkpoint(dir);
    } catch (const fish::cases::InputError& e) {
      return e.diagnostics().front().format();
    }
    return std::string("no error");
  };
  const std::string prefix = file.string() + ": not a checkpoint fishrun can resume from: ";
  EXPECT_EQ(message("\"18364758544493064720\"", "\"99999999999999999999999\""), prefix + "case_hash: not a 64-bit number");
  EXPECT_EQ(message("\"step\": 123", "\"step\": -5"), prefix + "step or time: not a step of a run");
  EXPECT_EQ(message("\"iterations\"", "\"iter\""), prefix + "[json.exception.out_of_range.403] key 'iterations' not found");
  EXPECT_EQ(message("{", "[").rfind(prefix + "[json.exception.parse_error", 0), 0u);  // not JSON at all
  // Edits that still read as a checkpoint: the hashes written with it tell them.
  EXPECT_EQ(message("\"step\": 123", "\"step\": 124"),
            prefix + "the record does not match the hash written with it (it was changed or damaged after)");
  std::ofstream(file, std::ios::binary) << good;
  ASSERT_NO_THROW(fish::fsi::latest_checkpoint(dir));
  std::ofstream(dir / "checkpoint" / "step-123.backend", std::ios::binary) << "y";
  EXPECT_EQ(message("\"step\": 123", "\"step\": 123"),
            prefix + "step-123.backend does not match the hash written with the record (it was changed or damaged after)");
  fs::remove_all(dir);
}

// The backend file's hash is XXH3 since 2026-12-25 (`backend_xxh3`); a checkpoint written before
// carries its FNV-1a (`backend_hash`, the text_hash of the file's bytes) and still resumes, and a
// damage to its backend file is still told.
TEST(FsiCheckpoint, OneWrittenWithTheEarlierHashStillResumesAndIsStillChecked) {
  const fs::path dir = fresh_dir("fnv");
  fish::fsi::write_checkpoint(dir, awkward(), [](const fs::path& f) { std::ofstream(f) << "x"; });
  const fs::path file = dir / "checkpoint" / "step-123.json";
  nlohmann::json record = nlohmann::json::parse(read(file));
  ASSERT_TRUE(record.contains("backend_xxh3"));
  EXPECT_FALSE(record.contains("backend_hash"));
  // As the code before 2026-12-25 wrote it: the file's FNV-1a, and the record's hash over the rest.
  record.erase("backend_xxh3");
  record.erase("record_hash");
  record["backend_hash"] = std::to_string(fish::fsi::text_hash("x"));
  record["record_hash"] = std::to_string(fish::fsi::text_hash(record.dump()));
  std::ofstream(file, std::ios::binary) << record.dump(1) << "\n";
  const auto stored = fish::fsi::latest_checkpoint(dir);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->checkpoint.step, 123);
  std::ofstream(dir / "checkpoint" / "step-123.backend", std::ios::binary) << "y";
  try {
    fish::fsi::latest_checkpoint(dir);
    ADD_FAILURE() << "a damaged backend file resumed";
  } catch (const fish::cases::InputError& e) {
    EXPECT_NE(e.diagnostics().front().format().find("step-123.backend does not match the hash written with the record"), std::string::npos)
        << e.diagnostics().front().format();
  }
  fs::remove_all(dir);
}

// Before 2026-12-25 the added-mass stabilisation held a body-frame acceleration (added_last),
// which does not give the earth-frame impulse held now: such a checkpoint is refused, saying why;
// one of a run without the stabilisation (added_last empty) resumes.
TEST(FsiCheckpoint, OneWithTheEarlierAddedMassTermIsRefused) {
  const fs::path dir = fresh_dir("added_last");
  fish::fsi::write_checkpoint(dir, awkward(), [](const fs::path& f) { std::ofstream(f) << "x"; });
  const fs::path file = dir / "checkpoint" / "step-123.json";
  const nlohmann::json now = nlohmann::json::parse(read(file));
  auto as_before = [&](const nlohmann::json& added_last) {
    nlohmann::json record = now;
    record.erase("added_held");
    record.erase("loads_dt");
    record.erase("record_hash");
    record["added_last"] = added_last;
    record["record_hash"] = std::to_string(fish::fsi::text_hash(record.dump()));
    std::ofstream(file, std::ios::binary) << record.dump(1) << "\n";
  };
  as_before(nlohmann::json::array({{0.1, 0.2, 0.3, 0, 0, 0}}));
  try {
    fish::fsi::latest_checkpoint(dir);
    ADD_FAILURE() << "a checkpoint with the earlier added-mass term resumed";
  } catch (const fish::cases::InputError& e) {
    EXPECT_EQ(e.diagnostics().front().format(),
              file.string() + ": not a checkpoint fishrun can resume from: written by a fishkit before 2026-12-25, whose "
                              "added-mass stabilisation held what this one does not: it cannot be resumed; run the case again");
  }
  as_before(nlohmann::json::array());
  const auto stored = fish::fsi::latest_checkpoint(dir);
  ASSERT_TRUE(stored);
  EXPECT_TRUE(stored->checkpoint.added_held.empty());
  EXPECT_EQ(stored->checkpoint.loads_dt, 0.0);  // held as they are, as before
  fs::remove_all(dir);
}

// A run driven through fish::fsi::run, interrupted (as by SIGINT) after `stop_after` steps when
// given, or resumed from its folder.
struct Driver {
  fs::path dir;
  fish::cli::CommonOptions common;
  fish::backend::Registry registry = fish::cli::discover_plugins(common);

  // Returns the signal the run stopped with (0: it finished). `until`: fishrun's --until; `poll`:
  // called with each poll's count (after each step), to look at the folder mid-run.
  int run(const fs::path& case_file, const fs::path& out, bool resume, long stop_after = -1, std::optional<double> until = {},
          const std::function<void(long)>& poll = {}) {
    const fish::cases::Case c = fish::cli::load_case(case_file.string(), common, registry);
    fish::fsi::RunOptions o;
    o.output = out;
    o.resume = resume;
    o.until = until;
    o.meta = fish::cli::build_info("fishrun", {});
    long polls = 0;
    o.interrupt = [&] {
      if (poll) poll(polls + 1);
      return ++polls == stop_after ? SIGINT : 0;
    };
    try {
      fish::fsi::run(c, registry.get(c.backend), fish::fsi::model_description(c), o);
    } catch (const fish::fsi::Interrupted& e) {
      return e.signal;
    }
    return 0;
  }
};

// Everything a run writes that must not depend on interruptions: series, frames, collections.
std::vector<std::pair<std::string, std::string>> outputs(const fs::path& run) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    const std::string rel = fs::relative(e.path(), run).string();
    if (e.is_regular_file() && rel.rfind("checkpoint", 0) != 0 && rel != "meta.json") files.emplace_back(rel, read(e.path()));
  }
  std::sort(files.begin(), files.end());
  return files;
}

const char* const light_cylinder =
    "name: light\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: 1e-3, end: 0.3}\n"
    "bodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
    "reference: {body: B, initial: {velocity: [0.1, 0.02, 0]}}\n"
    "backend: analytic\nbackends: {analytic: {linear_drag: 2.0, quadratic_drag: 5.0}}\n"
    "output: {series_every: 7, fields_every: 25, surfaces_every: 40, checkpoint_every: 30}\n";

// Explicit coupling with the backend's step limit too (cfl: the step changes every step, and
// what it holds over the next is the last step's impulse over the new step, run.cpp).
TEST(FsiCheckpoint, AnInterruptedRunResumesByteForByte) {
  for (const char* coupling : {"{scheme: implicit, tolerance: 1e-9}", "{scheme: explicit, added_mass: backend}",
                               "{scheme: explicit, added_mass: backend}\n# cfl"}) {
    const fs::path dir = fresh_dir("resume");
    std::string text = light_cylinder;
    if (std::string(coupling).find("cfl") != std::string::npos)
      text.replace(text.find("quadratic_drag: 5.0}"), 20, "quadratic_drag: 5.0, cfl: 0.002}");
    std::ofstream(dir / "case.yaml") << text << "coupling: " << coupling << "\n";
    Driver d;
    ASSERT_EQ(d.run(dir / "case.yaml", dir / "whole", false), 0);
    const auto whole = outputs(dir / "whole");
    ASSERT_GT(whole.size(), 10u);
    // Stops before, at and after checkpoints (every 30 steps), at a frame, at the last step.
    for (long stop : {1L, 29L, 30L, 31L, 100L, 299L}) {
      const fs::path part = dir / ("part" + std::to_string(stop));
      ASSERT_EQ(d.run(dir / "case.yaml", part, false, stop), SIGINT) << stop;
      ASSERT_EQ(d.run(part / "case.resolved.yaml", part, true), 0) << stop;
      EXPECT_TRUE(outputs(part) == whole) << coupling << ": stopped after step " << stop;
    }
    // Twice in a row: stopped, resumed and stopped again, resumed.
    const fs::path twice = dir / "twice";
    ASSERT_EQ(d.run(dir / "case.yaml", twice, false, 50), SIGINT);
    ASSERT_EQ(d.run(twice / "case.resolved.yaml", twice, true, 77), SIGINT);
    ASSERT_EQ(d.run(twice / "case.resolved.yaml", twice, true), 0);
    EXPECT_TRUE(outputs(twice) == whole) << coupling;
    fs::remove_all(dir);
  }
}

// A run paused off every output's schedule (--until at step 12: rows every 7, fields every 25,
// surfaces every 40) and resumed drops the pause's row and frames; a kill -9 just after (the
// folder as it is on disk at the resumed run's first step, copied) leaves a checkpoint that
// describes the folder, and resuming that copy gives the uninterrupted run's bytes too (before the
// checkpoint was rewritten first, such a folder was "shorter than at the checkpoint": lost).
TEST(FsiCheckpoint, AKillJustAfterAPausedRunGoesOnLeavesAResumableFolder) {
  const fs::path dir = fresh_dir("reopened");
  std::ofstream(dir / "case.yaml") << light_cylinder << "coupling: {scheme: implicit, tolerance: 1e-9}\n";
  Driver d;
  ASSERT_EQ(d.run(dir / "case.yaml", dir / "whole", false), 0);
  const auto whole = outputs(dir / "whole");
  const fs::path part = dir / "part", killed = dir / "killed";
  ASSERT_EQ(d.run(dir / "case.yaml", part, false, -1, 0.012), 0);
  ASSERT_EQ(d.run(part / "case.resolved.yaml", part, true, -1, 0.3, [&](long poll) {
    if (poll != 1) return;
    fs::copy(part, killed, fs::copy_options::recursive);
    const auto stored = fish::fsi::latest_checkpoint(killed);
    ASSERT_TRUE(stored);
    EXPECT_EQ(stored->checkpoint.step, 12);
    EXPECT_FALSE(stored->checkpoint.closing);
  }), 0);
  EXPECT_TRUE(outputs(part) == whole);
  ASSERT_TRUE(fs::exists(killed));
  ASSERT_EQ(d.run(killed / "case.resolved.yaml", killed, true, -1, 0.3), 0);
  EXPECT_TRUE(outputs(killed) == whole);
  fs::remove_all(dir);
}

// A write refused by the system (here a file-size limit, RLIMIT_FSIZE, standing in for a full
// disk: the same failed write, EFBIG for ENOSPC) stops the run with the file and the reason, names
// the checkpoint to go on from and says "failed" in meta.json; with room again, a resume writes the
// uninterrupted run's bytes. (Measured 2026-12-24 on a 300 kB tmpfs with the three-link example.)
TEST(FsiCheckpoint, ARunStoppedByAFullDiskResumesToTheSameBytes) {
  const fs::path dir = fresh_dir("full");
  std::string text = light_cylinder;  // no surfaces: the series is the file that outgrows the limit
  text.replace(text.find("surfaces_every: 40"), 18, "surfaces_every: 0");
  std::ofstream(dir / "case.yaml") << text << "coupling: {scheme: implicit, tolerance: 1e-9}\n";
  Driver d;
  ASSERT_EQ(d.run(dir / "case.yaml", dir / "whole", false), 0);
  const auto whole = outputs(dir / "whole");
  const std::uintmax_t series = fs::file_size(dir / "whole" / "series.csv");
  std::string message;
  {
    const fish::test::FileSizeLimit limit(series / 2);  // the series outgrows it half way
    ASSERT_TRUE(limit.ok());
    try {
      d.run(dir / "case.yaml", dir / "part", false);
    } catch (const fish::cases::WriteError& e) {
      message = e.what();
    }
  }
  EXPECT_NE(message.find("cannot write " + (dir / "part" / "series.csv").string() + " (File too large)"), std::string::npos)
      << message;
  EXPECT_NE(message.find("the last good checkpoint (step "), std::string::npos) << message;
  EXPECT_NE(read(dir / "part" / "meta.json").find("\"status\": \"failed\""), std::string::npos);
  ASSERT_EQ(d.run(dir / "part" / "case.resolved.yaml", dir / "part", true), 0);
  EXPECT_TRUE(outputs(dir / "part") == whole);
  fs::remove_all(dir);
}

TEST(FsiCheckpoint, ResumingRefusesAChangedFolder) {
  const fs::path dir = fresh_dir("refuse");
  std::ofstream(dir / "case.yaml") << light_cylinder << "coupling: {scheme: implicit}\n";
  Driver d;
  ASSERT_EQ(d.run(dir / "case.yaml", dir / "run", false, 45), SIGINT);
  auto refused = [&](const std::string& expected) {
    try {
      d.run(dir / "run" / "case.resolved.yaml", dir / "run", true);
      ADD_FAILURE() << "resumed, expected: " << expected;
    } catch (const fish::fsi::FolderError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  const std::string series = read(dir / "run" / "series.csv");
  std::ofstream(dir / "run" / "series.csv", std::ios::trunc) << series.substr(0, 100);
  refused("is shorter than at the checkpoint");
  std::ofstream(dir / "run" / "series.csv", std::ios::trunc) << series;
  const std::string resolved = read(dir / "run" / "case.resolved.yaml");
  std::ofstream(dir / "run" / "case.resolved.yaml", std::ios::app) << "# edited\n";
  refused("case.resolved.yaml changed");
  std::ofstream(dir / "run" / "case.resolved.yaml", std::ios::trunc) << resolved;
  fs::remove_all(dir / "run" / "checkpoint");
  refused("holds no checkpoint");
  fs::remove_all(dir);
}

}  // namespace
