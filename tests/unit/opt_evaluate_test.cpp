// metric_value: the shortcut names, dotted paths into the summary, and why a metric is undefined.
#include "fish/opt/evaluate.hpp"

#include <gtest/gtest.h>

#include <string>

#include "fish/case/diagnostic.hpp"

namespace fish::opt {
namespace {

std::string undefined_message(const nlohmann::json& metrics, const std::string& name) {
  try {
    metric_value(metrics, name);
  } catch (const UndefinedMetric& e) {
    return e.what();
  }
  return "";
}

TEST(Evaluate, MetricsAreShortcutsOrPathsIntoTheSummary) {
  const nlohmann::json m = {{"speed", 0.1}, {"summary", {{"cycles_averaged", {{"first", 2}}}, {"complete_cycles", 3}}}};
  EXPECT_EQ(metric_value(m, "speed"), 0.1);
  EXPECT_EQ(metric_value(m, "complete_cycles"), 3);
  EXPECT_EQ(metric_value(m, "cycles_averaged.first"), 2);
  EXPECT_THROW(metric_value(m, "speeed"), cases::InputError);
}

// A run shorter than its period has no efficiency (fishpost's summary withholds it): the message
// says so rather than blaming the consumed power.
TEST(Evaluate, AnUndefinedEfficiencySaysWhy) {
  const nlohmann::json short_run = {{"speed", 0.1}, {"summary", {{"complete_cycles", 0}}}};
  EXPECT_NE(undefined_message(short_run, "froude_efficiency").find("shorter than a period"), std::string::npos);
  const nlohmann::json no_power = {{"speed", 0.1}, {"summary", {{"complete_cycles", 2}}}};
  EXPECT_NE(undefined_message(no_power, "froude_efficiency").find("consumed power is not positive"), std::string::npos);
  EXPECT_NE(undefined_message(no_power, "strouhal").find("post.amplitude"), std::string::npos);
}

}  // namespace
}  // namespace fish::opt
