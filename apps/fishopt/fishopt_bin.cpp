// Thin main: all of fishopt is in fishopt_lib.cpp, which tests call directly.
#include <iostream>

#include "fishopt_lib.hpp"

int main(int argc, char** argv) {
  return fish::apps::fishopt_main({argv + 1, argv + argc}, std::cout, std::cerr);
}
