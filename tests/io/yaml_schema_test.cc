// The strict YAML layer on its own: locations, types, ranges, unknown and duplicate keys.
#include "io/yaml_schema.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace formsim::io::yaml {
namespace {

Node parse_ok(const std::string& text) {
  Diagnostics d;
  auto n = parse(text, "t.yaml", d);
  EXPECT_TRUE(n.has_value());
  EXPECT_TRUE(d.ok()) << d.format_all();
  return n.value_or(Node{});
}

TEST(YamlSchema, LocationsAreOneBased) {
  const Node root = parse_ok("# c\na: 1\nb:\n  c: [x, y]\n");
  ASSERT_TRUE(root.is_map());
  EXPECT_EQ(root.entries[0].first.loc.line, 2);
  EXPECT_EQ(root.entries[0].first.loc.col, 1);
  EXPECT_EQ(root.entries[0].second.loc.col, 4);
  const Node* c = root.find("b")->find("c");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->loc.line, 4);
  EXPECT_EQ(c->loc.col, 6);
  EXPECT_EQ(c->items[1].loc.col, 10);
  EXPECT_EQ(c->items[1].loc.file, "t.yaml");
}

// Regression (fuzz/world_loader_fuzz): yaml-cpp's LoadAll loops forever, growing memory, on a
// ',' where a document's node belongs; it is an error at the ','.
TEST(YamlSchema, StrayCommaIsAnErrorNotAHang) {
  for (const auto& [text, where] :
       std::vector<std::pair<std::string, std::string>>{{",", "t.yaml:1:1"},
                                                        {"\n ,\n", "t.yaml:2:2"},
                                                        {"# c\n , s: a: {b: c}\n", "t.yaml:2:2"},
                                                        {"a: 1\n---\n,\n", "t.yaml:3:1"}}) {
    Diagnostics d;
    EXPECT_FALSE(parse(text, "t.yaml", d).has_value()) << text;
    EXPECT_EQ(d.format_all(), where + ": error: invalid YAML: unexpected ','\n") << text;
  }
  // A ',' inside a flow collection or a scalar is still fine.
  EXPECT_EQ(parse_ok("a: [1, 2]\nb: x, y\n").find("b")->text, "x, y");
}

TEST(YamlSchema, EmptyValueIsLocatedAtItsKey) {
  const Node root = parse_ok("a:\nb: 2\n");
  EXPECT_TRUE(root.find("a")->is_null());
  EXPECT_EQ(root.find("a")->loc.line, 1);
}

TEST(YamlSchema, TypedReads) {
  const Node root = parse_ok(
      "n: 1.5e2\ni: -3\nb: false\ns: hello\nv: [1, 2, 3]\nbad_i: 2.5\nbad_b: yes\nbad_n: .inf\n"
      "m: {x: 1}\n");
  Diagnostics d;
  const MapView v(root, "", {"n", "i", "b", "s", "v", "bad_i", "bad_b", "bad_n", "m"}, d);
  double n = 0;
  int i = 0;
  bool b = true;
  std::string s;
  Vec3 vec;
  EXPECT_TRUE(v.number("n", n));
  EXPECT_EQ(n, 150.0);
  EXPECT_TRUE(v.integer("i", i));
  EXPECT_EQ(i, -3);
  EXPECT_TRUE(v.boolean("b", b));
  EXPECT_FALSE(b);
  EXPECT_TRUE(v.string("s", s));
  EXPECT_EQ(s, "hello");
  EXPECT_TRUE(v.vec3("v", vec));
  EXPECT_EQ(vec, Vec3(1, 2, 3));
  EXPECT_TRUE(d.ok()) << d.format_all();

  EXPECT_FALSE(v.integer("bad_i", i));
  EXPECT_FALSE(v.boolean("bad_b", b));
  EXPECT_FALSE(v.number("bad_n", n));
  EXPECT_FALSE(v.string("m", s));
  Vec2 v2(0, 0);
  EXPECT_FALSE(v.vec2("v", v2));
  EXPECT_EQ(d.format_all(),
            "t.yaml:6:8: error: expected an integer for 'bad_i', got '2.5'\n"
            "t.yaml:7:8: error: expected true or false for 'bad_b', got 'yes'\n"
            "t.yaml:8:8: error: expected a number for 'bad_n', got '.inf'\n"
            "t.yaml:9:4: error: expected a string for 'm', got a map\n"
            "t.yaml:5:4: error: expected a list of 2 numbers for 'v', got 3 elements\n");
  // Absent keys leave the default in place.
  double untouched = 7;
  EXPECT_FALSE(MapView(root, "", {"zz", "n", "i", "b", "s", "v", "bad_i", "bad_b", "bad_n", "m"}, d)
                   .number("zz", untouched));
  EXPECT_EQ(untouched, 7);
}

