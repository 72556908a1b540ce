// Thin main: all of fishpost is in fishpost_lib.cpp, which tests call directly.
#include <iostream>

#include "fishpost_lib.hpp"

int main(int argc, char** argv) {
  return fish::apps::fishpost_main({argv + 1, argv + argc}, std::cout, std::cerr);
}
