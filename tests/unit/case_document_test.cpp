#include "fish/case/document.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace fish::cases;
namespace fs = std::filesystem;

namespace {
Document parse(const std::string& text) { return parse_yaml_document(text, "t.yaml"); }

std::string first_message(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.diagnostics().front().format();
  }
  return "";
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("fishkit_doc_test_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};
}  // namespace

TEST(Document, ScalarsAreTypedByYaml12CoreRules) {
  const Document d = parse("i: 3\nf: 2.5e-3\ns: hello\nq: '3'\nb: true\nn: ~\ne: T/500\ny: y\n");
  EXPECT_TRUE(d.root["i"].is_number_integer());
  EXPECT_DOUBLE_EQ(d.root["f"].get<double>(), 2.5e-3);
  EXPECT_EQ(d.root["s"], "hello");
  EXPECT_EQ(d.root["q"], "3");  // quoted stays a string
  EXPECT_EQ(d.root["b"], true);
  EXPECT_TRUE(d.root["n"].is_null());
  EXPECT_EQ(d.root["e"], "T/500");
  EXPECT_EQ(d.root["y"], "y");  // an axis name, not a boolean
}


// Found by mutating the examples' cases (2026-12-24): `-s params.Re=1e-308` ended in "internal
// error: stod" (std::stod throws for a subnormal, though it is a double).
TEST(Document, NumbersAtADoublesEdgesAreReadOrRefusedWithTheirPlace) {
  const Document d = parse("sub: 1e-310\nplus: +2.5\nint: +7\nbig: 123456789012345678901234567890\n");
  EXPECT_EQ(d.root["sub"].get<double>(), 1e-310);
  EXPECT_EQ(d.root["plus"].get<double>(), 2.5);
  EXPECT_EQ(d.root["int"].get<std::int64_t>(), 7);
  EXPECT_TRUE(d.root["big"].is_number_float());  // past 64 bits: a real
  EXPECT_DOUBLE_EQ(d.root["big"].get<double>(), 1.2345678901234568e29);
  EXPECT_EQ(first_message("a:\n  b: 1e-400\n"), "t.yaml:2:6: a.b: number out of a double's range: 1e-400");
  EXPECT_EQ(first_message("a: 1e400\n"), "t.yaml:1:4: a: number out of a double's range: 1e400");
  EXPECT_EQ(first_message("a: 1" + std::string(400, '0') + "\n"),
            "t.yaml:1:4: a: number out of a double's range: 1" + std::string(400, '0'));
}
TEST(Document, KeepsKeyOrder) {
  const Document d = parse("z: 1\na: 2\nm: 3\n");
  std::vector<std::string> keys;
  for (auto it = d.root.begin(); it != d.root.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"z", "a", "m"}));
}

TEST(Document, RejectsYaml11Booleans) {
  for (const char* word : {"yes", "No", "ON", "off"})
    EXPECT_NE(first_message(std::string("flag: ") + word + "\n").find("is not a boolean here"), std::string::npos)
        << word;
  EXPECT_EQ(parse("flag: 'yes'\n").root["flag"], "yes");  // quoted is fine
}

TEST(Document, RejectsDuplicateKeysWithBothLines) {
  EXPECT_EQ(first_message("a: 1\nb:\n  c: 1\n  c: 2\n"), "t.yaml:4:3: b.c: duplicate key 'c' (first defined at line 3)");
}

TEST(Document, MarksAreOneBased) {
  const Document d = parse("time:\n  dt: 0.1\nlist: [1, 2]\n");
  EXPECT_EQ(d.value_mark("/time/dt").line, 2);
  EXPECT_EQ(d.value_mark("/time/dt").column, 7);
  EXPECT_EQ(d.key_mark("/time/dt").column, 3);
  EXPECT_EQ(d.value_mark("/list/1").column, 11);
  // Unknown pointers fall back to the nearest ancestor.
  EXPECT_EQ(d.value_mark("/time/nothing").line, d.value_mark("/time").line);
}

TEST(Document, SyntaxErrorsHavePositions) {
  EXPECT_EQ(first_message("a: [1, 2\nb: 3\n").rfind("t.yaml:", 0), 0u);
  EXPECT_NE(first_message("a: [1, 2\n").find("YAML syntax error"), std::string::npos);
}

