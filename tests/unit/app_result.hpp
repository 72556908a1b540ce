// A command run through its library entry point (fishrun_main, fishpost_main, ...), for the
// *_lib tests: its exit code and what it wrote on stdout and stderr.
#pragma once

#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace fish::test {

struct AppResult {
  int code;
  std::string out, err;
};

// main: called as main(args, out, err) (a lambda for an entry point with more parameters).
template <typename Main>
AppResult run_app(Main main, const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = main(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace fish::test
