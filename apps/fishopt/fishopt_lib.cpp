#include "fishopt_lib.hpp"

#include "cli.hpp"

namespace fish::apps {

namespace {
const char* const description =
    "fishopt: search case parameters (fin kinematics) with NLopt for speed, efficiency or cost of\n"
    "transport.\n\n"
    "  fishopt STUDY -o DIR     run the study into DIR (journal, best case, summary)\n\n"
    "Not built yet: optimisation belongs to fishkit issue 10 and needs the reduced-order backend\n"
    "(issue 6). Until then fishopt says so and exits 2.\n"
    "Exit status: 0 ok, 1 failure while running, 2 bad input or usage.";
}  // namespace

int fishopt_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  auto app = cli::make_app("fishopt", description);
  cli::CommonOptions common;
  std::string study, output_dir;
  app->add_option("STUDY", study, "The study file (YAML)")->required()->type_name("");
  app->add_option("-o,--output", output_dir, "The folder to write")->type_name("DIR");
  cli::add_common_options(*app, common);
  if (int code = cli::parse(*app, args, out, err); code >= 0) return code;
  cli::Log log("fishopt", err, common.quiet);
  log.error("optimisation is not built yet (fishkit issue 10)");
  return cli::exit_usage;
}

}  // namespace fish::apps
