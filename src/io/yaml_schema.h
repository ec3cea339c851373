#pragma once
// Strict YAML, io's reader of every YAML input (world, robot and sweep files): a YAML document
// as a plain tree whose every node knows its file:line:col, "--set dotted.key=value" overrides
// applied to that tree, and typed readers that check unknown keys, types and ranges and collect
// every error instead of stopping at the first, so that one pass reports all of a file's errors
// as "file:line:col: error: ...".
//
// Reading a file against a schema: parse_file() (or parse()) gives the tree; a MapView over a
// map checks its keys and reads typed values (number, integer, string, degrees, ...), and
// append_sorted() puts the diagnostics in file order. yaml-cpp appears only in yaml_schema.cc.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/diagnostics.h"
#include "core/math.h"
#include "io/input_limits.h"

namespace formsim::io::yaml {

struct Node {
  enum class Kind { null, scalar, sequence, map };

  // Defined out of line: Node holds pairs of itself, and clang 14 with libstdc++ 12 rejects the
  // cycle when an implicit (constexpr) default constructor must be defined while
  // std::pair<Node, Node> is still incomplete (seen building the fuzz targets with clang).
  Node();

  Kind kind = Kind::null;
  std::string text;                            // scalar: the text as written (unquoted)
  std::vector<Node> items;                     // sequence
  std::vector<std::pair<Node, Node>> entries;  // map: (key scalar, value), file order, unique keys
  SourceLocation loc;                          // 1-based; an override's nodes: file "--set ..."
  // scalar: written plainly. A quoted scalar ("7", '7') or one with a tag (!!str 7) is a string
  // in YAML, so it is not read as a number, an integer or a bool.
  bool plain = true;

  bool is_map() const { return kind == Kind::map; }
  bool is_sequence() const { return kind == Kind::sequence; }
  bool is_scalar() const { return kind == Kind::scalar; }
  bool is_null() const { return kind == Kind::null; }

  const Node* find(std::string_view key) const;
  Node* find(std::string_view key);
};

// "'abc'" for a scalar, else "an empty value", "a list", "a map".
std::string describe(const Node& node);

// "'text'" (built without the operator+(const char*, string&&) that trips GCC 12's -Wrestrict),
// the text escaped as by escape().
std::string quote(std::string_view s);

// `s` printable on one line: newline, tab and carriage return as \n, \t, \r; other control
// bytes and bytes that are not valid UTF-8 as \xHH; valid UTF-8 as it is.
std::string escape(std::string_view s);

// Why `s` cannot be a string of the model ("a NUL byte at byte 3", "invalid UTF-8 at byte 5"),
// or nullopt when it is valid UTF-8 without NUL bytes.
std::optional<std::string> text_problem(std::string_view s);

// "line:col" of a location in its own file, or "file:line:col" when it lies in another file.
std::string location_text(const SourceLocation& loc, const std::string& relative_to_file);

// Parses the text of one YAML document (`file` names it in locations). Syntax errors, duplicate
// keys (the later one is dropped), non-scalar keys, multiple documents, scalars that are not
// valid UTF-8 or hold a NUL byte, and a document of more than limits.yaml_nodes nodes (an alias
// counted at every use) are reported.
std::optional<Node> parse(const std::string& text, const std::string& file, Diagnostics& diags,
                          const InputLimits& limits = {});
// The whole of a regular file of at most max_bytes. Anything else (missing, a directory, a FIFO
// or device, which are never opened, so never block; too big; unreadable) is an error located at
// the file ("f: error: not a regular file").
std::optional<std::string> read_text_file(const std::filesystem::path& path,
                                          std::uintmax_t max_bytes, Diagnostics& diags);
// As parse(), reading the file first with read_text_file (limits.yaml_file_bytes).
std::optional<Node> parse_file(const std::filesystem::path& path, Diagnostics& diags,
                               const InputLimits& limits = {});

// The file slot of diagnostics about an override: "--set <override text>".
std::string override_origin(const std::string& override_text);

// Applies one "dotted.key=value" to `root` (a map): path components name map keys or, in lists,
// 0-based indices (an index equal to the length appends). Missing maps/lists on the way are
// created. The value is parsed as YAML (a scalar, or a flow list/map). Every node the override
// creates is located at override_origin(text), so that a schema error caused by an override is
// reported against it. Malformed overrides and paths through scalars are errors.
// `id_keyed_maps` are the dotted paths of maps keyed by numbers ("controller.robots"): one
// created there is a map, not a list, although the next component is numeric.
void apply_override(Node& root, const std::string& override_text, Diagnostics& diags,
                    const std::vector<std::string>& id_keyed_maps = {});

// A numeric interval; unbounded sides are absent.
struct Range {
  std::optional<double> lo;
  std::optional<double> hi;
  bool lo_inclusive = true;
  bool hi_inclusive = true;

