// A YAML case file read into JSON, with the source position of every node kept.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/case/diagnostic.hpp"

namespace fish::cases {

using Json = nlohmann::ordered_json;  // keeps the order keys were written in

// Where a node came from: its key (for object members) and its value.
struct NodeMark {
  SourceMark key;
  SourceMark value;
  bool quoted = false;  // the value was a quoted scalar (its text starts one column later)
};

class Document {
 public:
  Json root = Json::object();

  // Marks by JSON pointer ("" for the root, "/time/dt").
  void set_mark(const std::string& pointer, NodeMark mark) { marks_[pointer] = std::move(mark); }
  // The mark of the node, or of its nearest ancestor that has one.
  NodeMark mark(const std::string& pointer) const;
  SourceMark value_mark(const std::string& pointer) const { return mark(pointer).value; }
  SourceMark key_mark(const std::string& pointer) const;
  // The position of the character at offset (0-based) inside a scalar value's text.
  SourceMark offset_mark(const std::string& pointer, int offset) const;

  // The node at pointer as a document of its own, with its marks (a case inlined in a study).
  Document subdocument(const std::string& pointer) const;
  // The marks of a node replaced by other's root: those at and below pointer dropped, pointer
  // marked at, and other's marks below its root taken over below pointer, each moved by place
  // (an override's value parsed on its own: to its columns in key=value, and where that was written).
  void replace_marks(const std::string& pointer, NodeMark at, const Document& other,
                     const std::function<SourceMark(SourceMark)>& place);

  const std::string& main_file() const { return main_file_; }
  void set_main_file(std::string f) { main_file_ = std::move(f); }

 private:
  std::map<std::string, NodeMark> marks_;
  std::string main_file_;
};

// "/bodies/1/mass" -> "bodies.1.mass"
std::string key_path(const std::string& pointer);
// Escapes one reference token of a JSON pointer (~ and /).
std::string pointer_token(const std::string& key);

// Reads a YAML file into a Document: scalars typed by YAML 1.2 core rules, but yes/no/on/off
// rejected as booleans, duplicate keys rejected, `include:` (a file or a list of files, relative
// to the including file) deep-merged under the including mapping's own keys. Throws InputError.
Document load_yaml_document(const std::filesystem::path& file);
// The same from text (for tests and for -s values); name is used in messages.
Document parse_yaml_document(const std::string& text, const std::string& name);

// One -s override: "a.b.c=value" (value parsed as a YAML scalar, or a flow sequence/mapping).
struct Override {
  std::string key;    // dotted path; array items by index or, in lists of named items, by name
  std::string value;  // YAML text
  // Where the key=value text was written, at its first character (a study's `set` entry, one
  // line); none for -s, whose messages name "<-s key=value>" itself.
  std::optional<SourceMark> at;
  std::string text() const { return key + "=" + value; }
};
// Throws InputError on "a.b" without '=' (at the mark at, if given).
Override parse_override(const std::string& argument, const std::optional<SourceMark>& at = std::nullopt);

// Applies overrides in order; returns the JSON pointers of the keys they created (an override
// may only create a key the schema defines: the caller checks that).
std::vector<std::string> apply_overrides(Document& doc, const std::vector<Override>& overrides);

// Deep merge: objects member by member, everything else replaced by overlay.
void deep_merge(Json& base, const Json& overlay);

}  // namespace fish::cases
