#include "fish/case/document.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>

#include "fish/case/number.hpp"

namespace fish::cases {

namespace fs = std::filesystem;

Document Document::subdocument(const std::string& pointer) const {
  Document d;
  d.root = root.at(Json::json_pointer(pointer));
  d.main_file_ = main_file_;
  for (const auto& [p, m] : marks_)
    if (p == pointer || p.rfind(pointer + "/", 0) == 0) d.marks_[p.substr(pointer.size())] = m;
  return d;
}

void Document::replace_marks(const std::string& pointer, NodeMark at, const Document& other,
                             const std::function<SourceMark(SourceMark)>& place) {
  for (auto it = marks_.begin(); it != marks_.end();) {
    if (it->first == pointer || it->first.rfind(pointer + "/", 0) == 0) it = marks_.erase(it);
    else ++it;
  }
  marks_[pointer] = std::move(at);
  for (const auto& [p, m] : other.marks_) {
    if (p.empty()) continue;
    marks_[pointer + p] = {place(m.key), place(m.value), m.quoted};
  }
}

NodeMark Document::mark(const std::string& pointer) const {
  std::string p = pointer;
  while (true) {
    auto it = marks_.find(p);
    if (it != marks_.end()) return it->second;
    if (p.empty()) return NodeMark{{main_file_, 1, 1}, {main_file_, 1, 1}, false};
    p = p.substr(0, p.rfind('/'));
  }
}

SourceMark Document::key_mark(const std::string& pointer) const {
  auto it = marks_.find(pointer);
  if (it != marks_.end() && it->second.key.line > 0) return it->second.key;
  return mark(pointer).value;
}

SourceMark Document::offset_mark(const std::string& pointer, int offset) const {
  const NodeMark m = mark(pointer);
  SourceMark at = m.value;
  if (at.column > 0) at.column += offset + (m.quoted ? 1 : 0);
  return at;
}

std::string key_path(const std::string& pointer) {
  std::string out;
  std::size_t i = 1;
  while (i <= pointer.size() && !pointer.empty()) {
    std::size_t j = pointer.find('/', i);
    if (j == std::string::npos) j = pointer.size();
    std::string token = pointer.substr(i, j - i);
    // unescape ~1 and ~0
    std::string t;
    for (std::size_t k = 0; k < token.size(); ++k) {
      if (token[k] == '~' && k + 1 < token.size()) {
        t += token[k + 1] == '1' ? '/' : '~';
        ++k;
      } else {
        t += token[k];
      }
    }
    if (!out.empty()) out += '.';
    out += t;
    i = j + 1;
  }
  return out;
}

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

void deep_merge(Json& base, const Json& overlay) {
  if (base.is_object() && overlay.is_object()) {
    for (auto it = overlay.begin(); it != overlay.end(); ++it) {
      if (base.contains(it.key())) deep_merge(base[it.key()], it.value());
      else base[it.key()] = it.value();
    }
  } else {
    base = overlay;
  }
}

namespace {

SourceMark to_mark(const std::string& file, const YAML::Mark& m) {
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

// YAML 1.2 core-schema scalars, with YAML 1.1 booleans refused.
Json convert_scalar(const YAML::Node& node, const SourceMark& mark, const std::string& pointer) {
  const std::string& text = node.Scalar();
  const std::string& tag = node.Tag();
  if (tag == "!" || tag == "tag:yaml.org,2002:str") return text;  // quoted or !!str
  if (tag != "?" && !tag.empty())
    throw InputError(mark, key_path(pointer), "unsupported YAML tag '" + tag + "'");
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL")
    return nullptr;
  if (text == "true") return true;
  if (text == "false") return false;
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  static const std::set<std::string> yaml11_booleans = {"yes", "no", "on", "off"};
  if (yaml11_booleans.count(lower) || lower == "true" || lower == "false")
    throw InputError(mark, key_path(pointer),
                     "'" + text + "' is not a boolean here: write true or false (quote it for a string)");
  static const std::regex integer(R"([-+]?[0-9]+)");
  static const std::regex real(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
  const bool is_integer = std::regex_match(text, integer);
  if (is_integer) {
    std::int64_t i = 0;
    const char* begin = text.data() + (text.front() == '+');  // from_chars takes no '+'
    const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), i);
    if (ec == std::errc() && end == text.data() + text.size()) return i;
  }
  if (is_integer || std::regex_match(text, real)) {  // an integer past 64 bits is a real
    const std::optional<double> v = parse_double(text);
    if (!v || !std::isfinite(*v))
      throw InputError(mark, key_path(pointer), "number out of a double's range: " + text);
    return *v;
  }
  static const std::regex special(R"([-+]?\.(inf|Inf|INF|nan|NaN|NAN))");
  if (std::regex_match(text, special))
    throw InputError(mark, key_path(pointer), "infinite or NaN values are not allowed ('" + text + "')");
  return text;
}

struct Loader {
  Document& doc;
  std::vector<fs::path> include_stack;  // canonical paths, for cycle detection

