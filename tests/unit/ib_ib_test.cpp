// The ib backend through the plugin contract (plugins/ib/ib.cpp): loads of bodies at rest and
// accelerated, trial steps repeated, checkpoint and restart bit for bit, the fields files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "file_bytes.hpp"
#include "fish/backend/loader.hpp"
#include "fish/post/image_data.hpp"
#include "temp_path.hpp"

namespace fs = std::filesystem;
using fish::backend::ModelDescription;

namespace {

const fish::backend::Plugin& ib_plugin() {
  static const fish::backend::Registry registry = fish::backend::Registry::discover(fish::backend::plugin_search_path({}));
  return registry.get("ib");
}

// A neutrally buoyant circle of radius r (2D, n sides) or a UV sphere (3D).
ModelDescription ball(int dimension, double r, double rho = 1000, double nu = 1e-6) {
  ModelDescription d;
  d.dimension = dimension;
  d.fluid_density = rho;
  d.fluid_viscosity = nu;
  ModelDescription::Body b;
  b.name = "ball";
  if (dimension == 2) {
    const int n = 128;
    for (int i = 0; i < n; ++i) {
      b.vertices.insert(b.vertices.end(), {r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), 0});
      b.elements.insert(b.elements.end(), {i, (i + 1) % n});
    }
    b.mass = rho * M_PI * r * r;
    b.inertia[0] = b.inertia[4] = b.mass * r * r / 4, b.inertia[8] = b.mass * r * r / 2;
  } else {
    const int rings = 12, segments = 24;
    b.vertices.insert(b.vertices.end(), {0, 0, r});
    for (int i = 1; i < rings; ++i)
      for (int j = 0; j < segments; ++j) {
        const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
        b.vertices.insert(b.vertices.end(), {r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)});
      }
    b.vertices.insert(b.vertices.end(), {0, 0, -r});
    const auto at = [&](int i, int j) { return static_cast<int64_t>(1 + (i - 1) * segments + (j % segments)); };
    const int64_t south = static_cast<int64_t>(b.vertices.size() / 3 - 1);
    for (int j = 0; j < segments; ++j) b.elements.insert(b.elements.end(), {0, at(1, j), at(1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i)
      for (int j = 0; j < segments; ++j) {
        b.elements.insert(b.elements.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        b.elements.insert(b.elements.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    for (int j = 0; j < segments; ++j) b.elements.insert(b.elements.end(), {at(rings - 1, j), south, at(rings - 1, j + 1)});
    b.mass = rho * 4.0 / 3.0 * M_PI * r * r * r;
    b.inertia[0] = b.inertia[4] = b.inertia[8] = 0.4 * b.mass * r * r;
  }
  d.bodies.push_back(b);
  return d;
}

fish_body_motion at(double x, double y, double z, double vx = 0, double vy = 0) {
  fish_body_motion m{};
  m.position[0] = x, m.position[1] = y, m.position[2] = z;
  m.orientation[0] = 1;
  m.linear_velocity[0] = vx, m.linear_velocity[1] = vy;
  return m;
}

nlohmann::json config(int n, double h, nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json c = {{"cells", {n, n}}, {"cell_size", h}, {"boundaries", {{"x", {"slip", "slip"}}, {"y", {"slip", "slip"}}}}};
  c.update(extra);
  return c;
}

std::string bytes(const fs::path& f) { return fish::test::file_bytes(f); }

}  // namespace

TEST(IbBackend, ABodyAtRestInStillWaterFeelsNothing) {
  fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.2));
  std::vector<fish_wrench> loads;
  ib.solve(0, 0, {at(0.5, 0.5, 0)}, loads);
  ib.accept();
  for (int s = 0; s < 3; ++s) {
    ib.solve(0.01 * s, 0.01, {at(0.5, 0.5, 0)}, loads);
    ib.accept();
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(loads[0].force[i], 0.0);
      EXPECT_EQ(loads[0].moment[i], 0.0);
    }
  }
}

// A cylinder of radius R = 0.05 in a 0.8 m box of n^2 cells, accelerated from rest at a = 1 for
// five steps: F / (rho pi R^2 a), its y force checked to vanish on the way.
double added_mass_ratio(int n, const nlohmann::json& extra) {
  const double R = 0.05, a = 1, rho = 1000;
  fish::backend::Instance ib(ib_plugin(), config(n, 0.8 / n, extra), ball(2, R, rho));
  std::vector<fish_wrench> loads;
  ib.solve(0, 0, {at(0.4, 0.4, 0)}, loads);
  ib.accept();
  const double dt = 0.002;
  for (int s = 1; s <= 5; ++s) {
    const double t = s * dt;
    ib.solve(t - dt, dt, {at(0.4 + 0.5 * a * t * t, 0.4, 0, a * t)}, loads);
    ib.accept();
  }
  EXPECT_NEAR(loads[0].force[1], 0, 1e-6 * std::abs(loads[0].force[0]));
  const double ratio = -loads[0].force[0] / (rho * M_PI * R * R * a);
  std::printf("%s, R / h = %d: F / (rho pi R^2 a) = %.4f\n", extra.dump().c_str(), static_cast<int>(R * n / 0.8), ratio);
  return ratio;
}