TEST(YamlSchema, RangesNameTheBrokenBound) {
  EXPECT_EQ(Range::open(0, 170).describe(), "in (0, 170)");
  EXPECT_EQ(Range::closed(16, 4096).describe(), "in [16, 4096]");
  EXPECT_EQ(Range::gt(0).describe(), "> 0");
  EXPECT_EQ(Range::ge(1).describe(), ">= 1");
  const Node root = parse_ok("a: 0\nb: 170\nc: 0.5\n");
  Diagnostics d;
  const MapView v(root, "s", {"a", "b", "c"}, d);
  double x = 0;
  EXPECT_FALSE(v.number("a", x, Range::open(0, 170)));
  EXPECT_FALSE(v.number("b", x, Range::open(0, 170)));
  EXPECT_TRUE(v.number("c", x, Range::open(0, 1)));
  EXPECT_EQ(d.format_all(),
            "t.yaml:1:4: error: 's.a' must be > 0, got 0\n"
            "t.yaml:2:4: error: 's.b' must be < 170, got 170\n");
}

TEST(YamlSchema, UnknownKeysAndMissingRequired) {
  const Node root = parse_ok("sec:\n  a: 1\n  zz: 2\n");
  Diagnostics d;
  const MapView top(root, "", {"sec"}, d);
  const MapView sec = top.map("sec", {"a", "b"});
  EXPECT_FALSE(sec.require("b"));
  EXPECT_EQ(d.format_all(),
            "t.yaml:3:3: error: unknown key 'zz' in 'sec' (expected one of: a, b)\n"
            "t.yaml:2:3: error: missing required key 'b' in 'sec'\n");
}

TEST(YamlSchema, SyntaxErrorsDuplicatesAndDocuments) {
  Diagnostics d;
  EXPECT_FALSE(parse("a: [1, 2\n", "t.yaml", d).has_value());
  EXPECT_EQ(d.items().size(), 1u);
  EXPECT_EQ(d.items()[0].where.line, 2);
  EXPECT_EQ(d.items()[0].message.rfind("invalid YAML: ", 0), 0u);

  Diagnostics d2;
  const auto n = parse("a: 1\nb: 2\na: 3\n", "t.yaml", d2);
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(d2.format_all(), "t.yaml:3:1: error: duplicate key 'a' at top level (first at 1:1)\n");
  EXPECT_EQ(n->find("a")->text, "1");  // the first one is kept
  EXPECT_EQ(n->entries.size(), 2u);

  Diagnostics d3;
  parse("a: 1\n---\nb: 2\n", "t.yaml", d3);
  EXPECT_EQ(d3.items().size(), 1u);
}

TEST(YamlSchema, OverridesCreateAndReplace) {
  Node root = parse_ok("a: {b: 1}\nl: [1, 2]\n");
  Diagnostics d;
  apply_override(root, "a.b=5", d);
  apply_override(root, "a.c.d=x", d);
  apply_override(root, "l.1=7", d);
  apply_override(root, "l.2=8", d);
  apply_override(root, "new.0.k=true", d);
  EXPECT_TRUE(d.ok()) << d.format_all();
  EXPECT_EQ(root.find("a")->find("b")->text, "5");
  EXPECT_EQ(root.find("a")->find("b")->loc.file, "--set a.b=5");
  EXPECT_EQ(root.find("a")->find("c")->find("d")->text, "x");
  ASSERT_EQ(root.find("l")->items.size(), 3u);
  EXPECT_EQ(root.find("l")->items[1].text, "7");
  EXPECT_EQ(root.find("l")->items[2].text, "8");
  ASSERT_TRUE(root.find("new")->is_sequence());
  EXPECT_EQ(root.find("new")->items[0].find("k")->text, "true");
}

TEST(YamlSchema, DiagnosticsAreSortedPerFile) {
  Diagnostics local;
  local.error({"w.yaml", 5, 1}, "e5");
  local.error({"r.yaml", 2, 1}, "r2");
  local.error({"w.yaml", 2, 9}, "e2b");
  local.error({"--set x=1", 0, 0}, "s");
  local.error({"w.yaml", 2, 3}, "e2a");
  local.error({"w.yaml", 0, 0}, "e0");
  Diagnostics out;
  append_sorted(local, {"--set x=1", "w.yaml"}, out);
  std::string order;
  for (const auto& d : out.items()) order += d.message + " ";
  EXPECT_EQ(order, "s e2a e2b e5 e0 r2 ");
}