  Json convert(const YAML::Node& node, const std::string& file, const fs::path& dir,
               const std::string& pointer, const SourceMark& key_mark) {
    SourceMark vmark = to_mark(file, node.Mark());
    if (vmark.line == 0) vmark = key_mark;
    const bool quoted = node.IsScalar() && node.Tag() == "!";
    doc.set_mark(pointer, {key_mark, vmark, quoted});
    switch (node.Type()) {
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined:
        return nullptr;
      case YAML::NodeType::Scalar:
        return convert_scalar(node, vmark, pointer);
      case YAML::NodeType::Sequence: {
        Json out = Json::array();
        std::size_t i = 0;
        for (const auto& item : node) {
          const std::string p = pointer + "/" + std::to_string(i++);
          out.push_back(convert(item, file, dir, p, to_mark(file, item.Mark())));
        }
        return out;
      }
      case YAML::NodeType::Map:
        return convert_map(node, file, dir, pointer, vmark);
    }
    return nullptr;
  }

  Json convert_map(const YAML::Node& node, const std::string& file, const fs::path& dir,
                   const std::string& pointer, const SourceMark& vmark) {
    Json own = Json::object();
    std::map<std::string, SourceMark> seen;
    YAML::Node include_node;  // a handle (iterators yield temporaries: never keep their address)
    bool has_include = false;
    SourceMark include_mark;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const SourceMark kmark = to_mark(file, it->first.Mark());
      if (!it->first.IsScalar())
        throw InputError(kmark, key_path(pointer), "a mapping key must be a plain string");
      const std::string key = it->first.Scalar();
      const std::string p = pointer + "/" + pointer_token(key);
      if (auto s = seen.find(key); s != seen.end())
        throw InputError(kmark, key_path(p),
                         "duplicate key '" + key + "' (first defined at line " +
                             std::to_string(s->second.line) + ")");
      seen.emplace(key, kmark);
      // YAML 1.1's merge key, which YAML 1.2 (the case language's) dropped: yaml-cpp reads it
      // as a key named "<<", which the schema would call unknown.
      if (key == "<<")
        throw InputError(kmark, key_path(p),
                         "'<<' merges mappings in YAML 1.1 only; the case language is YAML 1.2: write the keys out, "
                         "or put the shared ones in a file and include it (man fishcase)");
      if (key == "include") {
        include_node = it->second;
        has_include = true;
        include_mark = kmark;
        continue;
      }
      own[key] = convert(it->second, file, dir, p, kmark);
    }
    if (!has_include) return own;

    // Includes first (in order), then this mapping's own keys over them.
    std::vector<std::pair<std::string, SourceMark>> files;
    const std::string ip = pointer + "/include";
    if (include_node.IsScalar()) {
      files.emplace_back(include_node.Scalar(), to_mark(file, include_node.Mark()));
    } else if (include_node.IsSequence()) {
      for (const auto& f : include_node) {
        if (!f.IsScalar())
          throw InputError(to_mark(file, f.Mark()), key_path(ip), "expected a file name");
        files.emplace_back(f.Scalar(), to_mark(file, f.Mark()));
      }
    } else {
      throw InputError(include_mark, key_path(ip), "expected a file name or a list of file names");
    }
    Json merged = Json::object();
    for (const auto& [name, mark] : files) {
      Json included = load_file(dir / name, pointer, mark, ip);
      if (!included.is_object())
        throw InputError(mark, key_path(ip), "included file '" + name + "' is not a mapping");
      deep_merge(merged, included);
    }
    // Re-record own marks: the included files recorded theirs for the same pointers.
    Json result = merged;
    deep_merge(result, own);
    remark(node, file, pointer);
    doc.set_mark(pointer, {doc.mark(pointer).key, vmark, false});
    return result;
  }