// A cylinder accelerated from rest in (nearly) inviscid fluid feels its added mass,
// F = -rho pi R^2 a (potential flow, Lamb, Hydrodynamics sec. 72; the slip walls 8 R away add
// about 1 %). The immersion's smoothing makes the body act a little larger (zeroth-order BDIM:
// first order in h): measured F / (rho pi R^2 a) = 1.21 at R = 8 h and 1.11 at R = 16 h; with
// the first-moment term (bdim_order 1) 1.14 and 1.08. The test asks for the error to fall by at
// least 1.6 under refinement, to stay below 25 %, and for order 1 to beat order 0 on both grids.
TEST(IbBackend, AnAcceleratedCylinderFeelsItsAddedMass) {
  std::array<std::vector<double>, 2> error;
  for (int order : {0, 1})
    for (int n : {128, 256}) {
      const double ratio = added_mass_ratio(n, {{"bdim_order", order}});
      EXPECT_GT(ratio, 1.0);
      EXPECT_LT(ratio, 1.25);
      error[static_cast<std::size_t>(order)].push_back(ratio - 1);
    }
  for (const auto& e : error) EXPECT_GT(e[0] / e[1], 1.6);
  EXPECT_LT(error[1][0], error[0][0]);
  EXPECT_LT(error[1][1], error[0][1]);
}

// The same with the weighted projection (projection: weighted, div((1 - chi) grad phi) = div u*):
// the pressure's impulse on the body now comes through the projection (Bodies::absorb), so this
// checks that accounting: a missing or doubled term would leave an error that does not shrink
// with h. Potential flow's ratio is 1 (+1 % for the walls); measured 1.269 at R = 8 h and 1.148 at
// 16 h (the band's half-open faces block the potential flow too: more added mass than plain's
// 1.21 and 1.11), so the test asks for first-order convergence (the error falls by at least 1.6)
// and an error below 30 %.
TEST(IbBackend, TheWeightedProjectionGivesTheAddedMassToo) {
  std::vector<double> error;
  for (int n : {128, 256}) {
    const double ratio = added_mass_ratio(n, {{"projection", "weighted"}});
    EXPECT_GT(ratio, 1.0);
    EXPECT_LT(ratio, 1.3);
    error.push_back(ratio - 1);
  }
  EXPECT_GT(error[0] / error[1], 1.6);
}

// Checkpoint after some steps, restore into a fresh instance, step both: the same loads and the
// same field bytes (a 2D cylinder in a channel with an inlet and an outlet, and a 3D sphere). So
// too from the checkpoint before the first step (the stream already leaving by the outlet).
// Output and checkpoints are of the accepted state: refused while a trial is pending.
TEST(IbBackend, ARestartIsBitForBit) {
  const fs::path dir = fish::test::temp_path("ib_restart");
  fs::remove_all(dir);
  fs::create_directories(dir / "a"), fs::create_directories(dir / "b");
  for (int dimension : {2, 3}) {
    nlohmann::json c = dimension == 2 ? nlohmann::json{{"cells", {48, 24}}, {"cell_size", 1.0 / 24}, {"current", {1, 0, 0}},
                                                       {"boundaries", {{"x", {"inlet", "outlet"}}, {"y", {"wall", "wall"}}}}}
                                      : nlohmann::json{{"cells", {24, 16, 16}}, {"cell_size", 1.0 / 16}, {"current", {1, 0, 0}}};
    const ModelDescription d = ball(dimension, 0.2, 1000, 1e-3);
    fish::backend::Instance a(ib_plugin(), c, d), b(ib_plugin(), c, d);
    std::vector<fish_wrench> la, lb;
    const auto motion = [](double t) { return at(0.5 + 0.1 * t, 0.5, 0.5, 0.1, 0.05 * std::cos(t)); };
    a.solve(0, 0, {motion(0)}, la);
    a.accept();
    a.save(dir / "checkpoint0");
    fish::backend::Instance z(ib_plugin(), c, d);
    z.load(dir / "checkpoint0");
    std::vector<fish_wrench> lz;
    for (int s = 0; s < 4; ++s) {
      a.solve(0.02 * s, 0.02, {motion(0.02 * (s + 1))}, la);
      EXPECT_THROW(a.save(dir / "pending"), fish::backend::BackendError);
      EXPECT_THROW(a.write_fields(dir / "a", 99), fish::backend::BackendError);
      z.solve(0.02 * s, 0.02, {motion(0.02 * (s + 1))}, lz);
      a.accept(), z.accept();
      for (int i = 0; i < 3; ++i) EXPECT_EQ(la[0].force[i], lz[0].force[i]) << dimension << "D step " << s << " from step 0";
    }
    a.save(dir / "checkpoint");
    b.load(dir / "checkpoint");
    for (int s = 4; s < 7; ++s) {
      a.solve(0.02 * s, 0.02, {motion(0.02 * (s + 1))}, la);
      // A trial repeated (implicit coupling) gives the same loads.
      std::vector<fish_wrench> again;
      a.solve(0.02 * s, 0.02, {motion(0.02 * (s + 1))}, again);
      b.solve(0.02 * s, 0.02, {motion(0.02 * (s + 1))}, lb);
      a.accept(), b.accept();
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(la[0].force[i], lb[0].force[i]) << dimension << "D step " << s;
        EXPECT_EQ(la[0].moment[i], lb[0].moment[i]);
        EXPECT_EQ(la[0].force[i], again[0].force[i]);
      }
    }
    EXPECT_NE(la[0].force[0], 0.0);
    a.write_fields(dir / "a", 7), b.write_fields(dir / "b", 7);
    EXPECT_EQ(bytes(dir / "a" / "ib_000007.vti"), bytes(dir / "b" / "ib_000007.vti")) << dimension << "D";
    // The fields read back: the mask is 1 at the body's centre and 0 far from it; 3D has Q.
    const auto fields = fish::post::read_vti(dir / "a" / "ib_000007.vti");
    for (const char* name : {"velocity", "pressure", "vorticity", "mask"}) EXPECT_TRUE(fields.count(name)) << name;
    EXPECT_EQ(fields.count("q_criterion"), dimension == 3 ? 1u : 0u);
    const auto& mask = fields.at("mask");
    const auto sample = [&](double x, double y, double z) {
      const int i = static_cast<int>(std::lround((x - mask.origin[0]) / mask.spacing[0]));
      const int j = static_cast<int>(std::lround((y - mask.origin[1]) / mask.spacing[1]));
      const int k = dimension == 3 ? static_cast<int>(std::lround((z - mask.origin[2]) / mask.spacing[2])) : 0;
      return mask.values[static_cast<std::size_t>(i + mask.size[0] * (j + mask.size[1] * k))];
    };
    EXPECT_EQ(sample(0.514, 0.5, 0.5), 1.0);
    EXPECT_EQ(sample(1.5, 0.1, 0.1), 0.0);
  }
  // A checkpoint of another grid is refused.
  fish::backend::Instance other(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.2));
  EXPECT_THROW(other.load(dir / "checkpoint"), fish::backend::BackendError);
  fs::remove_all(dir);
}