TEST(Document, ASyntaxErrorAfterATabInTheIndentationNamesTheTab) {
  // yaml-cpp's own words for these are "end of map not found" and "illegal tab ...".
  for (const char* text : {"a:\n  b: 1\n\tc: 2\n", "a: 1\n\tb: 2\n", "a:\n  b:\n  \t c: 2\n"}) {
    const std::string message = first_message(text);
    EXPECT_NE(message.find("indents with a tab: YAML indents with spaces only"), std::string::npos) << message;
  }
  EXPECT_NE(first_message("a:\n  b: 1\n\tc: 2\n").find("(line 3 indents with a tab"), std::string::npos);
  // A tab after the indentation is not the cause, nor one on a line after the error's.
  for (const char* text : {"a: [1,\t2\n", "a: b: c\n\tx: 1\n"})
    EXPECT_EQ(first_message(text).find("tab"), std::string::npos) << first_message(text);
}

TEST(Document, IncludesMergeDeeplyUnderOwnKeys) {
  TempDir dir;
  dir.write("base.yaml", "fluid: {density: 998, viscosity: 1e-6}\ntime: {dt: 1}\nlist: [1, 2, 3]\n");
  dir.write("sub/mid.yaml", "");
  fs::create_directories(dir.path / "sub");
  dir.write("sub/mid.yaml", "include: ../base.yaml\ntime: {end: 5}\n");
  dir.write("case.yaml", "include: sub/mid.yaml\nfluid: {density: 1000}\nlist: [9]\n");
  const Document d = load_yaml_document(dir.path / "case.yaml");
  EXPECT_EQ(d.root["fluid"]["density"], 1000);  // own key wins
  EXPECT_DOUBLE_EQ(d.root["fluid"]["viscosity"].get<double>(), 1e-6);  // merged from base
  EXPECT_EQ(d.root["time"]["dt"], 1);
  EXPECT_EQ(d.root["time"]["end"], 5);
  EXPECT_EQ(d.root["list"], Json::parse("[9]"));  // lists are replaced, not merged
  EXPECT_FALSE(d.root.contains("include"));
  // Marks point at the file that wrote the value.
  EXPECT_NE(d.value_mark("/fluid/viscosity").file.find("base.yaml"), std::string::npos);
  EXPECT_NE(d.value_mark("/fluid/density").file.find("case.yaml"), std::string::npos);
}

