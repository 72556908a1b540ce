#include "fishmesh_lib.hpp"

#include "cli.hpp"

namespace fish::apps {

namespace {
const char* const description =
    "fishmesh: make each body's surface mesh and mass properties from a fishkit case.\n\n"
    "  fishmesh CASE -o DIR     write DIR/mesh/ (meshes, mass.csv, report.txt, preview.png)\n\n"
    "Not built yet: shapes, meshes and mass properties belong to fishkit issue 3. Until it lands,\n"
    "fishmesh validates CASE (exit 2 with file:line:col messages when it is wrong), then says that\n"
    "meshing is not available and exits 2.\n"
    "Exit status: 0 ok, 1 failure while running, 2 bad input or usage.";
}  // namespace

int fishmesh_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  auto app = cli::make_app("fishmesh", description);
  cli::CommonOptions common;
  std::string case_file, output_dir;
  app->add_option("CASE", case_file, "The case file (YAML)")->required()->type_name("");
  app->add_option("-o,--output", output_dir, "The run folder to write into")->type_name("DIR");
  cli::add_common_options(*app, common);
  if (int code = cli::parse(*app, args, out, err); code >= 0) return code;
  cli::Log log("fishmesh", err, common.quiet);
  return cli::guarded(log, err, [&]() -> int {
    const backend::Registry registry = cli::discover_plugins(common);
    cli::load_case(case_file, common, registry);
    log.error("meshing is not built yet (fishkit issue 3); the case itself is valid");
    return cli::exit_usage;
  });
}

}  // namespace fish::apps