// Each body's power into the fluid (ib_NNNNNN.csv beside the fields): a plate (an open surface,
// a fin's kind of body: every face it covers lies in its band, where a deforming body's velocity
// comes from its vertices) towed broadside at U from rest through still fluid, once as a rigid
// body and once as a deforming one whose frame stays at rest while its vertices move at U. The
// grid sees the same body, so the power is the same to round-off at every step; all of it is the
// deforming body's deformation power, none of the rigid one's. It is the drag's work -F_x U: the
// load also carries the occupied fluid's momentum change, which the power leaves in and which
// swings by about 10 % as the plate crosses a cell (h = 15.6 U dt here), so the two are compared
// over the 31 steps in which it crosses two cells, within 1 % (measured: 0.02 %).
TEST(IbBackend, EachBodysPowerIntoTheFluidAndItsDeformationsPart) {
  const fs::path dir = fish::test::temp_path("ib_power");
  fs::remove_all(dir);
  const double U = 0.02, dt = 0.05, r = 0.1;
  const int steps = 40, crossing = 31;  // 31 U dt = 1.98 h
  std::map<bool, std::vector<std::array<double, 2>>> power;
  double drag_work = 0;
  for (const bool deforming : {false, true}) {
    ModelDescription d = ball(2, r, 1000, 1e-4);
    auto& plate = d.bodies[0];
    plate.name = "plate", plate.deforming = deforming;
    plate.vertices.clear(), plate.elements.clear();
    for (int i = 0; i <= 40; ++i) plate.vertices.insert(plate.vertices.end(), {0, r * (i / 20.0 - 1), 0});
    for (int i = 0; i < 40; ++i) plate.elements.insert(plate.elements.end(), {i, i + 1});
    fish::backend::Instance ib(ib_plugin(), config(64, 1.0 / 64), d);
    std::vector<double> vertices(plate.vertices.size()), velocities(vertices.size(), 0.0);
    for (std::size_t i = 0; i < velocities.size(); i += 3) velocities[i] = U;
    const auto motion = [&](double t) {
      fish_body_motion m = deforming ? at(0.3, 0.5, 0) : at(0.3 + U * t, 0.5, 0, U);
      if (deforming) {
        for (std::size_t i = 0; i < vertices.size(); i += 3)
          vertices[i] = plate.vertices[i] + 0.3 + U * t, vertices[i + 1] = plate.vertices[i + 1] + 0.5, vertices[i + 2] = 0;
        m.vertex_positions = vertices.data(), m.vertex_velocities = velocities.data();
      }
      return m;
    };
    const fs::path out = dir / (deforming ? "deforming" : "rigid");
    fs::create_directories(out);
    std::vector<fish_wrench> loads;
    ib.solve(0, 0, {motion(0)}, loads);
    ib.accept();
    for (int s = 0; s < steps; ++s) {
      ib.solve(s * dt, dt, {motion((s + 1) * dt)}, loads);
      ib.accept();
      ib.write_fields(out, s);
      std::ifstream in(out / ("ib_" + std::string(6 - std::to_string(s).size(), '0') + std::to_string(s) + ".csv"));
      std::string header, row, name, p, q;
      std::getline(in, header), std::getline(in, row);
      ASSERT_EQ(header, "body,power,deformation_power");
      std::istringstream fields(row);
      std::getline(fields, name, ','), std::getline(fields, p, ','), std::getline(fields, q);
      ASSERT_EQ(name, "plate");
      power[deforming].push_back({std::stod(p), std::stod(q)});
      if (!deforming && s >= steps - crossing) drag_work += -loads[0].force[0] * U / crossing;
    }
  }
  double mean = 0;
  for (int s = 0; s < steps; ++s) {
    const auto &rigid = power[false][s], &deforming = power[true][s];
    EXPECT_GT(rigid[0], 0.0);
    EXPECT_EQ(rigid[1], 0.0);
    EXPECT_NEAR(deforming[0], rigid[0], 1e-9 * rigid[0]) << "step " << s;
    EXPECT_NEAR(deforming[1], deforming[0], 1e-12 * rigid[0]) << "step " << s;
    if (s >= steps - crossing) mean += rigid[0] / crossing;
  }
  EXPECT_NEAR(mean, drag_work, 0.01 * drag_work) << "mean power " << mean << ", mean -F_x U " << drag_work;
  fs::remove_all(dir);
}

