#include "fish/case/schema.hpp"

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>

namespace fish::cases {

using nlohmann::json;

namespace {

bool type_matches(const json& type, const Json& value) {
  auto one = [&](const std::string& t) {
    if (t == "number") return value.is_number();
    if (t == "integer")
      return value.is_number_integer() ||
             (value.is_number_float() && std::floor(value.get<double>()) == value.get<double>());
    if (t == "string") return value.is_string();
    if (t == "boolean") return value.is_boolean();
    if (t == "null") return value.is_null();
    if (t == "array") return value.is_array();
    if (t == "object") return value.is_object();
    return false;
  };
  if (type.is_string()) return one(type.get<std::string>());
  if (type.is_array())
    return std::any_of(type.begin(), type.end(), [&](const json& t) { return one(t.get<std::string>()); });
  return true;
}

bool has_type(const json& schema, const std::string& t) {
  if (!schema.contains("type")) return false;
  const json& type = schema["type"];
  if (type.is_string()) return type == t;
  return std::find(type.begin(), type.end(), t) != type.end();
}

// Merges b into a: "properties" and "required" united, other keywords kept from a.
void merge_schema(json& a, const json& b) {
  for (auto it = b.begin(); it != b.end(); ++it) {
    if (it.key() == "properties" && a.contains("properties")) {
      for (auto p = it->begin(); p != it->end(); ++p)
        if (!a["properties"].contains(p.key())) a["properties"][p.key()] = *p;
    } else if (it.key() == "required" && a.contains("required")) {
      for (const auto& r : *it) a["required"].push_back(r);
    } else if (!a.contains(it.key())) {
      a[it.key()] = *it;
    }
  }
}

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

}  // namespace

std::string describe_type(const json& schema) {
  if (!schema.contains("type")) return "a value";
  std::vector<std::string> types;
  if (schema["type"].is_string()) types.push_back(schema["type"]);
  else for (const auto& t : schema["type"]) types.push_back(t);
  const bool expression = schema.value("x-expression", false);
  const bool time_function = schema.contains("x-time-function");
  if (time_function) return "a time function (a number, an expression of t, or a law mapping)";
  if (schema.contains("x-function-of")) {
    std::vector<std::string> of;
    for (const auto& v : schema["x-function-of"]) of.push_back(v);
    return "a number or an expression of " + join(of, ", ") + (schema.contains("properties") ? ", or a mapping" : "");
  }
  auto has = [&](const char* t) { return std::find(types.begin(), types.end(), t) != types.end(); };
  if (expression && has("integer")) return "a whole number (or an expression of params)";
  if (expression) return "a number (or an expression of params)";
  std::vector<std::string> words;
  for (const auto& t : types) {
    if (t == "number") words.push_back("a number");
    else if (t == "integer") words.push_back("a whole number");
    else if (t == "string") words.push_back("a string");
    else if (t == "boolean") words.push_back("true or false");
    else if (t == "null") words.push_back("nothing (null)");
    else if (t == "array") words.push_back("a list");
    else if (t == "object") words.push_back("a mapping (key: value)");
  }
  return join(words, " or ");
}

std::string describe_value(const Json& v) {
  if (v.is_null()) return "nothing (null)";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return "the number " + format_number(v.get<double>());
  if (v.is_string()) return "the string '" + v.get<std::string>() + "'";
  if (v.is_array()) return "a list";
  return "a mapping";
}

SchemaWalker::SchemaWalker(const json& root_schema, const ParamTable& params, double time_scale)
    : root_(root_schema), params_(params), time_scale_(time_scale) {}

json SchemaWalker::resolve(const json& schema, const Json& value) const {
  if (!schema.is_object()) return json::object();
  json out = json::object();
  if (schema.contains("$ref")) {
    const std::string ref = schema["$ref"];
    if (ref.rfind("#", 0) == 0) {
      const json& target = root_.at(json::json_pointer(ref.substr(1)));
      out = resolve(target, value);
    }
  }
  for (auto it = schema.begin(); it != schema.end(); ++it) {
    if (it.key() == "$ref" || it.key() == "allOf" || it.key() == "anyOf" || it.key() == "oneOf")
      continue;
    if (it.key() == "properties" && out.contains("properties")) {
      for (auto p = it->begin(); p != it->end(); ++p) out["properties"][p.key()] = *p;
    } else {
      out[it.key()] = *it;
    }
  }
  if (schema.contains("allOf"))
    for (const auto& sub : schema["allOf"]) merge_schema(out, resolve(sub, value));
  for (const char* key : {"anyOf", "oneOf"}) {
    if (!schema.contains(key)) continue;
    for (const auto& sub : schema[key]) {
      json r = resolve(sub, value);
      if (!r.contains("type") || type_matches(r["type"], value)) {
        merge_schema(out, r);
        break;
      }
    }
  }
  return out;
}

void SchemaWalker::walk(Document& doc, std::vector<Diagnostic>& errors) {
  walk_node(doc, doc.root, root_, "", errors);
}

void SchemaWalker::walk_node(Document& doc, Json& node, const json& schema, const std::string& pointer,
                             std::vector<Diagnostic>& errors) {
  const json eff = resolve(schema, node);

  // A function of variables (a profile w(s), a ray law A(theta)): checked here, compiled where it
  // is used; with x-expression too, a constant one is evaluated to its number.
  if (node.is_string() && eff.contains("x-function-of")) {
    const std::string text = node.get<std::string>();
    std::vector<std::string> variables;
    for (const auto& v : eff["x-function-of"]) variables.push_back(v);
    try {
      Formula(text, params_, variables);
      if (eff.value("x-expression", false)) try {
          node = evaluate(text, params_);
        } catch (const ExpressionError&) {
          // not constant: it stays the formula's text
        }
    } catch (const ExpressionError& e) {
      errors.push_back({doc.offset_mark(pointer, e.position()), key_path(pointer),
                        "in expression '" + text + "' at position " + std::to_string(e.position() + 1) + ": " +
                            e.what() + " (variables: " + join(variables, ", ") + "; constants: pi and the params)"});
    }
    return;
  }

  if (node.is_string() && eff.value("x-expression", false)) {
    const std::string text = node.get<std::string>();
    try {
      const double v = evaluate(text, params_);
      if (has_type(eff, "integer") && !has_type(eff, "number") && std::floor(v) == v &&
          std::fabs(v) < 9e15)
        node = static_cast<std::int64_t>(v);
      else
        node = v;
    } catch (const ExpressionError& e) {
      errors.push_back({doc.offset_mark(pointer, e.position()), key_path(pointer),
                        "in expression '" + text + "' at position " + std::to_string(e.position() + 1) +
                            ": " + e.what()});
    }
    return;
  }

  if (node.is_string() && eff.contains("x-time-function")) {
    std::vector<std::string> context;
    for (const auto& c : eff["x-time-function"]) context.push_back(c);
    try {
      TimeFunction::expression(node.get<std::string>(), params_, context, time_scale_);
    } catch (const ExpressionError& e) {
      std::string vars = "t";
      for (const auto& c : context) vars += ", " + c;
      errors.push_back({doc.offset_mark(pointer, e.position()), key_path(pointer),
                        "in time function '" + node.get<std::string>() + "' at position " +
                            std::to_string(e.position() + 1) + ": " + e.what() +
                            " (variables: " + vars + "; constants: pi and the params)"});
    }
    return;
  }

  if (node.is_object()) {
    const json props = eff.value("properties", json::object());
    const json additional = eff.contains("additionalProperties") ? eff["additionalProperties"] : json(true);
    const json patterns = eff.value("patternProperties", json::object());
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it.key();
      const std::string p = pointer + "/" + pointer_token(key);
      if (props.contains(key)) {
        explicit_.insert(p);
        walk_node(doc, it.value(), props[key], p, errors);
        continue;
      }
      // A key of a map of sections (a schema of type object for every key, such as a backend's
      // per-body settings) is one the schema defines, so an override may add it; a key of a map
      // of values (params) is not: a new param is more likely a misspelt one.
      auto section = [&](const json& s) {
        const json r = resolve(s, Json());
        if (r.value("type", json()) == "object") explicit_.insert(p);
      };
      bool matched = false;
      for (auto pp = patterns.begin(); pp != patterns.end(); ++pp) {
        if (std::regex_search(key, std::regex(pp.key()))) {
          section(pp.value());
          walk_node(doc, it.value(), pp.value(), p, errors);
          matched = true;
          break;
        }
      }
      if (matched) continue;
      if (additional.is_object()) {
        section(additional);
        walk_node(doc, it.value(), additional, p, errors);
      } else if (additional.is_boolean() && !additional.get<bool>()) {
        std::vector<std::string> names;
        for (auto q = props.begin(); q != props.end(); ++q) names.push_back(q.key());
        const std::string where = pointer.empty() ? "at the top level" : "in '" + key_path(pointer) + "'";
        std::string msg = "unknown key '" + key + "' " + where;
        if (const std::string guess = closest_match(key, names); !guess.empty())
          msg += " (did you mean '" + guess + "'?)";
        else if (names.empty())
          msg += " (this section takes no keys)";
        else
          msg += " (valid keys: " + join(names, ", ") + ")";
        errors.push_back({doc.key_mark(p), key_path(p), msg});
      }
    }
    for (auto q = props.begin(); q != props.end(); ++q) {
      if (node.contains(q.key())) continue;
      const json prop = resolve(q.value(), Json());
      if (!prop.contains("default")) continue;
      const std::string p = pointer + "/" + pointer_token(q.key());
      node[q.key()] = Json::parse(prop["default"].dump());
      explicit_.insert(p);
      walk_node(doc, node[q.key()], q.value(), p, errors);
    }
    return;
  }

