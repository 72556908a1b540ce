#include "fishmesh_lib.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "fish/case/run_files.hpp"
#include "fish/fsi/files.hpp"
#include "fish/fsi/series.hpp"
#include "fish/geometry/case_shapes.hpp"
#include "fish/geometry/check.hpp"
#include "fish/geometry/writers.hpp"
#include "fish/mbd/case_model.hpp"
#include "fish/mbd/dynamics.hpp"
#include "preview.hpp"

namespace fish::apps {

namespace fs = std::filesystem;

namespace {

const char* const description =
    "fishmesh: make each body's surface mesh and mass properties from a fishkit case.\n\n"
    "  fishmesh CASE -o DIR                write DIR/mesh/: <body>.vtp and .stl (rest shapes, body\n"
    "                                      frame), mass.csv, report.txt, preview.png\n"
    "  fishmesh --check FILE               check a mesh file (STL, OFF, PLY, OBJ): report on stdout\n"
    "  fishmesh --check FILE --repair -o OUT.stl   repair what is safe and write the result\n\n"
    "Exit status: 0 ok, 1 failure while running, 2 bad input or usage (including a mesh that\n"
    "fails its check).";

std::string number(double v) { return fsi::format_number(v); }

std::string shape_kind(const cases::Body& b) {
  if (!b.shape.is_object()) return "none";
  for (const char* k : {"ellipse", "ellipsoid", "naca", "slender", "fin", "file"})
    if (b.shape.contains(k)) return k;
  return "none";
}

// A 2D outline's quality: points, perimeter, area, edge lengths.
std::string outline_report(const geometry::Mesh& m, double area) {
  double lo = 1e300, hi = 0, perimeter = 0;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const double e = (m.vertices[(i + 1) % m.vertices.size()] - m.vertices[i]).norm();
    lo = std::min(lo, e), hi = std::max(hi, e), perimeter += e;
  }
  std::ostringstream s;
  s << "points: " << m.vertices.size() << "\nclosed: yes\nperimeter: " << number(perimeter) << " m\narea: " << number(area)
    << " m^2\nedge_length: " << number(lo) << " to " << number(hi) << " m\n";
  return s.str();
}

// With --force, the files an earlier fishmesh wrote into the mesh folder go first: the meshes of
// the bodies its mass.csv lists, mass.csv, report.txt, preview.png, and a stopped write's
// temporaries of those; so that a body renamed or taken out of the case leaves no mesh behind
// that mass.csv does not list. Any other file stays (a mesh of the user's, say), and so does a
// shape file the case reads.
void remove_earlier_meshes(const fs::path& dir, const std::vector<fs::path>& inputs, const cli::Log& log) {
  std::vector<std::string> names = {"mass.csv", "report.txt", "preview.png"};
  std::ifstream mass(dir / "mass.csv");
  for (std::string line; std::getline(mass, line);) {
    const std::string body = line.substr(0, line.find(','));
    if (body.empty() || body == "body" || body[0] == '#' || body.find('/') != std::string::npos) continue;
    names.push_back(body + ".vtp"), names.push_back(body + ".stl");
  }
  std::size_t removed = 0;
  const auto an_input = [&](const fs::path& p) {
    return std::any_of(inputs.begin(), inputs.end(), [&](const fs::path& i) {
      std::error_code ec;
      return fs::equivalent(i, p, ec);
    });
  };
  for (const std::string& name : names)
    for (const fs::path& p : {dir / name, dir / (name + ".tmp")})
      if (fs::is_regular_file(p) && !an_input(p)) removed += fs::remove(p);
  if (removed) log.info("removed the " + std::to_string(removed) + " files of an earlier fishmesh in " + dir.string());
}

// The shape files the case's bodies read, by body.
std::vector<std::pair<std::string, fs::path>> shape_files(const cases::Case& c) {
  std::vector<std::pair<std::string, fs::path>> out;
  for (const cases::Body& b : c.bodies) {
    if (!b.shape.is_object() || !b.shape.contains("file")) continue;
    out.emplace_back(b.name, b.shape["file"]["path"].get<std::string>());  // absolute (the loader made it so)
  }
  return out;
}

// A body's mesh file is written as <body>.vtp and .stl into the mesh folder: one that is a shape
// file the case reads would be written over by its own (scaled, repaired) copy.
std::optional<std::string> written_over_input(const cases::Case& c, const fs::path& dir) {
  for (const auto& [reader, input] : shape_files(c)) {
    for (const cases::Body& b : c.bodies)
      for (const char* ext : {".vtp", ".stl"}) {
        std::error_code ec;
        if (fs::equivalent(input, dir / (b.name + ext), ec))
          return "fishmesh would write the mesh of body '" + b.name + "' over " + (dir / (b.name + ext)).string() +
                 ", the shape file of body '" + reader + "': give another -o";
      }
  }
  return std::nullopt;
}

int mesh_case(const std::string& case_file, const std::string& output_dir, bool force, const cli::CommonOptions& common,
              const cli::Log& log) {
  const backend::Registry registry = cli::discover_plugins(common);
  const cases::Case c = cli::load_case(case_file, common, registry);
  const std::vector<geometry::BodyGeometry> geometry = geometry::case_geometry(c);
  const fs::path dir = fs::path(output_dir) / run_files::mesh;
  if (fs::exists(dir) && !fs::is_empty(dir) && !force) {
    log.error("'" + dir.string() + "' is not empty (use --force to write into it)");
    return cli::exit_usage;
  }
  if (const auto clash = written_over_input(c, dir)) {
    log.error(*clash);
    return cli::exit_usage;
  }
  if (fs::exists(dir)) {
    std::vector<fs::path> inputs;
    for (const auto& [body, input] : shape_files(c)) inputs.push_back(input);
    remove_earlier_meshes(dir, inputs, log);
  }
  fs::create_directories(dir);

  // Poses at t = 0 from the multibody model, to assemble the preview.
  const mbd::Model model = mbd::build_model(c);
  mbd::Data data(model);
  mbd::forward_kinematics(model, data, mbd::initial_state(model), 0.0);

  std::ostringstream mass, report;
  const bool planar = c.dimension == 2;
  // Line 1 names the columns, line 2 their units (2D: per metre of depth), as series.csv.
  const std::string inertia_unit = planar ? "kg m" : "kg m^2";
  mass << "body,source,mass,volume,cx,cy,cz,Ixx,Iyy,Izz,Ixy,Ixz,Iyz\n# -,-," << (planar ? "kg/m,m^2" : "kg,m^3") << ",m,m,m";
  for (int k = 0; k < 6; ++k) mass << ',' << inertia_unit;
  mass << '\n';
  std::vector<PlacedMesh> placed;
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    const cases::Body& b = c.bodies[i];
    const geometry::BodyGeometry& g = geometry[i];
    const geometry::MassProperties& p = g.mass;
    const auto& I = p.inertia;
    mass << b.name << ',' << (g.computed ? "shape" : "case") << ',' << number(p.mass) << ','
         << number(g.computed ? p.volume : g.volume) << ',' << number(p.center_of_mass.x()) << ','
         << number(p.center_of_mass.y()) << ',' << number(p.center_of_mass.z()) << ',' << number(I(0, 0)) << ','
         << number(I(1, 1)) << ',' << number(I(2, 2)) << ',' << number(I(0, 1)) << ',' << number(I(0, 2)) << ','
         << number(I(1, 2)) << '\n';
    report << "[" << b.name << "]\nshape: " << shape_kind(b) << "\nmass_properties: "
           << (g.computed ? "from the shape" : "as given in the case") << '\n';
    if (g.mesh.vertices.empty()) {
      report << "mesh: none (the body has no shape)\n\n";
      continue;
    }
    if (planar) {
      report << outline_report(g.mesh, geometry::solid_properties_unchecked(g.mesh).volume);
    } else {
      report << (g.mesh.sheet ? "sheet: yes (zero thickness)\n" : "") << geometry::report_text(geometry::check_mesh(g.mesh));
    }
    report << '\n';
    geometry::write_vtp(g.mesh, dir / (b.name + ".vtp"));
    geometry::write_stl(g.mesh, dir / (b.name + ".stl"), b.name);
    const int k = model.body_index(b.name);
    const mbd::Placement& pose = data.pose[k];
    placed.push_back({b.name, geometry::transformed(g.mesh, pose.rotation, pose.translation)});
  }
  fsi::write_file_atomically(dir / "mass.csv", mass.str());
  fsi::write_file_atomically(dir / "report.txt", report.str());
  if (!placed.empty()) write_preview(placed, c.dimension, dir / "preview.png");
  log.info("wrote " + dir.string() + ": " + std::to_string(placed.size()) + " meshes, mass.csv, report.txt" +
           (placed.empty() ? "" : ", preview.png"));
  return cli::exit_ok;
}