TEST(IbBackend, ABadGridIsRefusedWithItsReason) {
  try {
    fish::backend::Instance ib(ib_plugin(), {{"cells", {16, 16, 16}}, {"cell_size", 0.1}}, ball(2, 0.2));
    FAIL() << "accepted three counts for a 2D case";
  } catch (const fish::backend::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("cells: 3 counts for a 2D case"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fish::backend::Instance(ib_plugin(), {{"cells", {16, 16}}, {"cell_size", 0.1}, {"boundaries", {{"x", {"periodic", "wall"}}}}}, ball(2, 0.2)),
               fish::backend::BackendError);
}

// A grid too large for the machine is refused before it is allocated, with the memory it needs
// (not std::bad_alloc, nor a run the kernel stops once its pages are touched): 10^5 x 10^5 cells
// at the floor of bytes a cell each solver and projection need (ib.cpp: 170 plain with the
// multigrid, 150 with fft, which builds no multigrid, 250 weighted). The default (auto) is fft
// with the plain projection and the multigrid with the weighted one.
TEST(IbBackend, AGridTooLargeForTheMachineIsRefused) {
  for (const auto& [config, need] : std::vector<std::pair<nlohmann::json, std::string>>{
           {nlohmann::json::object(), "1.4 TiB of memory (about 150 bytes a cell)"},
           {{{"pressure_solver", "multigrid"}}, "1.5 TiB of memory (about 170 bytes a cell)"},
           {{{"pressure_solver", "fft"}}, "1.4 TiB of memory (about 150 bytes a cell)"},
           {{{"projection", "weighted"}}, "2.3 TiB of memory (about 250 bytes a cell)"},
           {{{"projection", "weighted"}, {"pressure_solver", "multigrid"}}, "2.3 TiB of memory (about 250 bytes a cell)"}}) {
    nlohmann::json c = {{"cells", {100000, 100000}}, {"cell_size", 1e-3}};
    c.update(config);
    try {
      fish::backend::Instance ib(ib_plugin(), c, ball(2, 0.2));
      FAIL() << "accepted 1e10 cells with " << config.dump();
    } catch (const fish::backend::BackendError& e) {
      EXPECT_NE(std::string(e.what()).find("cells: 100000 x 100000 cells need at least " + need), std::string::npos) << e.what();
    }
  }
}

// A checkpoint of format 1 (no potentials two steps back) is refused as such, not read as this
// one's state; one of format 2 (no counts of what the run warned of) is read; a torn one is
// refused as not a checkpoint.
TEST(IbBackend, ACheckpointOfAnotherFormatIsRefused) {
  const fs::path dir = fish::test::temp_path("ib_format");
  fs::remove_all(dir);
  fs::create_directories(dir);
  fish::backend::Instance a(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.2));
  std::vector<fish_wrench> loads;
  a.solve(0, 0, {at(0.5, 0.5, 0)}, loads);
  a.accept();
  a.save(dir / "now");
  std::string text = bytes(dir / "now");
  ASSERT_EQ(text.rfind("fishkit-ib 3 2 32 32 ", 0), 0u) << text.substr(0, 40);
  a.load(dir / "now");  // its own reads back
  // Format 2: the same but for the last 3 doubles (the two counts and the one body's cut).
  std::ofstream(dir / "two", std::ios::binary) << "fishkit-ib 2" << text.substr(12, text.size() - 12 - 3 * sizeof(double));
  a.load(dir / "two");
  std::ofstream(dir / "old", std::ios::binary) << "fishkit-ib 1" << text.substr(12);
  try {
    a.load(dir / "old");
    FAIL() << "read a format 1 checkpoint";
  } catch (const fish::backend::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("an ib checkpoint of another format (fishkit-ib 1; this fishkit reads formats 2 to 3"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "torn", std::ios::binary) << text.substr(0, text.size() / 2);
  try {
    a.load(dir / "torn");
    FAIL() << "read a torn checkpoint";
  } catch (const fish::backend::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("not an ib checkpoint of this grid and model (or truncated)"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A body placed (or moved) wholly off the grid would feel no fluid at all: refused, naming it.
TEST(IbBackend, ABodyOffTheGridIsRefused) {
  fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.2));
  std::vector<fish_wrench> loads;
  try {
    ib.solve(0, 0, {at(3, 0.5, 0)}, loads);
    FAIL() << "accepted a body 2 m off a 1 m grid";
  } catch (const fish::backend::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("lies wholly outside the grid (x 0 to 1, y 0 to 1) at t = 0"), std::string::npos) << e.what();
  }
  fish::backend::Instance moving(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.2));
  moving.solve(0, 0, {at(0.5, 0.5, 0)}, loads);
  moving.accept();
  EXPECT_THROW(moving.solve(0, 0.01, {at(-1, 0.5, 0)}, loads), fish::backend::BackendError);
}

