#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace fish::apps {

// fishrun with its arguments (without the program name); returns the exit code.
int fishrun_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fish::apps