int check_file(const std::string& file, bool repair, const std::string& output, std::ostream& out, const cli::Log& log) {
  // The options first, before any work: the repaired mesh is written as STL, so -o names one (an
  // OUT.obj got STL text that no OBJ reader takes), and -o without --repair would be ignored.
  if (repair && output.empty()) {
    log.error("--repair needs -o OUT.stl for the repaired mesh");
    return cli::exit_usage;
  }
  if (!output.empty()) {
    std::string extension = fs::path(output).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (!repair) {
      log.error("-o with --check names the repaired mesh: give --repair too, or leave -o out");
      return cli::exit_usage;
    }
    if (extension != ".stl") {
      log.error("--repair writes STL: -o must name a .stl file (got " + output + ")");
      return cli::exit_usage;
    }
  }
  geometry::Mesh mesh;
  try {
    mesh = geometry::read_mesh(file);
  } catch (const std::runtime_error& e) {
    log.error(e.what());
    return cli::exit_usage;
  }
  geometry::MeshReport report = geometry::check_mesh(mesh);
  out << "file: " << file << '\n' << geometry::report_text(report);
  if (!repair) {
    if (!report.ok()) log.error(file + ": " + std::to_string(report.problems.size()) + (report.problems.size() == 1 ? " problem" : " problems") + " (see the report); --repair fixes what is safe");
    return report.ok() ? cli::exit_ok : cli::exit_usage;
  }
  std::vector<std::string> actions;
  try {
    mesh = geometry::repair_mesh(mesh, actions);
  } catch (const std::runtime_error& e) {
    for (const auto& a : actions) out << "repair: " << a << '\n';
    log.error(file + ": " + e.what());
    return cli::exit_usage;
  }
  for (const auto& a : actions) out << "repair: " << a << '\n';
  report = geometry::check_mesh(mesh);
  out << "after repair:\n" << geometry::report_text(report);
  if (!report.ok()) {
    log.error(file + ": still broken after repair; nothing written");
    return cli::exit_usage;
  }
  geometry::write_stl(mesh, output, fs::path(file).stem().string());
  log.info("wrote " + output);
  return cli::exit_ok;
}

}  // namespace