// A body whose immersion reaches past an inlet, an outlet or a periodic end is refused, naming
// the end and the body's span with the band (h = 1/32 here: eps = h); a wall may cut one.
TEST(IbBackend, ABodyReachingPastAnInletAnOutletOrAPeriodicEndIsRefused) {
  const nlohmann::json channel = {{"boundaries", {{"x", {"inlet", "outlet"}}, {"y", {"slip", "slip"}}}}};
  const nlohmann::json periodic = {{"boundaries", {{"x", {"slip", "slip"}}, {"y", {"periodic", "periodic"}}}}};
  std::vector<fish_wrench> loads;
  auto refusal = [&](const nlohmann::json& extra, const fish_body_motion& m) -> std::string {
    fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32, extra), ball(2, 0.2));
    try {
      ib.solve(0, 0, {m}, loads);
    } catch (const fish::backend::BackendError& e) {
      return e.what();
    }
    return "";
  };
  // The circle (radius 0.2, a 128-gon) at x = 0.85 spans x 0.65 to 1.05 before the band.
  EXPECT_NE(refusal(channel, at(0.85, 0.5, 0)).find("body ball reaches past the outlet at x = 1 at t = 0 (with the immersion's band "
                                                    "of 0.03125 m it spans x 0.61875 to 1.08125)"),
            std::string::npos);
  EXPECT_NE(refusal(channel, at(0.15, 0.5, 0)).find("reaches past the inlet at x = 0"), std::string::npos);
  EXPECT_EQ(refusal(channel, at(0.75, 0.5, 0)), "");  // 0.95 + eps = 0.98: inside
  EXPECT_NE(refusal(periodic, at(0.5, 0.1, 0)).find("reaches past the periodic end at y = 0"), std::string::npos);
  EXPECT_EQ(refusal(channel, at(0.5, 0.1, 0)), "");  // cut by the slip wall at y = 0
  // Moved there in a step: refused at the step's end.
  fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32, channel), ball(2, 0.2));
  ib.solve(0, 0, {at(0.5, 0.5, 0)}, loads);
  ib.accept();
  try {
    ib.solve(0, 0.01, {at(0.9, 0.5, 0)}, loads);
    FAIL() << "accepted a body across the outlet";
  } catch (const fish::backend::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("reaches past the outlet at x = 1 at t = 0.01"), std::string::npos) << e.what();
  }
}

// The coupling's added-mass estimate: a circle's potential-flow added mass rho pi R^2 on both
// translations (its equivalent ellipse from the mass and moments is the circle itself), and the
// largest stable step: cfl x h / max|u| in a current.
TEST(IbBackend, AddedMassAndStableStep) {
  const double R = 0.2, rho = 1000;
  fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32, {{"current", {2, 0, 0}}, {"cfl", 0.5}}), ball(2, R, rho));
  ASSERT_TRUE(ib.has_added_mass());
  double m[36];
  ib.added_mass(0, m);
  // The model's mass and moments are the disc's exactly.
  EXPECT_NEAR(m[0], rho * M_PI * R * R, 1e-12 * rho * M_PI * R * R);
  EXPECT_NEAR(m[7], rho * M_PI * R * R, 1e-12 * rho * M_PI * R * R);
  EXPECT_NEAR(m[1], 0, 1e-9);
  std::vector<fish_wrench> loads;
  ib.solve(0, 0, {at(0.5, 0.5, 0)}, loads);
  ib.accept();
  ASSERT_TRUE(ib.has_max_dt());
  EXPECT_DOUBLE_EQ(ib.max_dt(), 0.5 * (1.0 / 32) / 2);
}

// The backend warns of deforming surfaces it immerses poorly (man fishkit-ib), through the
// contract's warnings entry, which the loader splits into lines naming the backend: a closed
// circle of radius 0.2 on cells of 1/32 (12.8 cells thick, faces deeper than 1.5 cells inside
// take its frame's velocity) meshed with 1,024 sides (edges 0.04 cells). The same circle rigid,
// or deforming with 64 sides (edges 0.14 cells) and 2.9 cells thick (its centre 1.45 cells deep,
// within the band's 1.5), warns of nothing.
TEST(IbBackend, ADeformingSurfaceItImmersesPoorlyIsWarnedOf) {
  const auto circle = [](double r, int n, bool deforming) {
    ModelDescription d = ball(2, r);
    auto& b = d.bodies[0];
    b.deforming = deforming;
    b.vertices.clear(), b.elements.clear();
    for (int i = 0; i < n; ++i) {
      b.vertices.insert(b.vertices.end(), {r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), 0});
      b.elements.insert(b.elements.end(), {i, (i + 1) % n});
    }
    return d;
  };
  fish::backend::Instance thick(ib_plugin(), config(32, 1.0 / 32), circle(0.2, 1024, true));
  const std::vector<std::string> w = thick.warnings();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "backend 'ib': body ball deforms and is 12.8 cells thick: its faces more than 1.5 cells inside take its frame's rigid "
                  "velocity, not its vertices' (man fishkit-ib)");
  EXPECT_NE(w[1].find("body ball deforms and its surface's edges average 0.0393 cells"), std::string::npos) << w[1];
  EXPECT_TRUE(thick.warnings().empty()) << "warned of again: the entry gives what is new since the last call";
  EXPECT_TRUE(fish::backend::Instance(ib_plugin(), config(32, 1.0 / 32), circle(0.2, 1024, false)).warnings().empty());
  fish::backend::Instance small(ib_plugin(), config(32, 1.0 / 32), circle(1.45 / 32, 64, true));
  const std::vector<std::string> only = small.warnings();  // but that it is 2.9 cells across (the test below)
  ASSERT_EQ(only.size(), 1u);
  EXPECT_NE(only[0].find("body ball spans 2.9 cells along its longest axis"), std::string::npos) << only[0];
}

