#include "fishpost_lib.hpp"

#include "cli.hpp"

namespace fish::apps {

namespace {
const char* const description =
    "fishpost: metrics, tables, plots and vorticity images from a run folder.\n\n"
    "  fishpost RUN summary        cycle means, speed, power, efficiency\n"
    "  fishpost RUN plot WHAT      PNG plots of series columns\n"
    "  fishpost RUN vorticity      vorticity images from the field files\n\n"
    "Not built yet: post-processing belongs to fishkit issue 9, and needs run folders from\n"
    "fishrun (issue 5). Until then fishpost says so and exits 2.\n"
    "Exit status: 0 ok, 1 failure while running, 2 bad input or usage.";
}  // namespace

int fishpost_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  auto app = cli::make_app("fishpost", description);
  cli::CommonOptions common;
  std::string run_dir;
  std::vector<std::string> what;
  app->add_option("RUN", run_dir, "The run folder")->required()->type_name("");
  app->add_option("WHAT", what, "What to produce: summary, plot, vorticity")->type_name("");
  cli::add_common_options(*app, common);
  if (int code = cli::parse(*app, args, out, err); code >= 0) return code;
  cli::Log log("fishpost", err, common.quiet);
  log.error("post-processing is not built yet (fishkit issue 9)");
  return cli::exit_usage;
}

}  // namespace fish::apps