// A string that is not UTF-8 would reach summary.json and throw there, after the whole trial.
TEST(YamlSchema, InvalidUtf8AndNulBytesAreLocatedErrors) {
  Diagnostics d;
  parse("a: ok\nname: caf\xe9\nb: \"x\\0y\"\n\xff: 1\nc: \xe2\x82\xac\n", "t.yaml", d);
  Diagnostics sorted;
  append_sorted(d, {"t.yaml"}, sorted);
  const std::string all = sorted.format_all();
  EXPECT_NE(all.find("t.yaml:2:7: error: the value of 'name' has invalid UTF-8 at byte 4"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("t.yaml:3:4: error: the value of 'b' has a NUL byte at byte 2"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("t.yaml:4:1: error: a key at top level has invalid UTF-8"), std::string::npos)
      << all;
  EXPECT_EQ(sorted.items().size(), 3u) << all;  // the euro sign is valid UTF-8
  for (const auto& dg : sorted.items()) EXPECT_TRUE(!text_problem(dg.message)) << dg.message;
}

// A quoted scalar or one with a tag is a string in YAML: where a number, an integer or a bool is
// expected it is an error, not silently converted.
TEST(YamlSchema, QuotedOrTaggedScalarsAreNotNumbers) {
  const Node root = parse_ok("n: \"7\"\ni: !!str 5\nb: 'true'\nok_n: 7\nok_s: \"7\"\nt: !!int 3\n");
  Diagnostics d;
  const MapView v(root, "", {"n", "i", "b", "ok_n", "ok_s", "t"}, d);
  double n = 0;
  int i = 0;
  bool b = false;
  std::string s;
  EXPECT_FALSE(v.number("n", n));
  EXPECT_FALSE(v.integer("i", i));
  EXPECT_FALSE(v.boolean("b", b));
  EXPECT_FALSE(v.integer("t", i));  // any explicit tag: numbers are written plainly
  EXPECT_TRUE(v.number("ok_n", n));
  EXPECT_TRUE(v.string("ok_s", s));
  EXPECT_EQ(s, "7");
  const std::string all = d.format_all();
  EXPECT_NE(all.find("t.yaml:1:4: error: expected a number for 'n', got the string '7' (quoted "
                     "or tagged)"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("t.yaml:2:4: error: expected an integer for 'i'"), std::string::npos) << all;
  EXPECT_NE(all.find("t.yaml:3:4: error: expected true or false for 'b'"), std::string::npos)
      << all;
  EXPECT_EQ(d.items().size(), 4u) << all;
}

// An error is one line: a value holding a newline (or another control byte) is echoed escaped.
TEST(YamlSchema, EchoedValuesAreEscapedOntoOneLine) {
  const Node root = parse_ok("n: \"1\\n2\"\n\"k\\tx\": 1\nm: \"a\\r\\x01b\"\n");
  Diagnostics d;
  const MapView v(root, "", {"n", "m"}, d);
  double n = 0;
  v.number("n", n);
  v.number("m", n);
  Diagnostics sorted;
  append_sorted(d, {"t.yaml"}, sorted);
  const std::string all = sorted.format_all();
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 3) << all;
  EXPECT_NE(all.find("got the string '1\\n2'"), std::string::npos) << all;
  EXPECT_NE(all.find("unknown key 'k\\tx'"), std::string::npos) << all;
  EXPECT_NE(all.find("'a\\r\\x01b'"), std::string::npos) << all;
  EXPECT_EQ(escape("caf\xc3\xa9 \xff"), "caf\xc3\xa9 \\xFF");
}

// Inputs must be regular files, checked before opening: opening a FIFO would block.
TEST(YamlSchema, OnlyRegularFilesAreRead) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("formsim_yaml_files_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = dir / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const std::filesystem::path& p : {fifo, dir, std::filesystem::path("/dev/null")}) {
    Diagnostics d;
    EXPECT_FALSE(parse_file(p, d));
    EXPECT_EQ(d.format_all(), p.string() + ": error: not a regular file\n");
  }
  Diagnostics d;
  EXPECT_FALSE(parse_file(dir / "missing.yaml", d));
  EXPECT_EQ(d.format_all(), (dir / "missing.yaml").string() +
                                ": error: cannot read file: No such file or directory\n");
  std::filesystem::remove_all(dir);
}

TEST(YamlSchema, FileSizeAndNodeLimits) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("formsim_yaml_limits_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto f = dir / "big.yaml";
  std::ofstream(f) << "a: [" << std::string(2000, '1') << "]\n";
  InputLimits small;
  small.yaml_file_bytes = 1000;
  Diagnostics d;
  EXPECT_FALSE(parse_file(f, d, small));
  EXPECT_EQ(d.format_all(), f.string() +
                                ": error: the file has 2006 bytes, more than the limit of 1000 "
                                "(formsim run --no-limits lifts the limits)\n");
  Diagnostics ok;
  EXPECT_TRUE(parse_file(f, ok));
  EXPECT_TRUE(ok.ok()) << ok.format_all();
  std::filesystem::remove_all(dir);

  // A "billion laughs" document: 9 levels of 9 aliases each, 9^9 nodes once walked.
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    const char prev = static_cast<char>(c - 1);
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int k = 0; k < 9; ++k) bomb += std::string(k ? ", *" : "*") + prev;
    bomb += "]\n";
  }
  Diagnostics b;
  parse(bomb, "bomb.yaml", b);
  EXPECT_EQ(b.items().size(), 1u);
  EXPECT_NE(b.format_all().find("more nodes than the limit of 1000000 (aliases count at every "
                                "use) (formsim run --no-limits lifts the limits)"),
            std::string::npos)
      << b.format_all();
}

}  // namespace
}  // namespace formsim::io::yaml