// A body whose longest axis spans fewer than 10 cells is warned of at create (man fishkit-ib:
// ten cells per diameter is where the validation's sphere drags 6 % above its reference range): a
// circle of radius 0.1 on cells of 1/32 (6.4 cells across), and a sphere as wide on a 32^3 grid; a
// circle 10.24 cells across warns of nothing, nor does a sheet 16 cells long and under a cell thick
// (its thickness is the immersion's: at least two cells, man fishkit-ib). A body with no surface
// at all is warned of as such.
TEST(IbBackend, ABodyTheGridBarelyResolvesIsWarnedOf) {
  EXPECT_EQ(fish::backend::Instance(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.1)).warnings(),
            std::vector<std::string>{"backend 'ib': body ball spans 6.4 cells along its longest axis (0.2 m on cells of 0.0312 m): the grid "
                                     "barely resolves it, so its loads are rough (at 10 cells per diameter the validation's sphere drags 6 % "
                                     "above its reference range; man fishkit-ib); a smaller cell_size resolves it"});
  nlohmann::json cube = config(32, 1.0 / 32, {{"cells", {32, 32, 32}}});
  cube["boundaries"]["z"] = {"slip", "slip"};
  const std::vector<std::string> sphere = fish::backend::Instance(ib_plugin(), cube, ball(3, 0.1)).warnings();
  ASSERT_EQ(sphere.size(), 1u);
  EXPECT_EQ(sphere[0].rfind("backend 'ib': body ball spans 6.4 cells", 0), 0u) << sphere[0];
  EXPECT_TRUE(fish::backend::Instance(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.16)).warnings().empty());
  ModelDescription sheet = ball(2, 0.1);
  sheet.bodies[0].vertices = {-0.25, 0, 0, 0.25, 0, 0};
  sheet.bodies[0].elements = {0, 1};
  EXPECT_TRUE(fish::backend::Instance(ib_plugin(), config(32, 1.0 / 32), sheet).warnings().empty());
  // A body without a surface (a case's body given mass and inertia but no shape) is not immersed:
  // told so, once.
  ModelDescription bare = ball(2, 0.16);
  bare.bodies[0].vertices.clear(), bare.bodies[0].elements.clear();
  fish::backend::Instance unseen(ib_plugin(), config(32, 1.0 / 32), bare);
  EXPECT_EQ(unseen.warnings(), std::vector<std::string>{"backend 'ib': body ball has no surface (the case gives it no shape): the fluid "
                                                        "does not see it, and its load is zero"});
  EXPECT_TRUE(unseen.warnings().empty());
}

// A warning told at a step: the step, how its one line starts and what else it holds ("" for
// nothing more).
struct Told {
  int step;
  std::string starts, holds;
};

// A run that keeps warning of one thing (said: step -> lines) told of it twice in its steps: at
// the first such step and at the 10th (warnings that recur are told again at 10, 100, ...).
void expect_told_twice(const std::map<int, std::vector<std::string>>& said, const Told& first, const Told& again) {
  ASSERT_EQ(said.size(), 2u);
  for (const Told& t : {first, again}) {
    ASSERT_EQ(said.count(t.step), 1u) << t.step;
    ASSERT_EQ(said.at(t.step).size(), 1u) << t.step;
    const std::string& line = said.at(t.step)[0];
    EXPECT_EQ(line.rfind(t.starts, 0), 0u) << line;
    EXPECT_NE(line.find(t.holds), std::string::npos) << line;
  }
}

// The circle of ball(2, 0.1) on config(32, 1 / 32) is 6.4 cells across: creating the backend warns
// that the grid barely resolves it (the test below), before what the tests after watch for.
void expect_barely_resolved(fish::backend::Instance& ib) {
  const std::vector<std::string> w = ib.warnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("backend 'ib': body ball spans 6.4 cells along its longest axis", 0), 0u) << w[0];
}