  // Own keys win over included ones: record their marks again.
  void remark(const YAML::Node& node, const std::string& file, const std::string& pointer) {
    if (!node.IsMap()) return;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key == "include") continue;
      const std::string p = pointer + "/" + pointer_token(key);
      const SourceMark kmark = to_mark(file, it->first.Mark());
      SourceMark vm = to_mark(file, it->second.Mark());
      if (vm.line == 0) vm = kmark;
      doc.set_mark(p, {kmark, vm, it->second.IsScalar() && it->second.Tag() == "!"});
      if (it->second.IsMap()) remark(it->second, file, p);
      else if (it->second.IsSequence()) remark_sequence(it->second, file, p);
    }
  }
  void remark_sequence(const YAML::Node& node, const std::string& file, const std::string& pointer) {
    std::size_t i = 0;
    for (const auto& item : node) {
      const std::string p = pointer + "/" + std::to_string(i++);
      const SourceMark m = to_mark(file, item.Mark());
      doc.set_mark(p, {m, m, item.IsScalar() && item.Tag() == "!"});
      if (item.IsMap()) remark(item, file, p);
      else if (item.IsSequence()) remark_sequence(item, file, p);
    }
  }

  Json load_file(const fs::path& path, const std::string& pointer, const SourceMark& from,
                 const std::string& from_pointer) {
    const std::string shown = path.lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      const fs::file_status link = fs::symlink_status(path, ec);
      const std::string why = fs::is_directory(path, ec) ? "a folder, not a file"
                              : fs::exists(path, ec)     ? "not a regular file"
                              : fs::is_symlink(link)     ? "a link to a file that is not there"
                                                         : "no such file";
      if (from.file.empty()) throw InputError({shown, 0, 0}, "", "cannot open file: " + why);
      throw InputError(from, key_path(from_pointer), "cannot include '" + shown + "': " + why);
    }
    const fs::path canonical = fs::weakly_canonical(path, ec);
    if (std::find(include_stack.begin(), include_stack.end(), canonical) != include_stack.end())
      throw InputError(from, key_path(from_pointer), "include cycle: '" + shown + "' includes itself");
    std::ifstream in(path, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    if (!in && !in.eof())
      throw InputError(from.file.empty() ? SourceMark{shown, 0, 0} : from, key_path(from_pointer),
                       "cannot read '" + shown + "'");
    include_stack.push_back(canonical);
    Json out = parse(buffer.str(), shown, path.parent_path(), pointer);
    include_stack.pop_back();
    return out;
  }

  // A tab in a line's indentation (an editor's) at or before the line of a syntax error is the
  // likely cause, which yaml-cpp's message ("end of map not found") does not say.
  static std::string tab_indent_hint(const std::string& text, int error_line) {
    std::istringstream lines(text);
    std::string line;
    for (int n = 0; n <= error_line && std::getline(lines, line); ++n) {
      const std::size_t indent = line.find_first_not_of(" \t");
      if (indent != std::string::npos && line.find('\t') < indent)
        return " (line " + std::to_string(n + 1) + " indents with a tab: YAML indents with spaces only)";
    }
    return "";
  }

  Json parse(const std::string& text, const std::string& name, const fs::path& dir,
             const std::string& pointer) {
    std::vector<YAML::Node> docs;
    try {
      docs = YAML::LoadAll(text);
    } catch (const YAML::ParserException& e) {
      throw InputError(to_mark(name, e.mark), key_path(pointer), "YAML syntax error: " + e.msg + tab_indent_hint(text, e.mark.line));
    }
    if (docs.size() > 1)
      throw InputError(to_mark(name, docs[1].Mark()), "",
                       "a case file holds one YAML document; a second one starts here");
    if (docs.empty() || docs[0].IsNull()) return Json::object();
    return convert(docs[0], name, dir, pointer, to_mark(name, docs[0].Mark()));
  }
};

}  // namespace

