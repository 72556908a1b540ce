#include "fish/case/case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>

#include "fish/backend/loader.hpp"

using namespace fish::cases;
namespace fs = std::filesystem;

namespace {
const fs::path source = FISHKIT_SOURCE_DIR;
const fs::path three_link = source / "examples/three-link/case.yaml";

LoadOptions with_plugins() {
  LoadOptions o;
  auto registry = fish::backend::Registry::discover(fish::backend::plugin_search_path({}));
  o.backend_schemas = registry.config_schemas();
  return o;
}

std::string error_of(const std::string& text, LoadOptions o = with_plugins()) {
  try {
    load_case(parse_yaml_document(text, "t.yaml"), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* minimal = "name: m\ndimension: 2\ntime: {dt: 0.1, end: 1}\n"
                      "bodies: [{name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}]\nreference: {body: B0}\n";
}  // namespace

TEST(Case, LoadsTheThreeLinkExample) {
  const Case c = load_case(three_link, with_plugins());
  EXPECT_EQ(c.name, "three-link");
  EXPECT_EQ(c.dimension, 2);
  ASSERT_EQ(c.bodies.size(), 3u);
  ASSERT_EQ(c.joints.size(), 2u);
  const double T = 2 * M_PI;
  EXPECT_DOUBLE_EQ(c.time.dt, T / 500);
  EXPECT_DOUBLE_EQ(*c.time.period, T);
  EXPECT_DOUBLE_EQ(c.fluid.viscosity, 1.0 / 200);
  EXPECT_DOUBLE_EQ(*c.bodies[0].mass, M_PI * 0.5 * 0.05);
  EXPECT_EQ(c.joints[0].drive, JointDrive::actuated);
  EXPECT_NEAR(c.joints[0].angle.value(1.0), std::cos(1.0 - M_PI / 2), 1e-15);
  EXPECT_NEAR(c.joints[1].angle.rate(1.0), std::sin(1.0), 1e-9);
  // 2D defaults of the reference body's DOFs
  EXPECT_EQ(c.reference.dofs[0].mode, DofMode::free);
  EXPECT_EQ(c.reference.dofs[2].mode, DofMode::locked);
  EXPECT_EQ(c.reference.dofs[5].mode, DofMode::free);
  EXPECT_EQ(c.backend, "ib");
}

TEST(Case, ResolvedCaseRoundTrips) {
  const Case a = load_case(three_link, with_plugins());
  const fs::path tmp = fs::temp_directory_path() / ("fishkit_resolved_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(tmp) << resolved_yaml(a);
  const Case b = load_case(tmp, with_plugins());
  fs::remove(tmp);
  EXPECT_EQ(a.document.root, b.document.root);
  EXPECT_EQ(a.time.dt, b.time.dt);  // bit for bit
  EXPECT_EQ(a.bodies[1].inertia, b.bodies[1].inertia);
  EXPECT_EQ(a.joints[1].origin, b.joints[1].origin);
  EXPECT_EQ(a.joints[0].angle.value(0.3), b.joints[0].angle.value(0.3));
  EXPECT_EQ(a.params.entries(), b.params.entries());
}

// A mesh file named relative to the case file is named absolute in the resolved case: the run
// folder's copy is read from elsewhere (--resume, fishpost, a study's runs), and "fin.stl" there
// was looked for beside case.resolved.yaml (2026-12-24: "run/fin.stl: no such file" on --resume).
TEST(Case, AMeshFileRelativeToTheCaseIsNamedAbsoluteInTheResolvedCase) {
  const fs::path dir = fs::temp_directory_path() / ("fishkit_relative_mesh_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "case" / "meshes");
  std::ofstream(dir / "case" / "case.yaml") << "name: m\ndimension: 3\ntime: {dt: 0.1, end: 1}\nbackend: vacuum\n"
                                               "bodies: [{name: B0, density: 1000, shape: {file: {path: meshes/../meshes/cube.stl}}},\n"
                                               "         {name: B1, density: 1000, shape: {file: {path: /elsewhere/cube.stl}}}]\n"
                                               "joints: [{name: J, parent: B0, child: B1, type: fixed, origin: [1, 0, 0]}]\n"
                                               "reference: {body: B0}\n";
  const Case c = load_case(dir / "case" / "case.yaml", with_plugins());
  const std::string expected = (fs::absolute(dir) / "case" / "meshes" / "cube.stl").lexically_normal().string();
  EXPECT_EQ(c.bodies[0].shape["file"]["path"], expected);
  EXPECT_EQ(c.bodies[1].shape["file"]["path"], "/elsewhere/cube.stl");  // an absolute one as written
  EXPECT_NE(resolved_yaml(c).find("path: \"" + expected + "\""), std::string::npos) << resolved_yaml(c);
  fs::remove_all(dir);
}

// An override of a param no value uses, itself or through another param, changes nothing and is
// refused where it is written; in a resolved case every expression is evaluated, so no param is
// used there (2026-12-24: -s params.gain_dorsal=1 on fishopt's best.yaml ran the best, not Case 2).
TEST(Case, AnOverrideOfAParamNothingUsesIsRefused) {
  const std::string text = "name: m\ndimension: 2\ntime: {dt: 0.1, end: 1}\nparams: {a: 1, b: 2*a, c: 3, d: c}\n"
                           "bodies: [{name: B0, mass: b, inertia: [1, 1, 1, 0, 0, 0]}]\nreference: {body: B0}\n";
  LoadOptions o = with_plugins();
  o.overrides = {parse_override("params.a=2")};  // used through b
  EXPECT_EQ(*load_case(parse_yaml_document(text, "t.yaml"), o).bodies[0].mass, 4.0);
  o.overrides = {parse_override("params.b=5")};
  EXPECT_EQ(*load_case(parse_yaml_document(text, "t.yaml"), o).bodies[0].mass, 5.0);
  o.overrides = {parse_override("params.a=2"), parse_override("params.b=5")};  // b no longer uses a
  EXPECT_NE(error_of(text, o).find("params.a: no value of the case uses param 'a'"), std::string::npos) << error_of(text, o);
  for (const char* unused : {"params.c=1", "params.d=1"}) {
    o.overrides = {parse_override(unused)};
    const std::string message = error_of(text, o);
    EXPECT_NE(message.find(": no value of the case uses param '"), std::string::npos) << unused << ": " << message;
    EXPECT_EQ(message.rfind(std::string("<-s ") + unused + ">:1:1: params.", 0), 0u) << message;
  }
  // The resolved case: mass is 2 there, and a no longer changes it.
  const Case c = load_case(parse_yaml_document(text, "t.yaml"), with_plugins());
  o.overrides = {parse_override("params.a=2")};
  EXPECT_NE(error_of(resolved_yaml(c), o).find("has its expressions evaluated"), std::string::npos);
  o.overrides = {parse_override("bodies.B0.mass=4")};  // the value itself is what to override
  EXPECT_EQ(error_of(resolved_yaml(c), o), "");
}

TEST(Case, ImplicitCouplingsKeysBesideExplicitCouplingAreToldNotRefused) {
  const std::string text = "name: m\ndimension: 2\ntime: {dt: 0.1, end: 1}\n"
                           "bodies: [{name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}]\nreference: {body: B0}\n"
                           "coupling:\n  implicit_start: 0\n  tolerance: 1e-6\n  method: aitken\n  max_iterations: 50\n";
  const Case c = load_case(parse_yaml_document(text, "t.yaml"), with_plugins());
  ASSERT_EQ(c.notices.size(), 2u);  // max_iterations is at its default: it says nothing either way
  EXPECT_EQ(c.notices[0].format(), "t.yaml:8:3: coupling.tolerance: implicit coupling's key, unused: coupling.scheme is explicit "
                                   "with coupling.implicit_start: 0 (one exchange a step)");
  EXPECT_EQ(c.notices[1].key_path, "coupling.method");
  // The resolved case writes every key: only those off their defaults are told again.
  EXPECT_EQ(load_case(parse_yaml_document(resolved_yaml(c), "r.yaml"), with_plugins()).notices.size(), 2u);
  LoadOptions o = with_plugins();
  // Explicit coupling's first coupling.implicit_start steps (default 10) use them: nothing to tell.
  o.overrides = {parse_override("coupling.implicit_start=10")};
  EXPECT_TRUE(load_case(parse_yaml_document(text, "t.yaml"), o).notices.empty());
  // Beside implicit coupling, implicit_start (off its default) is the unused one.
  o.overrides = {parse_override("coupling.scheme=implicit")};
  const std::vector<Diagnostic> implicit = load_case(parse_yaml_document(text, "t.yaml"), o).notices;
  ASSERT_EQ(implicit.size(), 1u);
  EXPECT_EQ(implicit[0].format(), "t.yaml:7:3: coupling.implicit_start: explicit coupling's key, unused: coupling.scheme is implicit "
                                  "(every step sub-iterated)");
  EXPECT_TRUE(load_case(three_link, with_plugins()).notices.empty());
}

TEST(Case, ADofHeldUntilTheEndOrLaterIsToldSo) {
  const std::string text = "name: m\ndimension: 2\ntime: {dt: 0.1, end: 1}\n"
                           "bodies: [{name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}]\n"
                           "reference: {body: B0, dofs: {x: {held_until: 0.5}, yaw: {held_until: 1}}}\n";
  const Case c = load_case(parse_yaml_document(text, "t.yaml"), with_plugins());
  ASSERT_EQ(c.notices.size(), 1u);
  EXPECT_EQ(c.notices[0].format(), "t.yaml:5:70: reference.dofs.yaw.held_until: held until 1 s, not before time.end (1 s): the DOF is held through the whole run");
  LoadOptions o = with_plugins();
  o.overrides = {parse_override("time.end=2")};
  EXPECT_TRUE(load_case(parse_yaml_document(text, "t.yaml"), o).notices.empty());
}

TEST(Case, OverridesApplyBeforeParamsAndValidation) {
  LoadOptions o = with_plugins();
  o.overrides = {parse_override("params.T=1"), parse_override("time.end=3*T")};
  const Case c = load_case(three_link, o);
  EXPECT_DOUBLE_EQ(c.time.dt, 1.0 / 500);  // dt: T/500 follows the overridden param
  EXPECT_DOUBLE_EQ(c.time.end, 3.0);
  o.overrides = {parse_override("time.dt=-1")};
  EXPECT_THROW(load_case(three_link, o), InputError);
}

TEST(Case, OverrideOfAnUnknownKeyIsAnError) {
  LoadOptions o = with_plugins();
  o.overrides = {parse_override("time.dtt=1")};
  try {
    load_case(three_link, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "<-s time.dtt=1>:1:1: time.dtt: unknown key 'dtt' in 'time' (did you mean 'dt'?)");
  }
  o.overrides = {parse_override("params.Tt=2")};  // params is a free map: the key must exist
  try {
    load_case(three_link, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist in the case"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'T'?"), std::string::npos) << e.what();
  }
  o.overrides = {parse_override("time.period=2")};   // a key the schema defines may be added
  EXPECT_NO_THROW(load_case(parse_yaml_document(minimal, "m.yaml"), o));
}

TEST(Case, DefaultsAreFilledIn) {
  const Case c = load_case(parse_yaml_document(minimal, "m.yaml"), with_plugins());
  EXPECT_EQ(c.fluid.density, 1000);
  EXPECT_EQ(c.coupling.scheme, "explicit");
  EXPECT_EQ(c.output.checkpoint_every, 1000);
  EXPECT_TRUE(c.document.root["backends"].contains("vacuum"));
  EXPECT_EQ(c.document.root["reference"]["dofs"]["pitch"], "locked");
}

TEST(Case, AnInertiaTensorMustBeAMassDistributions) {
  // Positive semi-definite (every principal minor, not the leading ones alone), and in 3D its
  // principal moments obey the triangle inequality; a 2D body is a prism per metre of depth, so
  // [0, 0, Izz] (all the planar dynamics uses) is accepted there. The messages' locations are
  // the bad cases' (tests/cases/bad/inertia_*).
  auto with = [](const std::string& dimension, const std::string& inertia) {
    std::string t = minimal;
    t.replace(t.find("dimension: 2"), 12, "dimension: " + dimension);
    t.replace(t.find("[1, 1, 1, 0, 0, 0]"), 18, inertia);
    return error_of(t);
  };
  EXPECT_EQ(with("2", "[0, 0, 1, 0, 0, 0]"), "");
  EXPECT_NE(with("3", "[0, 0, 1, 0, 0, 0]").find("largest principal moment"), std::string::npos);
  EXPECT_EQ(with("3", "[1, 1, 2, 0, 0, 0]"), "");  // a lamina in the xy plane: Izz = Ixx + Iyy
  EXPECT_NE(with("3", "[1, 1, 2.01, 0, 0, 0]").find("largest principal moment"), std::string::npos);
  // a rod along (1, 1, 0) / sqrt 2: principal moments 0, 1, 1, off the axes
  EXPECT_EQ(with("3", "[0.5, 0.5, 1, -0.5, 0, 0]"), "");
  EXPECT_NE(with("3", "[0.5, 0.5, 1, -0.6, 0, 0]").find("positive semi-definite"), std::string::npos);
  EXPECT_NE(with("2", "[0, 1, 1, 0, 0, 2]").find("positive semi-definite"), std::string::npos);
}

TEST(Case, ATimeLawThatIsNotFiniteInTheRunIsRefusedWhereItIsWritten) {
  // Sampled at 257 instants over 0 to time.end (1 s here), value, rate and acceleration (the
  // motion's differences over t +- 2 h, h = 1e-3 of the period, 1 s without one).
  auto with = [](const std::string& law) {
    std::string t = minimal;
    t.replace(t.find("reference: {body: B0}"), 21, "reference: {body: B0, dofs: {x: {prescribed: \"" + law + "\"}}}");
    return error_of(t);
  };
  EXPECT_EQ(with("0.1*sin(t)"), "");
  EXPECT_EQ(with("0.1*sqrt(t + 0.01)"), "");
  // sqrt(t) is finite from 0, but its rate at t = 0 reaches t = -2 h
  EXPECT_EQ(with("0.1*sqrt(t)"), "t.yaml:5:46: reference.dofs.x.prescribed: '0.1*sqrt(t)': its rate (a difference over t +- 2 h) is "
                                 "not a number (NaN) at t = 0 s (h = 0.001 s); the motion needs all three finite over the run, "
                                 "0 to time.end");
  EXPECT_NE(with("1/(t - 0.5)").find("'1/(t - 0.5)': its value is inf at t = 0.5 s"), std::string::npos) << with("1/(t - 0.5)");
}

TEST(Case, BackendChoice) {
  LoadOptions o = with_plugins();
  o.backend = "nothere";
  const std::string msg = error_of(minimal, o);
  EXPECT_NE(msg.find("unknown backend 'nothere'; available: analytic, hydro, ib, vacuum"), std::string::npos) << msg;
  // Without any plugin there is nothing to choose from.
  EXPECT_NE(error_of(minimal, LoadOptions{}).find("available: (none found)"), std::string::npos);
}

// A backend whose plugin was found but refused (LoadOptions::refused_backends, from
// Registry::refusals): a case naming it, by its backend key or by a section of backends, is told
// why, where it names it, not "unknown backend" or "unknown key".
TEST(Case, ARefusedBackendIsReportedWithWhyItWasRefused) {
  LoadOptions o = with_plugins();
  o.refused_backends["old"] = "backend 'old' (/p/fishkit_old.so) was refused: built for ABI 1";
  std::string msg = error_of(std::string(minimal) + "backend: old\n", o);
  EXPECT_EQ(msg, "t.yaml:6:10: backend: backend 'old' (/p/fishkit_old.so) was refused: built for ABI 1") << msg;
  msg = error_of(std::string(minimal) + "backends:\n  old: {cells: 3}\n", o);
  EXPECT_EQ(msg, "t.yaml:7:3: backends.old: backend 'old' (/p/fishkit_old.so) was refused: built for ABI 1") << msg;
  // Without the refusal the same section is an unknown key.
  msg = error_of(std::string(minimal) + "backends:\n  old: {cells: 3}\n");
  EXPECT_NE(msg.find("t.yaml:7:3: backends.old: unknown key 'old'"), std::string::npos) << msg;
}

// A backend whose section the case lacks: the keys it requires are reported where it was chosen
// (the backend: line, or --backend), not at the top of the file.
TEST(Case, AMissingBackendSectionIsReportedWhereTheBackendWasChosen) {
  const std::string with_ib = std::string(minimal) + "backend: ib\n";
  std::string msg = error_of(with_ib);
  EXPECT_NE(msg.find("t.yaml:6:10: backends.ib.cells: required key is missing"), std::string::npos) << msg;
  LoadOptions o = with_plugins();
  o.backend = "ib";
  msg = error_of(minimal, o);
  EXPECT_NE(msg.find("<--backend>:1:1: backends.ib.cells: required key is missing"), std::string::npos) << msg;
}

TEST(Case, TimeFunctionLawMapping) {
  const std::string text = std::string(minimal) +
      "joints: []\n";
  EXPECT_EQ(error_of(text), "");
  const std::string two =
      "name: m\ndimension: 3\ntime: {dt: 0.1, end: 1, period: 0.5}\nparams: {w: 4*pi}\n"
      "bodies: [{name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}, {name: B1, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}]\n"
      "joints: [{name: J, parent: B0, child: B1, actuated: {angle: {law: sine, amplitude: 0.5, omega: w}}}]\n"
      "reference: {body: B0, dofs: {x: {prescribed: '0.02*sin(w*t)'}}}\n";
  const Case c = load_case(parse_yaml_document(two, "two.yaml"), with_plugins());
  EXPECT_EQ(c.joints[0].angle.law(), TimeFunction::Law::sine);
  EXPECT_DOUBLE_EQ(c.joints[0].angle.rate(0.0), 0.5 * 4 * M_PI);
  EXPECT_EQ(c.reference.dofs[0].mode, DofMode::prescribed);
  EXPECT_DOUBLE_EQ(c.reference.dofs[0].motion.step(), 0.5e-3);  // derivative step from time.period
  EXPECT_NEAR(c.reference.dofs[0].motion.rate(0.0), 0.02 * 4 * M_PI, 1e-9);
}

// A fin-ray law may be a formula of theta (DESIGN: time functions of t, and theta for fin rays);
// t is refused there (the law's time dependence is its sine), as is a formula that is not finite
// on the fin's rays; a constant one is read as its number.
TEST(Case, AFinRayLawMayBeAFormulaOfTheta) {
  const std::string fin =
      "name: f\ndimension: 3\ntime: {dt: 0.01, end: 1}\nparams: {A: 0.3}\n"
      "bodies:\n  - name: fin\n    areal_density: 1\n"
      "    shape: {fin: {root: [0, 0.01], angles: [-0.5, 0.5], length: 0.02}}\n"
      "    deformation: {fin_rays: {amplitude: AMPLITUDE, phase: PHASE, omega: 6}}\n"
      "reference: {body: fin}\n";
  const auto with = [&](const std::string& amplitude, const std::string& phase) {
    std::string t = fin;
    t.replace(t.find("AMPLITUDE"), 9, amplitude);
    t.replace(t.find("PHASE"), 5, phase);
    return t;
  };
  const Case c = load_case(parse_yaml_document(with("'A + 0.1*cos(4*theta)'", "'A'"), "f.yaml"), with_plugins());
  ASSERT_TRUE(c.bodies[0].deformation);
  const auto& d = *c.bodies[0].deformation;
  ASSERT_TRUE(d.amplitude.formula);
  const double theta = 0.25;
  EXPECT_DOUBLE_EQ((*d.amplitude.formula)(std::span<const double>(&theta, 1)), 0.3 + 0.1 * std::cos(1.0));
  EXPECT_FALSE(d.phase.formula);  // a constant: read as the number
  EXPECT_EQ(d.phase.coefficients, std::vector<double>{0.3});
  EXPECT_EQ(error_of(with("'A*sin(t)'", "0")),
            "t.yaml:9:48: bodies.0.deformation.fin_rays.amplitude: in expression 'A*sin(t)' at position 7: unknown "
            "name 't' (variables: theta; constants: pi and the params)");
  EXPECT_EQ(error_of(with("0.2", "'1/theta'")),
            "t.yaml:9:53: bodies.0.deformation.fin_rays.phase: '1/theta' is inf at theta = 0 rad, on the fin's rays "
            "(-0.5 to 0.5 rad)");
  EXPECT_EQ(error_of(with("'sqrt(theta)'", "0")),
            "t.yaml:9:41: bodies.0.deformation.fin_rays.amplitude: 'sqrt(theta)' is not a number (NaN) at theta = "
            "-0.5 rad, on the fin's rays (-0.5 to 0.5 rad)");
  // A shape's profile is not a function of time either (it was evaluated at t = 0).
  std::string grows = with("0.2", "0");
  grows.replace(grows.find("length: 0.02"), 12, "length: '0.02*(1 + t)'");
  EXPECT_NE(error_of(grows).find("bodies.0.shape.fin.length: in expression '0.02*(1 + t)' at position 11: unknown name 't'"),
            std::string::npos)
      << error_of(grows);
}

// {held_until: t} keeps a DOF free but held until t (an expression of params); the time must be
// positive, and a 2D case's out-of-plane DOFs stay locked.
TEST(Case, HeldUntilHoldsAFreeDof) {
  const std::string held = "name: m\ndimension: 2\ntime: {dt: 0.1, end: 1}\nparams: {T: 1.2}\n"
                           "bodies: [{name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}]\n"
                           "reference: {body: B0, dofs: {x: {held_until: T}, yaw: {held_until: 0.5}}}\n";
  const Case c = load_case(parse_yaml_document(held, "h.yaml"), with_plugins());
  EXPECT_EQ(c.reference.dofs[0].mode, DofMode::free);
  EXPECT_DOUBLE_EQ(c.reference.dofs[0].held_until, 1.2);
  EXPECT_DOUBLE_EQ(c.reference.dofs[5].held_until, 0.5);
  EXPECT_EQ(c.reference.dofs[1].held_until, 0);
  std::string bad = held;
  bad.replace(bad.find("held_until: 0.5"), 15, "held_until: 0");
  EXPECT_NE(error_of(bad).find("reference.dofs.yaw.held_until: expected a time > 0"), std::string::npos) << error_of(bad);
  bad = held;
  bad.replace(bad.find("yaw: {held_until: 0.5}"), 22, "roll: {held_until: 0.5}");
  EXPECT_NE(error_of(bad).find("roll must be locked"), std::string::npos) << error_of(bad);
  bad = held;
  bad.replace(bad.find("{held_until: T}"), 15, "{held_until: T, prescribed: t}");
  EXPECT_NE(error_of(bad).find("reference.dofs.x"), std::string::npos) << error_of(bad);
}