  static Range any() { return {}; }
  static Range gt(double v) { return {v, std::nullopt, false, true}; }
  static Range ge(double v) { return {v, std::nullopt, true, true}; }
  static Range closed(double a, double b) { return {a, b, true, true}; }
  static Range open(double a, double b) { return {a, b, false, false}; }
  static Range open_closed(double a, double b) { return {a, b, false, true}; }

  bool contains(double v) const;
  // ">= 16", "> 0", "in (0, 170)", "in [16, 4096]".
  std::string describe() const;
};

// The whole of `s` as a decimal integer (an optional leading '+'), else nullopt.
std::optional<long long> parse_integer(std::string_view s);

// Shortest decimal text that reads back as v ("0.1", "240", "1e-06").
std::string format_number(double v);

// Node-level typed reads. `path` is the dotted name used in messages ("camera.width"). Each
// reports its error into diags at the node and returns nullopt on failure.
std::optional<double> read_number(const Node& n, const std::string& path, const Range& r,
                                  Diagnostics& diags);
std::optional<int> read_int(const Node& n, const std::string& path, const Range& r,
                            Diagnostics& diags);
std::optional<bool> read_bool(const Node& n, const std::string& path, Diagnostics& diags);
std::optional<std::string> read_string(const Node& n, const std::string& path, Diagnostics& diags);
// A list of exactly `size` numbers, each in r.
std::optional<std::vector<double>> read_numbers(const Node& n, const std::string& path,
                                                std::size_t size, const Range& r,
                                                Diagnostics& diags);
// A list of any length (each element in r); elements failing are reported, the rest kept.
std::optional<std::vector<double>> read_number_list(const Node& n, const std::string& path,
                                                    const Range& r, Diagnostics& diags);
// The node must be a list; reports "expected a list for ..." otherwise.
const Node* as_list(const Node& n, const std::string& path, Diagnostics& diags);

// "camera" + "width" -> "camera.width"; "" + "name" -> "name".
std::string join_path(const std::string& parent, std::string_view key);
// "in 'camera'" or, for the document root, "at top level".
std::string where_in(const std::string& path);

// A map being read against its schema: construction checks that the node is a map and that
// every key in it is one of `keys` (in file order); the typed getters read optional keys and
// leave `out` untouched when the key is absent.
class MapView {
 public:
  MapView() = default;  // not valid
  MapView(const Node& node, std::string path, std::vector<std::string_view> keys,
          Diagnostics& diags);

  bool valid() const { return node_ != nullptr; }
  const Node* node() const { return node_; }
  const std::string& path() const { return path_; }
  const SourceLocation& loc() const;
  std::string path_of(std::string_view key) const { return join_path(path_, key); }

  const Node* get(std::string_view key) const;  // nullptr when absent (or view not valid)
  bool has(std::string_view key) const { return get(key) != nullptr; }
  // Location of a key's value, else of this map.
  const SourceLocation& loc_of(std::string_view key) const;
  // Reports "missing required key" at this map when absent; returns presence.
  bool require(std::string_view key) const;

  // Each returns true when the key is present and valid (out written), false otherwise.
  bool number(std::string_view key, double& out, const Range& r = Range::any()) const;
  // Reads degrees (range checked in degrees) and stores radians.
  bool degrees(std::string_view key, double& out_rad, const Range& r_deg = Range::any()) const;
  bool integer(std::string_view key, int& out, const Range& r = Range::any()) const;
  bool boolean(std::string_view key, bool& out) const;
  bool string(std::string_view key, std::string& out) const;
  bool vec2(std::string_view key, Vec2& out, const Range& each = Range::any()) const;
  bool vec3(std::string_view key, Vec3& out, const Range& each = Range::any()) const;
  // A child map (not valid when absent or not a map; the latter is reported).
  MapView map(std::string_view key, std::vector<std::string_view> keys) const;
  // A child list (nullptr when absent or not a list; the latter is reported).
  const Node* list(std::string_view key) const;

  Diagnostics& diags() const { return *diags_; }

 private:
  const Node* node_ = nullptr;
  std::string path_;
  std::vector<std::string_view> keys_;
  Diagnostics* diags_ = nullptr;
};

// Appends `local` to `out`, grouped by file (first the files in `file_order`, then the others
// in order of first appearance) and, within a file, sorted by line:col (stable; diagnostics
// without a line last), so that errors read in file order whatever order they were found in.
void append_sorted(const Diagnostics& local, const std::vector<std::string>& file_order,
                   Diagnostics& out);

}  // namespace formsim::io::yaml
