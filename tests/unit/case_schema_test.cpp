// The schema itself: every key documented, and the walker/validator behaviour on it.
#include "fish/case/schema.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "file_bytes.hpp"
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
// Every key name under "properties" anywhere in the schema (nested sections, list items, maps,
// definitions, allOf/anyOf/oneOf branches), as key path -> name.
void collect_keys(const json& schema, const std::string& where, std::map<std::string, std::string>& keys) {
  if (!schema.is_object()) return;
  if (schema.contains("properties"))
    for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
      keys[where + "." + it.key()] = it.key();
      collect_keys(it.value(), where + "." + it.key(), keys);
    }
  if (schema.contains("items")) collect_keys(schema["items"], where + "[]", keys);
  if (schema.contains("additionalProperties")) collect_keys(schema["additionalProperties"], where + ".*", keys);
  for (const char* k : {"allOf", "anyOf", "oneOf"})
    if (schema.contains(k))
      for (const auto& branch : schema[k]) collect_keys(branch, where, keys);
  if (schema.contains("definitions"))
    for (auto it = schema["definitions"].begin(); it != schema["definitions"].end(); ++it)
      collect_keys(it.value(), "definitions." + it.key(), keys);
}

// Whether `word` occurs in `text` with no letter, digit or underscore on either side.
bool has_word(const std::string& text, const std::string& word) {
  auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const bool before = at > 0 && is_word(text[at - 1]);
    const bool after = at + word.size() < text.size() && is_word(text[at + word.size()]);
    if (!before && !after) return true;
  }
  return false;
}
}  // namespace

// Every key a schema defines is named in the man page that documents it (fishcase(5) for the case
// and the backends, which lists ib's keys too; fishkit-ib(7) for ib's; fishopt(1) for a study): a
// key added without its page fails here, as an option without its page fails man.options.
TEST(Schema, EveryKeyIsInItsManPage) {
  const fs::path root(FISHKIT_SOURCE_DIR);
  auto read = [&](const std::string& page) {
    EXPECT_TRUE(fs::is_regular_file(root / "man" / page)) << page;
    return fish::test::file_bytes(root / "man" / page);
  };
  const std::vector<std::pair<std::string, std::vector<std::string>>> pages = {
      {"case.schema.json", {"fishcase.5"}},
      {"study.schema.json", {"fishopt.1"}},
      {"backends/analytic.schema.json", {"fishcase.5"}},
      {"backends/hydro.schema.json", {"fishcase.5"}},
      {"backends/ib.schema.json", {"fishkit-ib.7", "fishcase.5"}},
      {"backends/vacuum.schema.json", {"fishcase.5"}},
  };
  std::size_t schemas = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root / "schemas"))
    schemas += entry.path().extension() == ".json";
  EXPECT_EQ(schemas, pages.size()) << "a schema without its man pages in this test";
  std::size_t checked = 0;
  for (const auto& [schema, man] : pages) {
    std::map<std::string, std::string> keys;
    collect_keys(load_json(root / "schemas" / schema), schema, keys);
    for (const auto& page : man) {
      const std::string text = read(page);
      for (const auto& [path, name] : keys) {
        ++checked;
        EXPECT_TRUE(has_word(text, name)) << path << " is not in man/" << page;
      }
    }
  }
  EXPECT_GT(checked, 250u);  // the walk found the keys (259 checks on 2026-12-24)
}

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