Document load_yaml_document(const fs::path& file) {
  Document doc;
  doc.set_main_file(file.lexically_normal().string());
  Loader loader{doc, {}};
  doc.root = loader.load_file(file, "", SourceMark{}, "");
  if (!doc.root.is_object())
    throw InputError(doc.value_mark(""), "", "a case must be a YAML mapping (key: value lines)");
  return doc;
}

Document parse_yaml_document(const std::string& text, const std::string& name) {
  Document doc;
  doc.set_main_file(name);
  Loader loader{doc, {}};
  doc.root = loader.parse(text, name, fs::current_path(), "");
  return doc;
}

Override parse_override(const std::string& argument, const std::optional<SourceMark>& at) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(at.value_or(SourceMark{"<-s " + argument + ">", 1, 1}), "",
                     "an override is written key.path=value");
  return {argument.substr(0, eq), argument.substr(eq + 1), at};
}

namespace {
std::vector<std::string> split_dots(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}
bool is_index(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), ::isdigit);
}
}  // namespace

std::vector<std::string> apply_overrides(Document& doc, const std::vector<Override>& overrides) {
  std::vector<std::string> created;
  for (const auto& o : overrides) {
    const std::string origin = "<-s " + o.text() + ">";
    const SourceMark mark = o.at.value_or(SourceMark{origin, 1, 1});
    // A mark in the value's own text (line 1) to its place: its column in key=value, and that
    // where the override was written.
    const auto place = [&](SourceMark m) {
      if (m.line == 1 && m.column > 0) m.column += static_cast<int>(o.key.size()) + 1;
      if (!o.at) return m;
      if (m.line <= 0) return *o.at;
      if (m.line == 1) m.column += o.at->column - 1;
      m.file = o.at->file, m.line += o.at->line - 1;
      return m;
    };
    const auto parts = split_dots(o.key);
    if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); }))
      throw InputError(mark, o.key, "an override key is a dotted path such as time.dt");
    Document v;
    try {
      v = parse_yaml_document(o.value, origin);
    } catch (const InputError& e) {
      Diagnostic d = e.diagnostics().front();
      d.key_path = o.key;
      d.mark = place(d.mark);
      throw InputError({d});
    }
    // An empty value, ~ or null is YAML's null, which a document's parse reads as an empty mapping
    // (an empty case file is one): the override's value stays null, and is refused as such.
    if (v.root.is_object() && v.root.empty() && YAML::Load(o.value).IsNull()) v.root = nullptr;
    Json* node = &doc.root;
    std::string pointer;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string& part = parts[i];
      const bool last = i + 1 == parts.size();
      if (node->is_array()) {
        std::size_t index = 0;
        if (is_index(part)) {
          // Too many digits for a size_t is past the end too (std::stoul would throw).
          if (std::from_chars(part.data(), part.data() + part.size(), index).ec != std::errc())
            index = std::numeric_limits<std::size_t>::max();
        } else {  // a list of named items: select by name
          auto it = std::find_if(node->begin(), node->end(), [&](const Json& item) {
            return item.is_object() && item.contains("name") && item["name"] == part;
          });
          if (it == node->end())
            throw InputError(mark, key_path(pointer), "no item named '" + part + "' in this list");
          index = static_cast<std::size_t>(it - node->begin());
        }
        if (index >= node->size())
          throw InputError(mark, key_path(pointer),
                           "index " + part + " is past the end of the list (" +
                               std::to_string(node->size()) + " items)");
        pointer += "/" + std::to_string(index);
        node = &(*node)[index];
      } else if (node->is_object() || node->is_null()) {
        if (node->is_null()) *node = Json::object();
        pointer += "/" + pointer_token(part);
        if (!node->contains(part)) {
          created.push_back(pointer);
          if (!last) (*node)[part] = Json::object();
        }
        node = &(*node)[part];
      } else {
        throw InputError(mark, key_path(pointer), "cannot set '" + part + "' inside a " +
                                                      std::string(node->type_name()));
      }
      if (last) {
        *node = v.root;
        // The value's own items (a flow list or mapping) are marked in the override's text.
        doc.replace_marks(pointer, {mark, mark, false}, v, place);
      }
    }
  }
  return created;
}

}  // namespace fish::cases
