// The schema itself: every key documented, and the walker/validator behaviour on it.
#include "fish/case/schema.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fish/case/case.hpp"

using namespace fish::cases;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
json load_json(const fs::path& p) { return json::parse(std::ifstream(p)); }

// Every key under "properties" has a type (directly or through allOf/$ref), a description and
// an x-unit; recursion covers nested sections, list items and additionalProperties maps.
void check_documented(const json& schema, const std::string& where, std::vector<std::string>& problems) {
  if (!schema.is_object()) return;
  if (schema.contains("properties")) {
    for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
      const json& p = it.value();
      const std::string name = where + "." + it.key();
      if (!p.contains("type") && !p.contains("allOf") && !p.contains("$ref")) problems.push_back(name + ": no type");
      if (!p.contains("description")) problems.push_back(name + ": no description");
      if (!p.contains("x-unit")) problems.push_back(name + ": no x-unit");
      check_documented(p, name, problems);
    }
  }
  if (schema.contains("items")) check_documented(schema["items"], where + "[]", problems);
  if (schema.contains("additionalProperties")) check_documented(schema["additionalProperties"], where + ".*", problems);
  if (schema.contains("definitions"))
    for (auto it = schema["definitions"].begin(); it != schema["definitions"].end(); ++it)
      check_documented(it.value(), "definitions." + it.key(), problems);
}
}  // namespace

TEST(Schema, EveryKeyHasTypeDescriptionAndUnit) {
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(FISHKIT_SOURCE_DIR) / "schemas")) {
    if (entry.path().extension() != ".json") continue;
    const json schema = load_json(entry.path());
    EXPECT_EQ(schema.value("$schema", ""), "http://json-schema.org/draft-07/schema#") << entry.path();
    std::vector<std::string> problems;
    check_documented(schema, entry.path().filename().string(), problems);
    for (const auto& p : problems) ADD_FAILURE() << p;
  }
}

TEST(Schema, BuiltInCopyIsTheShippedFile) {
  const json shipped = load_json(fs::path(FISHKIT_SOURCE_DIR) / "schemas/case.schema.json");
  json built = case_schema(LoadOptions{});
  built["properties"]["backends"] = shipped["properties"]["backends"];  // rewritten at load
  EXPECT_EQ(built, shipped);
}

TEST(Schema, EveryExampleStartsWithTheSchemaModeline) {
  for (const auto& entry : fs::directory_iterator(fs::path(FISHKIT_SOURCE_DIR) / "examples")) {
    const fs::path c = entry.path() / "case.yaml";
    if (!fs::exists(c)) continue;
    std::ifstream in(c);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first, "# yaml-language-server: $schema=../../schemas/case.schema.json") << c;
  }
}

TEST(SchemaWalker, FillsDefaultsAndEvaluatesExpressions) {
  const json schema = json::parse(R"({
    "type": "object", "additionalProperties": false,
    "properties": {
      "a": {"type": ["number", "string"], "x-expression": true, "default": 2},
      "n": {"type": ["integer", "string"], "x-expression": true},
      "s": {"type": "object", "default": {}, "additionalProperties": false,
            "properties": {"b": {"type": "string", "default": "x"}}}
    }})");
  ParamTable p;
  p.add("T", 4);
  Document doc = parse_yaml_document("n: T/2\n", "w.yaml");
  SchemaWalker w(schema, p, 1.0);
  std::vector<Diagnostic> errors;
  w.walk(doc, errors);
  ASSERT_TRUE(errors.empty());
  EXPECT_EQ(doc.root["a"], 2);
  EXPECT_TRUE(doc.root["n"].is_number_integer());
  EXPECT_EQ(doc.root["n"], 2);
  EXPECT_EQ(doc.root["s"]["b"], "x");
  validate_document(doc, schema, w, errors);
  EXPECT_TRUE(errors.empty());
}

TEST(SchemaWalker, ExpressionErrorColumnPointsIntoTheExpression) {
  const json schema = json::parse(R"({"type": "object", "properties": {"dt": {"type": ["number", "string"], "x-expression": true}}})");
  ParamTable p;
  p.add("T", 1);
  for (const auto& [text, column] : std::vector<std::pair<std::string, int>>{{"dt: T/Q\n", 7}, {"dt: 'T/Q'\n", 8}}) {
    Document doc = parse_yaml_document(text, "w.yaml");
    SchemaWalker w(schema, p, 1.0);
    std::vector<Diagnostic> errors;
    w.walk(doc, errors);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].mark.column, column) << text;  // the Q
  }
}