TEST(Document, IncludeCyclesAndMissingFilesAreErrors) {
  TempDir dir;
  dir.write("a.yaml", "include: b.yaml\n");
  dir.write("b.yaml", "include: [a.yaml]\n");
  dir.write("c.yaml", "include: nothere.yaml\n");
  EXPECT_THROW(load_yaml_document(dir.path / "a.yaml"), InputError);
  try {
    load_yaml_document(dir.path / "c.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

// What is there instead of a case file is said (a folder was told "no such file").
TEST(Document, WhatIsThereInsteadOfACaseFileIsSaid) {
  TempDir dir;
  fs::create_directories(dir.path / "folder");
  fs::create_symlink(dir.path / "gone.yaml", dir.path / "link.yaml");
  const auto message = [&](const fs::path& p) {
    try {
      load_yaml_document(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(dir.path / "folder"), (dir.path / "folder").string() + ": cannot open file: a folder, not a file");
  EXPECT_EQ(message(dir.path / "link.yaml"), (dir.path / "link.yaml").string() + ": cannot open file: a link to a file that is not there");
  EXPECT_EQ(message("/dev/null"), "/dev/null: cannot open file: not a regular file");
  EXPECT_EQ(message(dir.path / "none.yaml"), (dir.path / "none.yaml").string() + ": cannot open file: no such file");
  dir.write("c.yaml", "include: folder\n");
  EXPECT_EQ(message(dir.path / "c.yaml"), (dir.path / "c.yaml").string() + ":1:10: include: cannot include '" +
                                              (dir.path / "folder").string() + "': a folder, not a file");
}

TEST(Document, OverridesSetByPathIndexAndName) {
  Document d = parse("time: {dt: 1}\nbodies:\n  - {name: head, mass: 1}\n  - {name: tail, mass: 2}\n");
  auto created = apply_overrides(d, {parse_override("time.dt=0.5"), parse_override("bodies.1.mass=3"),
                                     parse_override("bodies.head.mass=T/2"), parse_override("time.end=4")});
  EXPECT_DOUBLE_EQ(d.root["time"]["dt"].get<double>(), 0.5);
  EXPECT_EQ(d.root["bodies"][1]["mass"], 3);
  EXPECT_EQ(d.root["bodies"][0]["mass"], "T/2");
  EXPECT_EQ(created, std::vector<std::string>{"/time/end"});
  EXPECT_EQ(d.value_mark("/time/dt").file, "<-s time.dt=0.5>");
}

// An override's empty value (or ~, null) is null, as the same key written empty in a file is, so
// that its refusal says "nothing (null)" (before 2026-12-24 it was an empty mapping: "got a
// mapping"); {} stays a mapping.
TEST(Document, AnOverrideOfNothingIsNull) {
  for (const char* text : {"time.dt=", "time.dt=~", "time.dt=null"}) {
    Document d = parse("time: {dt: 1}\n");
    apply_overrides(d, {parse_override(text)});
    EXPECT_TRUE(d.root["time"]["dt"].is_null()) << text;
  }
  Document d = parse("time: {dt: 1}\n");
  apply_overrides(d, {parse_override("time.dt={}")});
  EXPECT_TRUE(d.root["time"]["dt"].is_object());
}

// An override that replaces a mapping or a list marks the items it writes in its own text
// (columns counted in key=value), and none of the replaced items' marks in the file stay: an
// error in the new value points at the override, not at the line it replaced.
TEST(Document, AnOverriddenListIsMarkedInTheOverride) {
  Document d = parse("ib:\n  boundaries:\n    x: [inlet, outlet]\n    z: [slip, slip]\n");
  EXPECT_EQ(d.value_mark("/ib/boundaries/z/1").line, 4);
  apply_overrides(d, {parse_override("ib.boundaries={x: [inlet, outlett]}")});
  const SourceMark item = d.value_mark("/ib/boundaries/x/1");
  EXPECT_EQ(item.file, "<-s ib.boundaries={x: [inlet, outlett]}>");
  EXPECT_EQ(item.line, 1);
  EXPECT_EQ(item.column, 27);  // the o of outlett in ib.boundaries={x: [inlet, outlett]}
  EXPECT_EQ(d.value_mark("/ib/boundaries").file, item.file);
  // z is gone with the mapping it was in: its pointer falls back to the override's mark.
  EXPECT_EQ(d.value_mark("/ib/boundaries/z/1").file, item.file);
  EXPECT_EQ(d.value_mark("/ib").line, 2);  // the untouched parent keeps the file's mark
  try {
    apply_overrides(d, {parse_override("time.dt=[1")});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().front().mark.column, 9) << e.what();  // the value's start, after time.dt=
  }
}

// An override written in a file (a study's `set` entry, its text at line 7, column 6) is marked
// there, not in "<-s ...>", down to the item inside its value.
TEST(Document, AnOverrideWrittenInAFileIsMarkedThere) {
  Document d = parse("ib:\n  boundaries:\n    x: [inlet, outlet]\n");
  const SourceMark at{"study.yaml", 7, 6};
  apply_overrides(d, {parse_override("ib.boundaries={x: [inlet, outlett]}", at)});
  const SourceMark item = d.value_mark("/ib/boundaries/x/1");
  EXPECT_EQ(item.file, "study.yaml");
  EXPECT_EQ(item.line, 7);
  EXPECT_EQ(item.column, 32);  // 27 in the text, which starts at column 6
  EXPECT_EQ(d.value_mark("/ib/boundaries").line, 7);
  try {
    apply_overrides(d, {parse_override("time.dt=[1", at)});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().front().format().rfind("study.yaml:7:14: time.dt: ", 0), 0u) << e.what();
  }
  try {
    apply_overrides(d, {parse_override("ib.boundaries.x.9=slip", at)});  // past the list's end
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().front().format().rfind("study.yaml:7:6: ", 0), 0u) << e.what();
  }
}

TEST(Document, OverrideErrors) {
  Document d = parse("bodies:\n  - {name: head}\n");
  EXPECT_THROW(parse_override("time.dt"), InputError);
  EXPECT_THROW(apply_overrides(d, {parse_override("bodies.5.mass=1")}), InputError);
  // An index past 64 bits is past the end as well (it was "internal error: stoul").
  EXPECT_THROW(apply_overrides(d, {parse_override("bodies.99999999999999999999999.mass=1")}), InputError);
  EXPECT_THROW(apply_overrides(d, {parse_override("bodies.fin.mass=1")}), InputError);
  EXPECT_THROW(apply_overrides(d, {parse_override("bodies.0.name.x=1")}), InputError);
  EXPECT_THROW(apply_overrides(d, {parse_override("a.b=yes")}), InputError);
}

TEST(Document, DeepMerge) {
  Json a = Json::parse(R"({"x": {"y": 1, "z": 2}, "l": [1]})");
  deep_merge(a, Json::parse(R"({"x": {"z": 3, "w": 4}, "l": [2, 3]})"));
  EXPECT_EQ(a, Json::parse(R"({"x": {"y": 1, "z": 3, "w": 4}, "l": [2, 3]})"));
}

TEST(Document, KeyPathOfPointer) {
  EXPECT_EQ(key_path("/bodies/1/mass"), "bodies.1.mass");
  EXPECT_EQ(key_path(""), "");
  EXPECT_EQ(key_path("/a~1b"), "a/b");
}