  if (node.is_array() && eff.contains("items") && eff["items"].is_object()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      walk_node(doc, node[i], eff["items"], pointer + "/" + std::to_string(i), errors);
  }
}

json SchemaWalker::schema_at(const Json& root, const std::string& pointer) const {
  json schema = root_;
  const Json* value = &root;
  std::size_t i = 1;
  while (i <= pointer.size() && !pointer.empty()) {
    std::size_t j = pointer.find('/', i);
    if (j == std::string::npos) j = pointer.size();
    const std::string token = key_path("/" + pointer.substr(i, j - i));
    const json eff = resolve(schema, *value);
    const Json* child = nullptr;
    if (value->is_object() && value->contains(token)) child = &(*value)[token];
    if (value->is_array() && !token.empty() && std::all_of(token.begin(), token.end(), ::isdigit) &&
        std::stoul(token) < value->size())
      child = &(*value)[std::stoul(token)];
    static const Json missing;
    if (eff.contains("properties") && eff["properties"].contains(token)) schema = eff["properties"][token];
    else if (eff.contains("items") && eff["items"].is_object()) schema = eff["items"];
    else if (eff.contains("additionalProperties") && eff["additionalProperties"].is_object())
      schema = eff["additionalProperties"];
    else return json();
    value = child ? child : &missing;
    i = j + 1;
  }
  return resolve(schema, *value);
}

