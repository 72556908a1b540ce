#include "fish/case/diagnostic.hpp"

#include <gtest/gtest.h>

using namespace fish::cases;

TEST(Diagnostic, FormatsFileLineColumnKeyMessage) {
  Diagnostic d{{"case.yaml", 3, 7}, "time.dt", "must be > 0 (got -1)"};
  EXPECT_EQ(d.format(), "case.yaml:3:7: time.dt: must be > 0 (got -1)");
}

TEST(Diagnostic, LeavesOutUnknownParts) {
  EXPECT_EQ((Diagnostic{{"case.yaml", 0, 0}, "", "empty"}).format(), "case.yaml: empty");
  EXPECT_EQ((Diagnostic{{"", 0, 0}, "a.b", "x"}).format(), "a.b: x");
}

TEST(Diagnostic, EditDistanceAndSuggestions) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(closest_match("dtt", {"dt", "end", "period"}), "dt");
  EXPECT_EQ(closest_match("fluidd", {"fluid", "time"}), "fluid");
  EXPECT_EQ(closest_match("salinity", {"density", "viscosity"}), "");
}
