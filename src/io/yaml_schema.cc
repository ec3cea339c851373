#include "io/yaml_schema.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace formsim::io::yaml {
namespace {

constexpr int kMaxDepth = 128;

SourceLocation loc_from_mark(const YAML::Mark& m, const std::string& file) {
  if (m.line < 0 || m.column < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

std::string key_list(const std::vector<std::string_view>& keys) {
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (i > 0) s += ", ";
    s += keys[i];
  }
  return s;
}

// The node budget of one conversion: yaml-cpp shares an aliased node, so a small document can
// stand for billions of nodes once walked.
struct Walk {
  std::size_t limit;
  std::size_t nodes_left = limit;
  bool reported = false;
};

// Converts a yaml-cpp tree. `fixed` (when set) locates every node there (override values).
Node convert(const YAML::Node& y, const std::string& file, const std::string& path,
             const SourceLocation* fixed, int depth, Walk& walk, Diagnostics& diags) {
  Node n;
  n.loc = fixed ? *fixed : loc_from_mark(y.Mark(), file);
  if (walk.nodes_left == 0) {
    if (!walk.reported)
      diags.error(n.loc, "the YAML document has more nodes than the limit of " +
                             std::to_string(walk.limit) + " (aliases count at every use)" +
                             kLiftLimits);
    walk.reported = true;
    return n;
  }
  --walk.nodes_left;
  if (depth > kMaxDepth) {
    diags.error(n.loc, "YAML nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    return n;
  }
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      n.kind = Node::Kind::null;
      break;
    case YAML::NodeType::Scalar:
      n.kind = Node::Kind::scalar;
      n.text = y.Scalar();
      // yaml-cpp tags a plain scalar "?", a quoted one "!", an explicit tag by its name.
      n.plain = y.Tag() == "?";
      if (const auto problem = text_problem(n.text))
        diags.error(n.loc, "the value of " + quote(path) + " has " + *problem);
      break;
    case YAML::NodeType::Sequence: {
      n.kind = Node::Kind::sequence;
      std::size_t i = 0;
      for (const auto& item : y) {
        n.items.push_back(
            convert(item, file, join_path(path, std::to_string(i)), fixed, depth + 1, walk, diags));
        ++i;
      }
      break;
    }
    case YAML::NodeType::Map: {
      n.kind = Node::Kind::map;
      for (const auto& kv : y) {
        Node key;
        key.loc = fixed ? *fixed : loc_from_mark(kv.first.Mark(), file);
        if (!kv.first.IsScalar()) {
          diags.error(key.loc, "map keys must be plain names " + where_in(path));
          continue;
        }
        key.kind = Node::Kind::scalar;
        key.text = kv.first.Scalar();
        if (const auto problem = text_problem(key.text)) {
          diags.error(key.loc, "a key " + where_in(path) + " has " + *problem);
          continue;
        }
        const auto dup = std::find_if(n.entries.begin(), n.entries.end(),
                                      [&](const auto& e) { return e.first.text == key.text; });
        if (dup != n.entries.end()) {
          std::string msg = "duplicate key '" + key.text + "' " + where_in(path);
          if (dup->first.loc.line > 0)
            msg += " (first at " + location_text(dup->first.loc, key.loc.file) + ")";
          diags.error(key.loc, std::move(msg));
          continue;
        }
        Node value =
            convert(kv.second, file, join_path(path, key.text), fixed, depth + 1, walk, diags);
        // yaml-cpp locates an empty value at the next token; the key is the better place.
        if (value.is_null()) value.loc = key.loc;
        n.entries.emplace_back(std::move(key), std::move(value));
      }
      break;
    }
  }
  return n;
}

bool is_index(std::string_view s) {
  return !s.empty() && s.size() < 10 &&
         std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<std::string> split_dotted(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::optional<double> parse_double(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Reports the bound that v breaks ("'camera.width' must be >= 16, got 4").
bool check_range(const Node& n, const std::string& path, double v, const Range& r,
                 Diagnostics& diags) {
  if (r.contains(v)) return true;
  Range bound = r;
  if (r.lo && (r.lo_inclusive ? v < *r.lo : v <= *r.lo))
    bound.hi.reset();
  else
    bound.lo.reset();
  diags.error(n.loc, quote(path) + " must be " + bound.describe() + ", got " + escape(n.text));
  return false;
}

}  // namespace

Node::Node() = default;

const Node* Node::find(std::string_view key) const {
  for (const auto& e : entries)
    if (e.first.text == key) return &e.second;
  return nullptr;
}

Node* Node::find(std::string_view key) {
  for (auto& e : entries)
    if (e.first.text == key) return &e.second;
  return nullptr;
}

std::string describe(const Node& node) {
  switch (node.kind) {
    case Node::Kind::null:
      return "an empty value";
    case Node::Kind::scalar:
      // A number in quotes or with a tag is a string: say so, since it looks like a number.
      return node.plain ? quote(node.text)
                        : "the string " + quote(node.text) + " (quoted or tagged)";
    case Node::Kind::sequence:
      return "a list";
    case Node::Kind::map:
      return "a map";
  }
  return "?";
}

std::string location_text(const SourceLocation& loc, const std::string& relative_to_file) {
  std::string s;
  if (loc.file != relative_to_file || loc.line == 0) s = loc.file;
  if (loc.line > 0) {
    if (!s.empty()) s += ':';
    s += std::to_string(loc.line) + ':' + std::to_string(loc.col);
  }
  return s;
}

namespace {

// Where each document starts, and nothing else, from yaml-cpp's event parser.
struct DocumentStarts : YAML::EventHandler {
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// yaml-cpp 0.7's LoadAll never returns on a ',' where a document's node belongs (",", "a:
// 1\n---\n,"): the parser yields an empty document without consuming the ',', again and again,
// growing memory (found by fuzz/world_loader_fuzz). Walks the documents first and returns where one
// starts at the very place the previous one did, so that LoadAll only sees text it finishes.
std::optional<YAML::Mark> stalled_document(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts d;
  while (parser.HandleNextDocument(d)) {
    const std::size_t n = d.starts.size();
    if (n >= 2 && d.starts[n - 1].pos == d.starts[n - 2].pos) return d.starts[n - 1];
  }
  return std::nullopt;
}

}  // namespace

std::optional<Node> parse(const std::string& text, const std::string& file, Diagnostics& diags,
                          const InputLimits& limits) {
  std::vector<YAML::Node> docs;
  try {
    if (const auto at = stalled_document(text)) {
      diags.error(loc_from_mark(*at, file), "invalid YAML: unexpected ','");
      return std::nullopt;
    }
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    diags.error(loc_from_mark(e.mark, file), "invalid YAML: " + e.msg);
    return std::nullopt;
  }
  if (docs.empty()) {
    Node empty;
    empty.loc = {file, 0, 0};
    return empty;
  }
  if (docs.size() > 1) {
    diags.error(loc_from_mark(docs[1].Mark(), file),
                "a file holds one YAML document, found " + std::to_string(docs.size()));
  }
  Walk walk{limits.yaml_nodes};
  return convert(docs[0], file, "", nullptr, 0, walk, diags);
}

std::optional<std::string> read_text_file(const std::filesystem::path& path,
                                          std::uintmax_t max_bytes, Diagnostics& diags) {
  const SourceLocation at{path.string(), 0, 0};
  auto fail = [&](const std::string& why) {
    diags.error(at, why);
    return std::nullopt;
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return fail(std::string("cannot read file: ") + std::strerror(errno));
  // Checked before opening: opening a FIFO for reading blocks until a writer comes.
  if (!S_ISREG(st.st_mode)) return fail("not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    return fail("the file has " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                std::to_string(max_bytes) + kLiftLimits);
  // O_NONBLOCK: should the path be swapped for a FIFO after the check, open does not block.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(std::string("cannot read file: ") + std::strerror(errno));
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      return fail(std::string("cannot read file: ") + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {  // it grew after the check
      ::close(fd);
      return fail("the file has more bytes than the limit of " + std::to_string(max_bytes) +
                  kLiftLimits);
    }
  }
  ::close(fd);
  return text;
}

std::optional<Node> parse_file(const std::filesystem::path& path, Diagnostics& diags,
                               const InputLimits& limits) {
  const auto text = read_text_file(path, limits.yaml_file_bytes, diags);
  if (!text) return std::nullopt;
  return parse(*text, path.string(), diags, limits);
}

std::string override_origin(const std::string& override_text) { return "--set " + override_text; }

void apply_override(Node& root, const std::string& text, Diagnostics& diags,
                    const std::vector<std::string>& id_keyed_maps) {
  const SourceLocation origin{override_origin(text), 0, 0};
  const std::size_t eq = text.find('=');
  const std::string key = eq == std::string::npos ? std::string() : text.substr(0, eq);
  const std::vector<std::string> parts = split_dotted(key);
  if (eq == std::string::npos || key.empty() ||
      std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); })) {
    diags.error(origin, "malformed override (expected dotted.key=value)");
    return;
  }
  const std::string value_text = text.substr(eq + 1);

  Node value;
  try {
    Walk walk{InputLimits{}.yaml_nodes};
    value = convert(YAML::Load(value_text), origin.file, key, &origin, 0, walk, diags);
  } catch (const YAML::Exception& e) {
    diags.error(origin, "invalid value '" + value_text + "': " + e.msg);
    return;
  }
  value.loc = origin;

  Node* cur = &root;
  std::string path;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (cur->is_null()) {
      const bool keyed_by_id =
          std::find(id_keyed_maps.begin(), id_keyed_maps.end(), path) != id_keyed_maps.end();
      cur->kind = is_index(part) && !keyed_by_id ? Node::Kind::sequence : Node::Kind::map;
    }
    Node* next = nullptr;
    if (cur->is_map()) {
      next = cur->find(part);
      if (!next) {
        Node k;
        k.kind = Node::Kind::scalar;
        k.text = part;
        k.loc = origin;
        Node v;
        v.loc = origin;
        cur->entries.emplace_back(std::move(k), std::move(v));
        next = &cur->entries.back().second;
      }
    } else if (cur->is_sequence()) {
      if (!is_index(part)) {
        diags.error(origin, quote(path) + " is a list: '" + part + "' is not an index");
        return;
      }
      const std::size_t idx = std::stoul(part);
      if (idx > cur->items.size()) {
        diags.error(origin, "index " + part + " out of range for '" + path + "' (" +
                                std::to_string(cur->items.size()) + " elements)");
        return;
      }
      if (idx == cur->items.size()) {
        Node v;
        v.loc = origin;
        cur->items.push_back(std::move(v));
      }
      next = &cur->items[idx];
    } else {
      diags.error(origin, "cannot set '" + key + "': '" + path + "' is " + describe(*cur) +
                              ", not a map or list");
      return;
    }
    path = join_path(path, part);
    cur = next;
  }
  *cur = std::move(value);
}

std::optional<double> read_number(const Node& n, const std::string& path, const Range& r,
                                  Diagnostics& diags) {
  const std::optional<double> v = n.is_scalar() ? parse_double(n.text) : std::nullopt;
  if (!v || !n.plain) {
    diags.error(n.loc, "expected a number for '" + path + "', got " + describe(n));
    return std::nullopt;
  }
  if (!check_range(n, path, *v, r, diags)) return std::nullopt;
  return v;
}

std::optional<int> read_int(const Node& n, const std::string& path, const Range& r,
                            Diagnostics& diags) {
  const std::optional<long long> v = n.is_scalar() ? parse_integer(n.text) : std::nullopt;
  if (!v || !n.plain) {
    diags.error(n.loc, "expected an integer for '" + path + "', got " + describe(n));
    return std::nullopt;
  }
  const Range int_range =
      Range::closed(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  if (!check_range(n, path, static_cast<double>(*v), r, diags)) return std::nullopt;
  if (!check_range(n, path, static_cast<double>(*v), int_range, diags)) return std::nullopt;
  return static_cast<int>(*v);
}

std::optional<bool> read_bool(const Node& n, const std::string& path, Diagnostics& diags) {
  if (n.is_scalar() && n.plain) {
    if (n.text == "true" || n.text == "True" || n.text == "TRUE") return true;
    if (n.text == "false" || n.text == "False" || n.text == "FALSE") return false;
  }
  diags.error(n.loc, "expected true or false for '" + path + "', got " + describe(n));
  return std::nullopt;
}

std::optional<std::string> read_string(const Node& n, const std::string& path, Diagnostics& diags) {
  if (!n.is_scalar()) {
    diags.error(n.loc, "expected a string for '" + path + "', got " + describe(n));
    return std::nullopt;
  }
  return n.text;
}

std::optional<std::vector<double>> read_numbers(const Node& n, const std::string& path,
                                                std::size_t size, const Range& r,
                                                Diagnostics& diags) {
  const std::string what = "a list of " + std::to_string(size) + " numbers";
  if (!n.is_sequence()) {
    diags.error(n.loc, "expected " + what + " for '" + path + "', got " + describe(n));
    return std::nullopt;
  }
  if (n.items.size() != size) {
    diags.error(n.loc, "expected " + what + " for '" + path + "', got " +
                           std::to_string(n.items.size()) +
                           (n.items.size() == 1 ? " element" : " elements"));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < size; ++i) {
    const auto v = read_number(n.items[i], join_path(path, std::to_string(i)), r, diags);
    ok = ok && v.has_value();
    out.push_back(v.value_or(0.0));
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::vector<double>> read_number_list(const Node& n, const std::string& path,
                                                    const Range& r, Diagnostics& diags) {
  if (!as_list(n, path, diags)) return std::nullopt;
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < n.items.size(); ++i) {
    const auto v = read_number(n.items[i], join_path(path, std::to_string(i)), r, diags);
    if (v)
      out.push_back(*v);
    else
      ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

const Node* as_list(const Node& n, const std::string& path, Diagnostics& diags) {
  if (n.is_sequence()) return &n;
  diags.error(n.loc, "expected a list for '" + path + "', got " + describe(n));
  return nullptr;
}

std::string join_path(const std::string& parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  std::string s = parent;
  s += '.';
  s += key;
  return s;
}

std::string where_in(const std::string& path) {
  return path.empty() ? std::string("at top level") : "in '" + path + "'";
}

MapView::MapView(const Node& node, std::string path, std::vector<std::string_view> keys,
                 Diagnostics& diags)
    : path_(std::move(path)), keys_(std::move(keys)), diags_(&diags) {
  if (!node.is_map()) {
    diags.error(node.loc, path_.empty()
                              ? "expected a map at top level, got " + describe(node)
                              : "expected a map for '" + path_ + "', got " + describe(node));
    return;
  }
  node_ = &node;
  for (const auto& e : node.entries) {
    if (std::find(keys_.begin(), keys_.end(), e.first.text) == keys_.end()) {
      diags.error(e.first.loc, "unknown key '" + e.first.text + "' " + where_in(path_) +
                                   " (expected one of: " + key_list(keys_) + ")");
    }
  }
}

const SourceLocation& MapView::loc() const {
  static const SourceLocation kNone;
  return node_ ? node_->loc : kNone;
}

const Node* MapView::get(std::string_view key) const {
  if (std::find(keys_.begin(), keys_.end(), key) == keys_.end())
    throw std::logic_error("MapView: key '" + std::string(key) + "' not in the schema of '" +
                           path_ + "'");
  return node_ ? node_->find(key) : nullptr;
}

const SourceLocation& MapView::loc_of(std::string_view key) const {
  const Node* n = get(key);
  return n ? n->loc : loc();
}

bool MapView::require(std::string_view key) const {
  if (!node_) return false;
  if (get(key)) return true;
  diags_->error(loc(), "missing required key '" + std::string(key) + "' " + where_in(path_));
  return false;
}

bool MapView::number(std::string_view key, double& out, const Range& r) const {
  const Node* n = get(key);
  if (!n) return false;
  const auto v = read_number(*n, path_of(key), r, *diags_);
  if (v) out = *v;
  return v.has_value();
}

bool MapView::degrees(std::string_view key, double& out_rad, const Range& r_deg) const {
  double deg = 0.0;
  if (!number(key, deg, r_deg)) return false;
  out_rad = deg_to_rad(deg);
  return true;
}

bool MapView::integer(std::string_view key, int& out, const Range& r) const {
  const Node* n = get(key);
  if (!n) return false;
  const auto v = read_int(*n, path_of(key), r, *diags_);
  if (v) out = *v;
  return v.has_value();
}

bool MapView::boolean(std::string_view key, bool& out) const {
  const Node* n = get(key);
  if (!n) return false;
  const auto v = read_bool(*n, path_of(key), *diags_);
  if (v) out = *v;
  return v.has_value();
}

bool MapView::string(std::string_view key, std::string& out) const {
  const Node* n = get(key);
  if (!n) return false;
  auto v = read_string(*n, path_of(key), *diags_);
  if (v) out = std::move(*v);
  return v.has_value();
}

bool MapView::vec2(std::string_view key, Vec2& out, const Range& each) const {
  const Node* n = get(key);
  if (!n) return false;
  const auto v = read_numbers(*n, path_of(key), 2, each, *diags_);
  if (v) out = Vec2((*v)[0], (*v)[1]);
  return v.has_value();
}

bool MapView::vec3(std::string_view key, Vec3& out, const Range& each) const {
  const Node* n = get(key);
  if (!n) return false;
  const auto v = read_numbers(*n, path_of(key), 3, each, *diags_);
  if (v) out = Vec3((*v)[0], (*v)[1], (*v)[2]);
  return v.has_value();
}

MapView MapView::map(std::string_view key, std::vector<std::string_view> keys) const {
  const Node* n = get(key);
  if (n) return MapView(*n, path_of(key), std::move(keys), *diags_);
  MapView absent;  // not valid, but still checks that reads name keys of its schema
  absent.path_ = path_of(key);
  absent.keys_ = std::move(keys);
  absent.diags_ = diags_;
  return absent;
}

const Node* MapView::list(std::string_view key) const {
  const Node* n = get(key);
  if (!n) return nullptr;
  return as_list(*n, path_of(key), *diags_);
}

void append_sorted(const Diagnostics& local, const std::vector<std::string>& file_order,
                   Diagnostics& out) {
  std::vector<std::string> order = file_order;
  for (const auto& d : local.items())
    if (std::find(order.begin(), order.end(), d.where.file) == order.end())
      order.push_back(d.where.file);
  std::vector<const Diagnostic*> sorted;
  for (const auto& d : local.items()) sorted.push_back(&d);
  auto group = [&](const Diagnostic* d) {
    return std::find(order.begin(), order.end(), d->where.file) - order.begin();
  };
  auto line = [](const Diagnostic* d) {
    return d->where.line > 0 ? d->where.line : std::numeric_limits<int>::max();
  };
  std::stable_sort(sorted.begin(), sorted.end(), [&](const Diagnostic* a, const Diagnostic* b) {
    if (group(a) != group(b)) return group(a) < group(b);
    if (line(a) != line(b)) return line(a) < line(b);
    return a->where.col < b->where.col;
  });
  // Messages echo values from the files: escaped, each error stays one line.
  for (const Diagnostic* d : sorted) {
    SourceLocation where = d->where;
    where.file = escape(where.file);
    out.error(std::move(where), escape(d->message));
  }
}

}  // namespace formsim::io::yaml