namespace {

std::string context_to_pointer(const std::vector<std::string>& context) {
  std::string p;
  for (const auto& c : context) {
    if (c == "<root>") continue;
    if (c.size() >= 2 && c.front() == '[' && c.back() == ']') {
      std::string token = c.substr(1, c.size() - 2);
      if (token.size() >= 2 && token.front() == '"' && token.back() == '"')
        token = token.substr(1, token.size() - 2);
      p += "/" + pointer_token(token);
    }
  }
  return p;
}

bool aggregate_message(const std::string& d) {
  return d.rfind("Failed to validate against schema associated with property", 0) == 0 ||
         d.rfind("Failed to validate item #", 0) == 0 ||
         d.rfind("Failed to validate against child schema", 0) == 0 ||
         d.rfind("Failed to validate against any child schemas", 0) == 0 ||
         d.rfind("Failed to validate against any schemas allowed by", 0) == 0 ||
         d.rfind("Failed to validate against schema associated with", 0) == 0;
}

// Says which constraint a value breaks, in words; empty if none of those we phrase.
std::string phrase(const json& s, const Json& v) {
  if (s.contains("type") && !type_matches(s["type"], v))
    return "expected " + describe_type(s) + ", got " + describe_value(v);
  if (s.contains("enum")) {
    bool found = false;
    std::vector<std::string> names;
    for (const auto& e : s["enum"]) {
      names.push_back(e.is_string() ? e.get<std::string>() : e.dump());
      if (Json::parse(e.dump()) == v) found = true;
    }
    if (!found) return "expected one of: " + join(names, ", ") + "; got " + describe_value(v);
  }
  if (v.is_number()) {
    const double x = v.get<double>();
    if (s.contains("minimum") && x < s["minimum"].get<double>())
      return "must be >= " + format_number(s["minimum"]) + " (got " + format_number(x) + ")";
    if (s.contains("exclusiveMinimum") && x <= s["exclusiveMinimum"].get<double>())
      return "must be > " + format_number(s["exclusiveMinimum"]) + " (got " + format_number(x) + ")";
    if (s.contains("maximum") && x > s["maximum"].get<double>())
      return "must be <= " + format_number(s["maximum"]) + " (got " + format_number(x) + ")";
    if (s.contains("exclusiveMaximum") && x >= s["exclusiveMaximum"].get<double>())
      return "must be < " + format_number(s["exclusiveMaximum"]) + " (got " + format_number(x) + ")";
  }
  if (v.is_array()) {
    const auto n = v.size();
    const long lo = s.value("minItems", -1L), hi = s.value("maxItems", -1L);
    if ((lo >= 0 && static_cast<long>(n) < lo) || (hi >= 0 && static_cast<long>(n) > hi)) {
      const auto items = [](long k) { return std::to_string(k) + (k == 1 ? " item" : " items"); };
      if (lo == hi) return "expected a list of " + items(lo) + ", got " + std::to_string(n);
      if (hi < 0) return "expected at least " + items(lo) + ", got " + std::to_string(n);
      return "expected " + std::to_string(std::max(lo, 0L)) + " to " + items(hi) + ", got " + std::to_string(n);
    }
  }
  if (v.is_string() && s.contains("pattern") &&
      !std::regex_search(v.get<std::string>(), std::regex(s["pattern"].get<std::string>())))
    return "'" + v.get<std::string>() + "' does not match the pattern " + s["pattern"].get<std::string>() +
           (s.contains("x-pattern-meaning") ? " (" + s["x-pattern-meaning"].get<std::string>() + ")" : "");
  return "";
}

}  // namespace