// A step whose pressure solve stops above its tolerance is warned of (man
// fishkit-ib): at the first such step, then at the 10th, 100th, ..., never twice for one. A
// circle towed across a 32 x 32 grid with pressure_tolerance 1e-30 (no residual in double
// precision gets there) misses it at every step; with the default 1e-6 the same run warns of
// nothing.
TEST(IbBackend, APressureSolveThatMissesItsToleranceIsWarnedOf) {
  const auto run = [](double tolerance, int steps) {
    fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32, {{"pressure_tolerance", tolerance}}), ball(2, 0.1));
    expect_barely_resolved(ib);
    std::vector<fish_wrench> loads;
    ib.solve(0, 0, {at(0.5, 0.5, 0, 0.1)}, loads);
    ib.accept();
    EXPECT_TRUE(ib.warnings().empty());
    std::map<int, std::vector<std::string>> said;  // step: lines
    for (int n = 1; n <= steps; ++n) {
      const double t = (n - 1) * 0.01;
      ib.solve(t, 0.01, {at(0.5 + 0.1 * (t + 0.01), 0.5, 0, 0.1)}, loads);
      ib.solve(t, 0.01, {at(0.5 + 0.1 * (t + 0.01), 0.5, 0, 0.1)}, loads);  // a repeated trial: still one step
      ib.accept();
      if (auto w = ib.warnings(); !w.empty()) said[n] = w;
    }
    return said;
  };
  expect_told_twice(run(1e-30, 12), {1, "backend 'ib': the pressure solve at t = 0.01 s left its residual at ",
                                      " of max|div u*|, above pressure_tolerance = 1e-30 (it stops after 100 V-cycles, or sooner if it stalls): that "
                                      "step's velocity is divergence-free only to that (man fishkit-ib)"},
                    {10, "backend 'ib': the pressure solve has now missed pressure_tolerance in 10 steps (the last at t = 0.1 s, residual ", ""});
  EXPECT_TRUE(run(1e-6, 12).empty());
}

// An outlet refusing inflow of at least 1 % of the flow's fastest speed is warned of (man
// fishkit-ib), at the first such step, then at the 10th, 100th, ...: a stream of 0.5 through a
// 32 x 32 box whose inlet draws it backwards, out through the inlet and in through the outlet,
// which refuses it at every step from the second (at the first, the outlet's state is the still
// initial field's). The stream the right way round warns of nothing.
TEST(IbBackend, AnOutletThatRefusesAStrongInflowIsWarnedOf) {
  const auto run = [](double stream, int steps) {
    fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32, {{"boundaries", {{"x", {"inlet", "outlet"}}, {"y", {"slip", "slip"}}}}, {"inlet_velocity", {stream, 0}}}),
                               ball(2, 0.1));
    expect_barely_resolved(ib);
    std::vector<fish_wrench> loads;
    ib.solve(0, 0, {at(0.5, 0.5, 0)}, loads);
    ib.accept();
    EXPECT_TRUE(ib.warnings().empty());
    std::map<int, std::vector<std::string>> said;  // step: lines
    for (int n = 1; n <= steps; ++n) {
      ib.solve((n - 1) * 0.01, 0.01, {at(0.5, 0.5, 0)}, loads);
      ib.accept();
      if (auto w = ib.warnings(); !w.empty()) said[n] = w;
    }
    return said;
  };
  expect_told_twice(run(-0.5, 12), {2, "backend 'ib': the high x outlet refused inflow at t = 0.02 s: 32 outlet faces held at no flux, the fastest inflowing at 0.5",
                                     "the flow turns back there (a wake's vortex reaching the outlet, or a corner with a wall), and near the outlet it "
                                     "is the boundary condition's; a domain longer downstream moves the outlet away, and an ambient-pressure end "
                                     "(pressure) lets the flow through (man fishkit-ib)"},
                    {11, "backend 'ib': the outlets have now refused inflow of at least 1 % of the flow's fastest speed in 10 steps (the last at t = "
                         "0.11 s, the high x outlet, 0.5",
                     ""});
  EXPECT_TRUE(run(0.5, 12).empty());
}

// A resumed run goes on counting what it warns of (the checkpoint holds the counts, man
// fishkit-ib): the reversed stream of the test above checkpointed after 5 steps (4 refusing,
// the first told) and resumed in a fresh instance tells its 10th refusing step at step 11, as the
// run not stopped does, and nothing before; a wall's cut told before the checkpoint is not told
// again.
TEST(IbBackend, AResumedRunGoesOnCountingWhatItWarnsOf) {
  const fs::path dir = fish::test::temp_path("ib_warned");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const nlohmann::json c = config(32, 1.0 / 32, {{"boundaries", {{"x", {"inlet", "outlet"}}, {"y", {"slip", "slip"}}}}, {"inlet_velocity", {-0.5, 0}}});
  std::vector<fish_wrench> loads;
  {
    fish::backend::Instance ib(ib_plugin(), c, ball(2, 0.1));
    expect_barely_resolved(ib);
    ib.solve(0, 0, {at(0.5, 0.95, 0)}, loads);  // past the slip wall at y = 1: told
    ib.accept();
    ASSERT_EQ(ib.warnings().size(), 1u);
    for (int n = 1; n <= 5; ++n) {
      ib.solve((n - 1) * 0.01, 0.01, {at(0.5, 0.95, 0)}, loads);
      ib.accept();
      EXPECT_EQ(ib.warnings().size(), n == 2 ? 1u : 0u) << n;
    }
    ib.save(dir / "checkpoint");
  }
  fish::backend::Instance resumed(ib_plugin(), c, ball(2, 0.1));
  expect_barely_resolved(resumed);
  resumed.load(dir / "checkpoint");
  std::map<int, std::vector<std::string>> said;
  for (int n = 6; n <= 12; ++n) {
    resumed.solve((n - 1) * 0.01, 0.01, {at(0.5, 0.95, 0)}, loads);
    resumed.accept();
    if (auto w = resumed.warnings(); !w.empty()) said[n] = w;
  }
  ASSERT_EQ(said.size(), 1u);
  ASSERT_EQ(said.count(11), 1u);
  ASSERT_EQ(said.at(11).size(), 1u);
  EXPECT_EQ(said.at(11)[0].rfind("backend 'ib': the outlets have now refused inflow of at least 1 % of the flow's fastest speed in 10 steps", 0), 0u)
      << said.at(11)[0];
  fs::remove_all(dir);
}

