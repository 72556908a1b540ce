// Thin main: all of fishmesh is in fishmesh_lib.cpp, which tests call directly.
#include <iostream>

#include "fishmesh_lib.hpp"

int main(int argc, char** argv) {
  return fish::apps::fishmesh_main({argv + 1, argv + argc}, std::cout, std::cerr);
}