int fishmesh_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  auto app = cli::make_app("fishmesh", description);
  cli::CommonOptions common;
  std::string case_file, output_dir, check;
  bool repair = false, force = false;
  app->add_option("CASE", case_file, "The case file (YAML)")->type_name("");
  app->add_option("-o,--output", output_dir, "The run folder to write into (with --repair: the repaired mesh file)")->type_name("DIR");
  app->add_option("--check", check, "Check a mesh file (STL, OFF, PLY, OBJ) and print its report")->type_name("FILE");
  app->add_flag("--repair", repair, "With --check: repair what is safe and write the result to -o");
  app->add_flag("--force", force, "Write into a mesh folder that is not empty, an earlier fishmesh's files removed first");
  cli::add_common_options(*app, common);
  if (int code = cli::parse(*app, args, out, err); code >= 0) return code;
  cli::Log log("fishmesh", err, common.quiet);
  return cli::guarded(log, err, [&]() -> int {
    if (!check.empty() && !case_file.empty()) {
      log.error("--check FILE checks a mesh file alone: a CASE (" + case_file + ") cannot go with it");
      return cli::exit_usage;
    }
    if (!check.empty()) return check_file(check, repair, output_dir, out, log);
    if (repair) {
      log.error("--repair goes with --check FILE: fishmesh --check FILE --repair -o OUT.stl");
      return cli::exit_usage;
    }
    if (case_file.empty()) {
      log.error("no case file given (see fishmesh --help)");
      return cli::exit_usage;
    }
    if (output_dir.empty()) {
      log.error("no run folder given: fishmesh CASE -o DIR");
      return cli::exit_usage;
    }
    return mesh_case(case_file, output_dir, force, common, log);
  });
}

}  // namespace fish::apps