// A wall may cut a body (inlets, outlets and periodic ends may not: create refuses), but a body
// whose surface reaches past one is warned of, once: a circle of radius 0.1 in the unit box of
// slip walls, placed at y = 0.95 (its surface to y = 1.05), warns at the initial placement; moved
// further, and back inside, it warns no more. One that stays inside never does.
TEST(IbBackend, ABodyAWallCutsIsWarnedOfOnce) {
  const auto run = [](double y) {
    fish::backend::Instance ib(ib_plugin(), config(32, 1.0 / 32), ball(2, 0.1));
    expect_barely_resolved(ib);
    std::vector<fish_wrench> loads;
    std::vector<std::vector<std::string>> said;
    ib.solve(0, 0, {at(0.5, y, 0)}, loads);
    ib.accept();
    said.push_back(ib.warnings());
    for (double to : {y + 0.01, 0.5}) {
      ib.solve(0, 0.01, {at(0.5, to, 0)}, loads);
      ib.accept();
      said.push_back(ib.warnings());
    }
    return said;
  };
  const auto cut = run(0.95);
  ASSERT_EQ(cut[0].size(), 1u);
  EXPECT_EQ(cut[0][0], "backend 'ib': body ball reaches past the slip wall at y = 1 at t = 0: the wall cuts it, and its loads are of the part inside");
  EXPECT_TRUE(cut[1].empty());
  EXPECT_TRUE(cut[2].empty());
  for (const auto& w : run(0.85)) EXPECT_TRUE(w.empty());
}

// A grid whose pressure multigrid stops coarsening early is warned of at create (man fishkit-ib:
// the coarsest level's conjugate gradients are serial): 90 x 90 cells halve once, to 45 x 45,
// whose solve (about 2,025 cells x 45 a V-cycle) exceeds 4 times the 8,100 finest cells; the
// warning names counts that halve further. 96 x 96 (coarsest 3 x 3) and 100 x 100 (25 x 25,
// 15,625 against 40,000) are not warned of.
// What the backend chose, in its settings (meta.json's backend.settings): auto's pressure
// solver (the transforms for the plain projection, the multigrid for the weighted one), or the
// one named; and the threads it runs on.
TEST(IbBackend, ItsSettingsNameThePressureSolverItChose) {
  const auto chosen = [](const char* projection, const char* solver) {
    auto c = config(32, 1.0 / 32);
    c["projection"] = projection;
    if (solver) c["pressure_solver"] = solver;
    return fish::backend::Instance(ib_plugin(), c, ball(2, 0.1)).settings();
  };
  EXPECT_EQ(chosen("plain", nullptr).at("pressure_solver"), "fft");
  EXPECT_EQ(chosen("weighted", nullptr).at("pressure_solver"), "multigrid");
  EXPECT_EQ(chosen("plain", "multigrid").at("pressure_solver"), "multigrid");
  EXPECT_EQ(chosen("weighted", "multigrid").at("pressure_solver"), "multigrid");
  EXPECT_EQ(chosen("plain", "fft").at("pressure_solver"), "fft");
  EXPECT_EQ(chosen("plain", nullptr).at("threads"), omp_get_max_threads());
}

TEST(IbBackend, AGridTheMultigridCoarsensPoorlyIsWarnedOf) {
  const auto multigrid = [](int n) {
    auto c = config(n, 1.0 / n);
    c["pressure_solver"] = "multigrid";
    return c;
  };
  fish::backend::Instance odd(ib_plugin(), multigrid(90), ball(2, 0.1));
  const std::vector<std::string> said = odd.warnings();
  EXPECT_EQ(said, (std::vector<std::string>{
                                "backend 'ib': cells 90 x 90: the pressure multigrid coarsens only to 45 x 45 (it halves every axis while all "
                                "are even and at least 4), and its serial solve there will take most of the run; cells that halve further, "
                                "e.g. [96, 96], coarsen to 3 x 3; or, with projection: plain, pressure_solver: auto or fft (the transforms), "
                                "which take any counts (man fishkit-ib)"}));
  for (int n : {96, 100}) EXPECT_TRUE(fish::backend::Instance(ib_plugin(), multigrid(n), ball(2, 0.1)).warnings().empty()) << n;
  // The weighted projection's default (auto) is the multigrid: warned of too.
  auto weighted = config(90, 1.0 / 90);
  weighted["projection"] = "weighted";
  EXPECT_EQ(fish::backend::Instance(ib_plugin(), weighted, ball(2, 0.1)).warnings(), said);
  // The transforms take any counts: nothing to warn of, chosen or by default (auto, plain).
  auto fft = config(90, 1.0 / 90);
  EXPECT_TRUE(fish::backend::Instance(ib_plugin(), fft, ball(2, 0.1)).warnings().empty());
  fft["pressure_solver"] = "fft";
  EXPECT_TRUE(fish::backend::Instance(ib_plugin(), fft, ball(2, 0.1)).warnings().empty());
}
