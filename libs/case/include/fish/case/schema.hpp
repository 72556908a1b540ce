// The case's JSON Schema applied to a Document: unknown keys, defaults, expressions, validation.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/case/document.hpp"
#include "fish/case/expression.hpp"

namespace fish::cases {

// Schema keywords of our own (draft-07 ignores unknown keywords):
//   "x-unit": "m/s"            the SI unit of a number
//   "x-expression": true       a number that may be written as an expression of params
//   "x-time-function": [..]    a time function of t and the listed context variables
//   "x-function-of": [..]      a number or a formula of the listed variables (no t), such as a
//                              profile w(s); with x-expression, a constant formula is evaluated
class SchemaWalker {
 public:
  SchemaWalker(const nlohmann::json& root_schema, const ParamTable& params, double time_scale);

  // Checks unknown keys (with "did you mean"), fills defaults, evaluates expressions in place,
  // compiles time functions to check them. Appends problems to errors.
  void walk(Document& doc, std::vector<Diagnostic>& errors);

  // Pointers of object members that the schema names explicitly under "properties".
  const std::set<std::string>& explicit_members() const { return explicit_; }

  // The schema that applies at pointer (following $ref, allOf and type-matched anyOf/oneOf);
  // null json if the path leaves the schema.
  nlohmann::json schema_at(const Json& root, const std::string& pointer) const;

 private:
  void walk_node(Document& doc, Json& node, const nlohmann::json& schema, const std::string& pointer,
                 std::vector<Diagnostic>& errors);
  nlohmann::json resolve(const nlohmann::json& schema, const Json& value) const;

  const nlohmann::json& root_;
  const ParamTable& params_;
  double time_scale_;
  std::set<std::string> explicit_;
};

// Validates with valijson (JSON Schema draft-07); each problem becomes a Diagnostic at the
// node's source position, phrased from the schema where we can.
void validate_document(const Document& doc, const nlohmann::json& schema, const SchemaWalker& walker,
                       std::vector<Diagnostic>& errors);

// Human description of a JSON Schema "type" ("a number or an expression", "a list") and of a value.
std::string describe_type(const nlohmann::json& schema);
std::string describe_value(const Json& value);

}  // namespace fish::cases