void validate_document(const Document& doc, const json& schema, const SchemaWalker& walker,
                       std::vector<Diagnostic>& errors) {
  valijson::Schema compiled;
  valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema);
  parser.populateSchema(schema_adapter, compiled);

  const json plain = json::parse(doc.root.dump());
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter doc_adapter(plain);
  if (validator.validate(compiled, doc_adapter, &results)) return;

  std::vector<Diagnostic> found;
  valijson::ValidationResults::Error e;
  std::vector<valijson::ValidationResults::Error> all;
  while (results.popError(e)) all.push_back(e);
  const bool only_aggregates =
      std::all_of(all.begin(), all.end(), [](const auto& x) { return aggregate_message(x.description); });
  for (const auto& err : all) {
    if (!only_aggregates && aggregate_message(err.description)) continue;
    const std::string pointer = context_to_pointer(err.context);
    static const std::regex missing("Missing required property '(.*)'\\.?");
    std::smatch m;
    if (std::regex_match(err.description, m, missing)) {
      const std::string p = pointer + "/" + pointer_token(m[1]);
      found.push_back({doc.value_mark(pointer), key_path(p), "required key is missing"});
      continue;
    }
    static const std::regex extra("Object contains a property that could not be validated.*: '(.*)'\\.?");
    if (std::regex_match(err.description, m, extra)) {
      const std::string p = pointer + "/" + pointer_token(m[1]);
      found.push_back({doc.key_mark(p), key_path(p), "unknown key '" + m[1].str() + "'"});
      continue;
    }
    std::string msg;
    const Json* value = nullptr;
    try {
      value = &doc.root.at(Json::json_pointer(pointer));
    } catch (const std::exception&) {
    }
    if (value) msg = phrase(walker.schema_at(doc.root, pointer), *value);
    if (msg.empty()) {
      msg = err.description;
      if (!msg.empty() && msg.back() == '.') msg.pop_back();
      if (!msg.empty()) msg[0] = static_cast<char>(std::tolower(msg[0]));
    }
    found.push_back({doc.value_mark(pointer), key_path(pointer), msg});
  }
  // Each problem once, in file order.
  std::stable_sort(found.begin(), found.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.mark.file, a.mark.line, a.mark.column) < std::tie(b.mark.file, b.mark.line, b.mark.column);
  });
  for (const auto& d : found)
    if (std::none_of(errors.begin(), errors.end(), [&](const Diagnostic& x) {
          return x.key_path == d.key_path && x.message == d.message;
        }))
      errors.push_back(d);
}

}  // namespace fish::cases
