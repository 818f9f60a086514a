#include "reeb/mesh/io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <string_view>
#include <exception>
#include <system_error>
#include <thread>
#include <unordered_map>

#include "reeb/mesh/errors.h"
#include "reeb/mesh/threads.h"
#include "memory_util.h"

namespace reeb {

namespace {

using Index = std::int64_t;

/// A polygon soup as read from a file, before any check.
struct Soup {
  detail::BigVector<Vec3> points;
  detail::BigVector<std::size_t> offsets{0};  // polygon p is indices[offsets[p], offsets[p+1])
  detail::BigVector<Index> indices;           // 0-based, unchecked
  std::size_t declared_vertices = 0;
  std::size_t declared_faces = 0;
  bool merge_duplicates = false;        // STL: every corner is its own vertex
  void add_polygon_end() { offsets.push_back(indices.size()); }
  /// Room for `polygons` faces of `corners` indices in all, in huge-page memory.
  void reserve_faces(std::size_t polygons, std::size_t corners) {
    detail::reserve_huge(offsets, polygons + 1);
    offsets.push_back(0);
    detail::reserve_huge(indices, corners);
  }
  void reserve(std::size_t vertices, std::size_t polygons, std::size_t corners) {
    detail::reserve_huge(points, vertices);
    reserve_faces(polygons, corners);
  }
  std::size_t n_polygons() const { return offsets.size() - 1; }
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInputError(path + ": " + what);
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a mesh file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::string data;
  char buf[1 << 16];
  std::fseek(f, 0, SEEK_END);
  long size = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  if (size > 0) data.reserve(static_cast<std::size_t>(size));
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, got);
  bool err = std::ferror(f) != 0;
  std::fclose(f);
  if (err) fail(path, "read error");
  return data;
}

// ---------------------------------------------------------------------------
// Text scanning

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_space(char c) { return is_blank(c) || c == '\n'; }

class TextCursor {
 public:
  TextCursor(const char* b, const char* e) : p_(b), end_(e) {}
  bool eof() const { return p_ >= end_; }
  std::size_t line() const { return line_; }
  char peek() const { return eof() ? '\0' : *p_; }
  const char* pos() const { return p_; }
  void advance(std::size_t n = 1) { p_ += n; }

  /// Spaces and tabs, not newlines.
  void skip_blank() {
    while (p_ < end_ && is_blank(*p_)) ++p_;
  }
  /// True at the end of the line (after blanks) or of the data; a '#' starts a comment.
  bool at_eol(bool hash_comment = true) {
    skip_blank();
    return p_ >= end_ || *p_ == '\n' || (hash_comment && *p_ == '#');
  }
  void next_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  /// All whitespace including newlines, and '#' comments when asked.
  void skip_space(bool hash_comments) {
    while (p_ < end_) {
      if (*p_ == '\n') {
        ++line_;
        ++p_;
      } else if (is_blank(*p_)) {
        ++p_;
      } else if (hash_comments && *p_ == '#') {
        while (p_ < end_ && *p_ != '\n') ++p_;
      } else {
        break;
      }
    }
  }
  std::string_view word() {
    skip_blank();
    const char* b = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return std::string_view(b, static_cast<std::size_t>(p_ - b));
  }
  /// Parses a number after blanks; false when there is none. The token must
  /// end at a blank, a newline, the end or one of `stops`.
  bool read_double(double& x, const char* stops = "") {
    skip_blank();
    const char* b = p_;
    if (b < end_ && *b == '+') ++b;
    auto r = std::from_chars(b, end_, x);
    if (r.ec == std::errc::invalid_argument) return false;
    if (r.ec == std::errc::result_out_of_range) {
      // Overflow or underflow: let strtod decide (inf or a tiny value).
      std::string tok(b, r.ptr);
      x = std::strtod(tok.c_str(), nullptr);
    }
    if (r.ptr < end_ && !is_space(*r.ptr) && !std::strchr(stops, *r.ptr)) return false;
    p_ = r.ptr;
    return true;
  }
  bool read_int(Index& x, const char* stops = "") {
    skip_blank();
    const char* b = p_;
    if (b < end_ && *b == '+') ++b;
    auto r = std::from_chars(b, end_, x);
    if (r.ec != std::errc()) return false;
    if (r.ptr < end_ && !is_space(*r.ptr) && (!*stops || !std::strchr(stops, *r.ptr))) return false;
    p_ = r.ptr;
    return true;
  }

 private:
  const char* p_;
  const char* end_;
  std::size_t line_ = 1;
};

std::string at_line(const TextCursor& c) { return "line " + std::to_string(c.line()) + ": "; }

// ---------------------------------------------------------------------------
// OFF

Soup parse_off(const std::string& path, std::string_view data) {
  Soup s;
  TextCursor c(data.data(), data.data() + data.size());
  c.skip_space(true);
  std::string_view head = c.word();
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF") fail(path, "not an OFF file (no OFF header)");
  std::string_view prefix = head.substr(0, head.size() - 3);
  if (prefix.find_first_of("4n") != std::string_view::npos)
    fail(path, "unsupported OFF variant '" + std::string(head) + "' (only 3D OFF is read)");
  if (prefix.find_first_not_of("STCN") != std::string_view::npos)
    fail(path, "not an OFF file (header '" + std::string(head) + "')");
  if (!c.at_eol()) {
    // Either the counts on the header line or "OFF BINARY".
    TextCursor peek = c;
    if (peek.word() == "BINARY") fail(path, "binary OFF is not supported (use ascii OFF, PLY or .om)");
  }
  c.skip_space(true);
  Index nv = -1, nf = -1;
  if (!c.read_int(nv) || !c.read_int(nf) || nv < 0 || nf < 0)
    fail(path, at_line(c) + "bad OFF header (expected vertex and face counts)");
  c.next_line();
  s.declared_vertices = static_cast<std::size_t>(nv);
  s.declared_faces = static_cast<std::size_t>(nf);
  // Every vertex needs at least 6 bytes and every face 8: do not trust huge counts.
  s.reserve(std::min<std::size_t>(s.declared_vertices, data.size() / 6 + 1),
            std::min<std::size_t>(s.declared_faces, data.size() / 8 + 1),
            std::min<std::size_t>(3 * s.declared_faces, data.size() / 2 + 1));
  for (Index i = 0; i < nv; ++i) {
    c.skip_space(true);
    if (c.eof())
      fail(path, "truncated OFF: the file declares " + plural(s.declared_vertices, "vertex", "vertices") +
                     " but ends after " + std::to_string(i));
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      if (!c.read_double(p[k]))
        fail(path, at_line(c) + (c.at_eol() ? "vertex " + std::to_string(i) + " has fewer than 3 coordinates"
                                            : "bad coordinate in vertex " + std::to_string(i)));
    s.points.push_back(p);
    c.next_line();
  }
  for (Index i = 0; i < nf; ++i) {
    c.skip_space(true);
    if (c.eof())
      fail(path, "truncated OFF: the file declares " + plural(s.declared_faces, "face", "faces") +
                     " but ends after " + std::to_string(i));
    Index n = 0;
    if (!c.read_int(n) || n < 0) fail(path, at_line(c) + "bad vertex count in face " + std::to_string(i));
    for (Index k = 0; k < n; ++k) {
      Index v;
      if (!c.read_int(v)) {
        if (c.eof())
          fail(path, "truncated OFF: the file ends inside face " + std::to_string(i) + " of " +
                         std::to_string(nf));
        fail(path, at_line(c) + "face " + std::to_string(i) + " declares " + std::to_string(n) +
                       " vertices but has fewer valid indices");
      }
      s.indices.push_back(v);
    }
    s.add_polygon_end();
    c.next_line();  // colours and the like
  }
  return s;
}

// ---------------------------------------------------------------------------
// OBJ

Soup parse_obj(const std::string& path, std::string_view data) {
  Soup s;
  TextCursor c(data.data(), data.data() + data.size());
  s.reserve(data.size() / 40, data.size() / 36, data.size() / 12);
  while (!c.eof()) {
    c.skip_blank();
    std::string_view key = c.word();
    if (key == "v") {
      Vec3 p;
      for (int k = 0; k < 3; ++k)
        if (!c.read_double(p[k])) fail(path, at_line(c) + "bad vertex coordinate");
      s.points.push_back(p);
    } else if (key == "f") {
      ++s.declared_faces;
      const Index nseen = static_cast<Index>(s.points.size());
      while (!c.at_eol()) {
        Index v;
        if (!c.read_int(v, "/")) fail(path, at_line(c) + "bad face index");
        while (!c.eof() && !is_space(c.peek())) c.advance();  // "/vt/vn"
        if (v == 0) fail(path, at_line(c) + "face index 0 is out of range (OBJ indices start at 1)");
        // Negative indices count back from the last vertex read so far.
        s.indices.push_back(v > 0 ? v - 1 : nseen + v);
      }
      s.add_polygon_end();
    }
    // vt, vn, vp, l, p, g, o, s, usemtl, mtllib, comments: not geometry of the surface.
    c.next_line();
  }
  s.declared_vertices = s.points.size();
  return s;
}

// ---------------------------------------------------------------------------
// PLY

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view n, PlyType& t) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
      {"short", PlyType::i16},  {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
      {"int", PlyType::i32},    {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
  for (auto& [name, type] : names)
    if (n == name) {
      t = type;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;
  bool list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> props;
};

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

/// Reads PLY values from binary or ascii data.
class PlyReader {
 public:
  PlyReader(const std::string& path, const char* b, const char* e, int format)
      : path_(path), p_(b), end_(e), format_(format), text_(b, e), swap_(format != 0 && (format == 1) != host_little_endian()) {}

  double value(PlyType t, const char* where) {
    if (format_ == 0) {
      double x;
      text_.skip_space(false);
      if (text_.eof()) fail(path_, std::string("truncated PLY: the data ends in ") + where);
      if (!text_.read_double(x)) fail(path_, at_line(text_) + "bad PLY value in " + where);
      return x;
    }
    const std::size_t n = ply_size(t);
    if (static_cast<std::size_t>(end_ - p_) < n) fail(path_, std::string("truncated PLY: the data ends in ") + where);
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (swap_) std::reverse(b, b + n);
    switch (t) {
      case PlyType::i8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::u8: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::i16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::u16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::i32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::u32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }
  std::size_t remaining() const { return format_ == 0 ? static_cast<std::size_t>(end_ - text_.pos()) : static_cast<std::size_t>(end_ - p_); }

 private:
  const std::string& path_;
  const char* p_;
  const char* end_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
  TextCursor text_;
  bool swap_;
};

Soup parse_ply(const std::string& path, std::string_view data, std::string& format_name) {
  Soup s;
  TextCursor c(data.data(), data.data() + data.size());
  if (c.word() != "ply") fail(path, "not a PLY file (no 'ply' magic)");
  c.next_line();
  int format = -1;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (!c.eof()) {
    std::string_view key = c.word();
    if (key == "format") {
      std::string_view f = c.word();
      if (f == "ascii") format = 0;
      else if (f == "binary_little_endian") format = 1;
      else if (f == "binary_big_endian") format = 2;
      else fail(path, "unknown PLY format '" + std::string(f) + "'");
    } else if (key == "element") {
      PlyElement e;
      e.name = std::string(c.word());
      Index n = -1;
      if (!c.read_int(n) || n < 0) fail(path, at_line(c) + "bad PLY element count");
      e.count = static_cast<std::size_t>(n);
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) fail(path, at_line(c) + "PLY property before any element");
      PlyProperty p;
      std::string_view t = c.word();
      if (t == "list") {
        p.list = true;
        if (!ply_type(c.word(), p.count_type)) fail(path, at_line(c) + "bad PLY list count type");
        t = c.word();
      }
      if (!ply_type(t, p.type)) fail(path, at_line(c) + "unknown PLY property type '" + std::string(t) + "'");
      p.name = std::string(c.word());
      elements.back().props.push_back(std::move(p));
    } else if (key == "end_header") {
      c.next_line();
      ended = true;
      break;
    } else if (key == "comment" || key == "obj_info" || key.empty()) {
    } else {
      fail(path, at_line(c) + "unknown PLY header line '" + std::string(key) + "'");
    }
    c.next_line();
  }
  if (!ended) fail(path, "truncated PLY: no end_header");
  if (format < 0) fail(path, "PLY header has no format line");
  format_name = format == 0 ? "ply-ascii" : "ply-binary";

  const char* body = c.pos();
  PlyReader r(path, body, data.data() + data.size(), format);
  bool have_vertex = false, have_face = false;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    std::size_t min_bytes = 0;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const auto& p = e.props[k];
      min_bytes += p.list ? ply_size(p.count_type) : ply_size(p.type);
      if (is_vertex && !p.list) {
        if (p.name == "x") ix = static_cast<int>(k);
        if (p.name == "y") iy = static_cast<int>(k);
        if (p.name == "z") iz = static_cast<int>(k);
      }
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) iface = static_cast<int>(k);
    }
    if (format == 0) min_bytes = 2 * e.props.size();
    if (min_bytes > 0 && e.count > (r.remaining() + (format == 0 ? 1 : 0)) / min_bytes)
      fail(path, "truncated PLY: element '" + e.name + "' declares " + std::to_string(e.count) +
                     " items, more than the data can hold");
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) fail(path, "PLY vertex element lacks x, y or z");
      have_vertex = true;
      s.declared_vertices = e.count;
      detail::reserve_huge(s.points, e.count);
    }
    if (is_face) {
      if (iface < 0) fail(path, "PLY face element has no vertex_indices list");
      have_face = true;
      s.declared_faces = e.count;
      s.reserve_faces(e.count, 3 * e.count);
    }
    const std::string where = "element '" + e.name + "'";
    for (std::size_t i = 0; i < e.count; ++i) {
      Vec3 pt(0, 0, 0);
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        if (p.list) {
          const double n = r.value(p.count_type, where.c_str());
          if (!(n >= 0) || n > static_cast<double>(r.remaining()))
            fail(path, "bad or truncated PLY list length in " + where + " item " + std::to_string(i));
          const auto len = static_cast<std::size_t>(n);
          for (std::size_t j = 0; j < len; ++j) {
            const double v = r.value(p.type, where.c_str());
            if (static_cast<int>(k) == iface) {
              if (v != std::floor(v) || !std::isfinite(v))
                fail(path, "PLY face " + std::to_string(i) + " has a non-integer vertex index");
              s.indices.push_back(static_cast<Index>(v));
            }
          }
          if (static_cast<int>(k) == iface) s.add_polygon_end();
        } else {
          const double v = r.value(p.type, where.c_str());
          if (static_cast<int>(k) == ix) pt[0] = v;
          if (static_cast<int>(k) == iy) pt[1] = v;
          if (static_cast<int>(k) == iz) pt[2] = v;
        }
      }
      if (is_vertex) s.points.push_back(pt);
    }
  }
  if (!have_vertex) fail(path, "PLY file has no vertex element");
  if (!have_face) s.declared_faces = 0;
  return s;
}

// ---------------------------------------------------------------------------
// STL

Soup parse_stl(const std::string& path, std::string_view data, std::string& format_name) {
  Soup s;
  s.merge_duplicates = true;
  bool binary = false;
  if (data.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (!host_little_endian()) {
      unsigned char* b = reinterpret_cast<unsigned char*>(&n);
      std::reverse(b, b + 4);
    }
    if (84 + 50ull * n == data.size()) binary = true;
  }
  if (binary) {
    format_name = "stl-binary";
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (!host_little_endian()) std::reverse(reinterpret_cast<unsigned char*>(&n), reinterpret_cast<unsigned char*>(&n) + 4);
    s.declared_faces = n;
    s.declared_vertices = 3ull * n;
    s.reserve(3ull * n, n, 3ull * n);
    const char* p = data.data() + 84;
    for (std::uint32_t t = 0; t < n; ++t, p += 50)
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, p + 12 + 12 * k, 12);
        if (!host_little_endian())
          for (float& f : xyz) std::reverse(reinterpret_cast<unsigned char*>(&f), reinterpret_cast<unsigned char*>(&f) + 4);
        s.indices.push_back(static_cast<Index>(s.points.size()));
        s.points.emplace_back(xyz[0], xyz[1], xyz[2]);
        if (k == 2) s.add_polygon_end();
      }
    return s;
  }
  TextCursor c(data.data(), data.data() + data.size());
  c.skip_space(false);
  if (c.word() != "solid") {
    if (data.size() >= 84)
      fail(path, "not an STL file (no 'solid' header, and the size does not match a binary STL's triangle count)");
    fail(path, "not an STL file (no 'solid' header)");
  }
  format_name = "stl-ascii";
  c.next_line();
  bool in_facet = false;
  while (true) {
    c.skip_space(false);
    if (c.eof()) break;
    std::string_view w = c.word();
    if (w == "facet") {
      if (in_facet) fail(path, at_line(c) + "'facet' inside a facet");
      in_facet = true;
      ++s.declared_faces;
    } else if (w == "vertex") {
      if (!in_facet) fail(path, at_line(c) + "'vertex' outside a facet");
      Vec3 p;
      for (int k = 0; k < 3; ++k)
        if (!c.read_double(p[k])) fail(path, at_line(c) + "bad vertex coordinate");
      s.indices.push_back(static_cast<Index>(s.points.size()));
      s.points.push_back(p);
    } else if (w == "endfacet") {
      if (!in_facet) fail(path, at_line(c) + "'endfacet' without 'facet'");
      in_facet = false;
      s.add_polygon_end();
    } else if (w == "normal") {
      double d;
      for (int k = 0; k < 3; ++k)
        if (!c.read_double(d)) fail(path, at_line(c) + "bad facet normal");
    } else if (w == "endsolid") {
      c.next_line();  // the solid's name
      // A file may hold several solids.
    } else if (w == "solid") {
      c.next_line();
    } else if (w == "outer" || w == "loop" || w == "endloop") {
    } else {
      fail(path, at_line(c) + "unexpected word '" + std::string(w.substr(0, 40)) + "' in ascii STL");
    }
  }
  if (in_facet) fail(path, "truncated STL: the file ends inside a facet");
  s.declared_vertices = s.points.size();
  return s;
}

// ---------------------------------------------------------------------------
// From soup to mesh, with the checks and repairs of the policy (docs/mesh.md).

std::string describe_point(const Vec3& p) {
  std::ostringstream os;
  os << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return os.str();
}

/// Larger coordinates overflow squared lengths and areas.
constexpr double kMaxCoordinate = 1e150;

struct Triangles {
  detail::BigVector<std::array<int, 3>> t;
  detail::BigVector<std::size_t> source;  // polygon of the file that gave each triangle
};

void merge_exact_duplicates(Soup& s, LoadReport& rep) {
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t a, b, c;
      std::memcpy(&a, &k.x, 8);
      std::memcpy(&b, &k.y, 8);
      std::memcpy(&c, &k.z, 8);
      std::uint64_t h = a * 0x9E3779B97F4A7C15ull;
      h ^= b + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
      h ^= c + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  std::unordered_map<Key, int, Hash> first;
  first.reserve(s.points.size() / 2 + 1);
  detail::BigVector<int> remap(s.points.size());
  detail::BigVector<Vec3> pts;
  pts.reserve(s.points.size() / 2 + 1);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Vec3& p = s.points[i];
    Key k{p[0] + 0.0, p[1] + 0.0, p[2] + 0.0};  // -0 == +0
    auto [it, inserted] = first.emplace(k, static_cast<int>(pts.size()));
    if (inserted) pts.push_back(p);
    remap[i] = it->second;
  }
  const std::size_t merged = s.points.size() - pts.size();
  for (auto& v : s.indices) v = remap[static_cast<std::size_t>(v)];
  s.points.swap(pts);
  rep.merged_vertices = merged;
  if (merged > 0)
    rep.repairs.push_back("merged " + plural(merged, "duplicate STL vertex", "duplicate STL vertices") +
                          " (exactly equal coordinates) into " + plural(s.points.size(), "vertex", "vertices"));
}

/// Checks coordinates and indices, drops unusable polygons, triangulates.
Triangles triangulate(const std::string& path, const Soup& s, LoadReport& rep) {
  const std::size_t nv = s.points.size();
  for (std::size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(s.points[i][k]))
        fail(path, "vertex " + std::to_string(i) + " has a non-finite coordinate " + describe_point(s.points[i]));
      else if (std::abs(s.points[i][k]) > kMaxCoordinate)
        fail(path, "vertex " + std::to_string(i) + " has a coordinate beyond 1e150 " + describe_point(s.points[i]) +
                       " (squared lengths would overflow)");
  if (s.declared_faces == 0 || s.n_polygons() == 0) fail(path, "no faces (the file declares none)");
  Triangles tr;
  const std::size_t expected = s.indices.size() >= 2 * s.n_polygons() ? s.indices.size() - 2 * s.n_polygons() : 0;
  detail::reserve_huge(tr.t, expected);
  detail::reserve_huge(tr.source, expected);
  std::size_t few = 0, repeated = 0, simplified = 0, triangulated = 0, extra_triangles = 0;
  std::vector<int> poly;
  for (std::size_t p = 0; p < s.n_polygons(); ++p) {
    poly.clear();
    for (std::size_t k = s.offsets[p]; k < s.offsets[p + 1]; ++k) {
      const Index v = s.indices[k];
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        fail(path, "face " + std::to_string(p) + " references vertex " + std::to_string(v) +
                       ", out of range (the file has " + plural(nv, "vertex", "vertices") + ", numbered from 0)");
      poly.push_back(static_cast<int>(v));
    }
    if (poly.size() < 3) {
      ++few;
      continue;
    }
    if (poly.size() == 3) {  // the common case, without allocations
      if (poly[0] == poly[1] || poly[1] == poly[2] || poly[2] == poly[0]) {
        ++repeated;
        continue;
      }
      tr.t.push_back({poly[0], poly[1], poly[2]});
      tr.source.push_back(p);
      continue;
    }
    // Consecutive repeats (a b b c) only restate a vertex: drop the repeat.
    std::vector<int> q;
    q.reserve(poly.size());
    for (std::size_t k = 0; k < poly.size(); ++k)
      if (poly[k] != poly[(k + 1) % poly.size()]) q.push_back(poly[k]);
    if (q.size() != poly.size() && q.size() >= 3) ++simplified;
    if (q.size() < 3) {
      ++repeated;
      continue;
    }
    std::vector<int> sorted = q;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      ++repeated;
      continue;
    }
    if (q.size() > 3) {
      ++triangulated;
      extra_triangles += q.size() - 2;
    }
    for (std::size_t k = 1; k + 1 < q.size(); ++k) {
      tr.t.push_back({q[0], q[k], q[k + 1]});
      tr.source.push_back(p);
    }
  }
  if (few) {
    rep.dropped_faces += few;
    rep.drop_reasons.push_back(plural(few, "face", "faces") + " with fewer than 3 vertices");
  }
  if (repeated) {
    rep.dropped_faces += repeated;
    rep.drop_reasons.push_back(plural(repeated, "face", "faces") +
                               " using the same vertex twice (fewer than 3 distinct corners, or a polygon that touches itself)");
  }
  if (simplified)
    rep.repairs.push_back("removed repeated consecutive corners from " + plural(simplified, "polygon", "polygons"));
  if (triangulated) {
    rep.triangulated_polygons = triangulated;
    rep.repairs.push_back("triangulated " + plural(triangulated, "polygon", "polygons") +
                          " with more than 3 vertices into " + plural(extra_triangles, "triangle", "triangles") +
                          " (fan from the first corner)");
  }
  return tr;
}

/// Edge adjacency of a triangle soup: for each triangle t and local edge i
/// (corners i -> i+1), the triangle across it (-1 on the boundary) and
/// whether it runs the same way (inconsistent orientation).
struct Adjacency {
  detail::BigVector<int> across;          // 3T
  detail::BigVector<std::uint8_t> same;   // 3T, 1 when the neighbour runs the edge in the same direction
};

struct EdgeEntry {
  int other;     // the larger vertex of the edge
  int face;
  std::uint8_t local;  // local edge index in face
};

/// Groups the half-edges of `tris` by undirected edge, CSR over the smaller
/// vertex. `fn(group_begin, group_end, lo)` is called once per edge.
template <class Fn>
void for_each_edge(const detail::BigVector<std::array<int, 3>>& tris, std::size_t nv, Fn&& fn) {
  detail::BigVector<std::uint32_t> start;
  detail::assign_huge(start, nv + 1, std::uint32_t(0));
  for (const auto& t : tris)
    for (int i = 0; i < 3; ++i) ++start[std::min(t[i], t[(i + 1) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  detail::BigVector<EdgeEntry> entries;
  detail::reserve_huge(entries, 3 * tris.size());
  entries.resize(3 * tris.size());
  detail::BigVector<std::uint32_t> fill;
  detail::reserve_huge(fill, nv);
  fill.assign(start.begin(), start.end() - 1);
  for (std::size_t f = 0; f < tris.size(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = tris[f][i], b = tris[f][(i + 1) % 3];
      entries[fill[std::min(a, b)]++] = {std::max(a, b), static_cast<int>(f), static_cast<std::uint8_t>(i)};
    }
  for (std::size_t v = 0; v < nv; ++v) {
    auto b = entries.begin() + start[v], e = entries.begin() + start[v + 1];
    std::sort(b, e, [](const EdgeEntry& x, const EdgeEntry& y) {
      return x.other != y.other ? x.other < y.other : x.face < y.face;
    });
    for (auto g = b; g != e;) {
      auto h = g;
      while (h != e && h->other == g->other) ++h;
      fn(&*g, &*g + (h - g), static_cast<int>(v));
      g = h;
    }
  }
}

int third_vertex(const std::array<int, 3>& t, int local) { return t[(local + 2) % 3]; }

/// Drops exact duplicate triangles (same three vertices); they share all three edges.
void drop_duplicate_faces(Triangles& tr, std::size_t nv, LoadReport& rep) {
  std::vector<std::uint8_t> dup(tr.t.size(), 0);
  bool any = false;
  for_each_edge(tr.t, nv, [&](const EdgeEntry* b, const EdgeEntry* e, int) {
    if (e - b < 2) return;
    for (auto x = b; x != e; ++x)
      for (auto y = x + 1; y != e; ++y)
        if (third_vertex(tr.t[x->face], x->local) == third_vertex(tr.t[y->face], y->local)) {
          dup[std::max(x->face, y->face)] = 1;
          any = true;
        }
  });
  if (!any) return;
  std::size_t w = 0, dropped = 0;
  std::vector<std::size_t> dropped_sources;
  for (std::size_t f = 0; f < tr.t.size(); ++f) {
    if (dup[f]) {
      dropped_sources.push_back(tr.source[f]);
      continue;
    }
    tr.t[w] = tr.t[f];
    tr.source[w] = tr.source[f];
    ++w;
  }
  tr.t.resize(w);
  tr.source.resize(w);
  // Count file faces: a triangulated polygon may lose several triangles.
  std::sort(dropped_sources.begin(), dropped_sources.end());
  dropped = static_cast<std::size_t>(std::unique(dropped_sources.begin(), dropped_sources.end()) - dropped_sources.begin());
  rep.dropped_faces += dropped;
  rep.drop_reasons.push_back(plural(dropped, "face", "faces") + " duplicating an earlier face (same 3 vertices)");
}

/// Fills `adj`; returns false (without checking anything else) when the
/// soup has duplicate faces, which must be dropped first.
bool build_adjacency(const std::string& path, const Triangles& tr, std::size_t nv, Adjacency& adj) {
  detail::assign_huge(adj.across, 3 * tr.t.size(), -1);
  detail::assign_huge(adj.same, 3 * tr.t.size(), std::uint8_t(0));
  std::size_t nonmanifold = 0;
  int ex_a = -1, ex_b = -1;
  std::size_t ex_k = 0;
  bool duplicates = false;
  for_each_edge(tr.t, nv, [&](const EdgeEntry* b, const EdgeEntry* e, int lo) {
    const std::size_t k = static_cast<std::size_t>(e - b);
    if (k >= 2)
      for (auto x = b; x != e; ++x)
        for (auto y = x + 1; y != e; ++y)
          if (third_vertex(tr.t[x->face], x->local) == third_vertex(tr.t[y->face], y->local)) duplicates = true;
    if (k == 2) {
      const int fa = b[0].face, fb = b[1].face;
      const bool dir_a = tr.t[fa][b[0].local] == lo, dir_b = tr.t[fb][b[1].local] == lo;
      adj.across[3 * fa + b[0].local] = fb;
      adj.across[3 * fb + b[1].local] = fa;
      adj.same[3 * fa + b[0].local] = adj.same[3 * fb + b[1].local] = dir_a == dir_b;
    } else if (k > 2) {
      if (nonmanifold++ == 0) {
        ex_a = lo;
        ex_b = b->other;
        ex_k = k;
      }
    }
  });
  if (duplicates) return false;
  if (nonmanifold)
    fail(path, "non-manifold edge: the edge between vertices " + std::to_string(ex_a) + " and " +
                   std::to_string(ex_b) + " is shared by " + std::to_string(ex_k) + " faces (" +
                   plural(nonmanifold, "such edge", "such edges") + " in the file)");
  return true;
}

/// BFS over the face graph: makes the orientation consistent in every
/// edge-connected component (keeping the majority orientation), or rejects
/// a non-orientable component.
void orient(const std::string& path, Triangles& tr, Adjacency& adj, const LoadParams& params, LoadReport& rep) {
  const std::size_t nt = tr.t.size();
  detail::BigVector<std::int8_t> flip;
  detail::assign_huge(flip, nt, std::int8_t(-1));
  // The queue of one BFS ends up holding exactly the faces of its component.
  detail::BigVector<int> queue;
  detail::reserve_huge(queue, nt);
  std::size_t total = 0;
  for (std::size_t s = 0; s < nt; ++s) {
    if (flip[s] >= 0) continue;
    queue.clear();
    flip[s] = 0;
    queue.push_back(static_cast<int>(s));
    std::size_t flips = 0;
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const int f = queue[qi];
      flips += flip[f];
      for (int i = 0; i < 3; ++i) {
        const int g = adj.across[3 * f + i];
        if (g < 0) continue;
        const std::int8_t want = static_cast<std::int8_t>(flip[f] ^ adj.same[3 * f + i]);
        if (flip[g] < 0) {
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want) {
          fail(path, "non-orientable surface (like a Möbius strip or a Klein bottle): the faces around face " +
                         std::to_string(tr.source[s]) + " cannot be oriented consistently");
        }
      }
    }
    if (2 * flips > queue.size()) {
      for (int f : queue) flip[f] ^= 1;
      flips = queue.size() - flips;
    }
    total += flips;
  }
  if (total == 0) return;
  if (!params.repair)
    fail(path, "inconsistent face orientation (" + plural(total, "face needs", "faces need") +
                   " flipping; load with repair to fix)");
  for (std::size_t f = 0; f < nt; ++f) {
    if (!flip[f]) continue;
    std::swap(tr.t[f][1], tr.t[f][2]);
    // Local edges 0 (a b) and 2 (c a) become 2 (b a) and 0 (a c).
    std::swap(adj.across[3 * f], adj.across[3 * f + 2]);
    std::swap(adj.same[3 * f], adj.same[3 * f + 2]);
  }
  std::fill(adj.same.begin(), adj.same.end(), 0);
  rep.flipped_faces = total;
  rep.repairs.push_back("flipped " + plural(total, "face", "faces") + " to orient the surface consistently");
}

int corner_of(const std::array<int, 3>& t, int v) { return t[0] == v ? 0 : t[1] == v ? 1 : 2; }

/// The fans of faces around each vertex: fan[3f+c] labels corner c of face f
/// within its vertex (0, 1, ...); bad = vertices with more than one fan.
struct VertexFans {
  detail::BigVector<int> fan;
  std::size_t bad = 0, extra_fans = 0;
  int example = -1, example_fans = 0;
};

/// Reads tr and adj only (so it may run beside the mesh's assembly, build()).
VertexFans find_vertex_fans(const Triangles& tr, const Adjacency& adj, std::size_t nv) {
  const std::size_t nt = tr.t.size();
  detail::BigVector<std::uint32_t> start;
  detail::assign_huge(start, nv + 1, std::uint32_t(0));
  for (const auto& t : tr.t)
    for (int v : t) ++start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  detail::BigVector<int> vf;
  detail::reserve_huge(vf, 3 * nt);
  vf.resize(3 * nt);
  {
    detail::BigVector<std::uint32_t> fill;
    detail::reserve_huge(fill, nv);
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < nt; ++f)
      for (int v : tr.t[f]) vf[fill[v]++] = static_cast<int>(f);
  }
  // fan_of[corner 3f+c]: fan label of that corner within its vertex.
  VertexFans r;
  detail::BigVector<int>& fan = r.fan;
  detail::assign_huge(fan, 3 * nt, -1);
  std::size_t& bad = r.bad;
  std::size_t& extra_fans = r.extra_fans;
  int& example = r.example;
  int& example_fans = r.example_fans;
  for (std::size_t v = 0; v < nv; ++v) {
    int nfans = 0;
    for (std::uint32_t k = start[v]; k < start[v + 1]; ++k) {
      const int t0 = vf[k];
      const int c0 = corner_of(tr.t[t0], static_cast<int>(v));
      if (fan[3 * t0 + c0] >= 0) continue;
      const int label = nfans++;
      fan[3 * t0 + c0] = label;
      // Walk across the edge leaving v, then, if a boundary stops us, the other way.
      for (int dir = 0; dir < 2; ++dir) {
        int t = t0, c = c0;
        for (std::uint32_t steps = start[v]; steps < start[v + 1]; ++steps) {
          const int local = dir == 0 ? c : (c + 2) % 3;
          const int g = adj.across[3 * t + local];
          if (g < 0 || g == t0) break;
          const int cg = corner_of(tr.t[g], static_cast<int>(v));
          if (fan[3 * g + cg] >= 0) break;
          fan[3 * g + cg] = label;
          t = g;
          c = cg;
        }
      }
    }
    if (nfans > 1) {
      if (bad++ == 0) {
        example = static_cast<int>(v);
        example_fans = nfans;
      }
      extra_fans += static_cast<std::size_t>(nfans - 1);
    }
  }
  return r;
}

/// Every vertex must have its faces in one fan (a disk or a half-disk). Other
/// vertices ("bow-ties") are rejected, or split into one vertex per fan.
void check_vertex_fans(const std::string& path, Triangles& tr, VertexFans& fans, detail::BigVector<Vec3>& points,
                       const LoadParams& params, LoadReport& rep) {
  const std::size_t nv = points.size(), nt = tr.t.size();
  const detail::BigVector<int>& fan = fans.fan;
  const std::size_t bad = fans.bad, extra_fans = fans.extra_fans;
  const int example = fans.example, example_fans = fans.example_fans;
  if (!bad) return;
  if (!params.split_nonmanifold_vertices)
    fail(path, "non-manifold vertex " + std::to_string(example) + ": its faces form " +
                   std::to_string(example_fans) + " separate fans (a bow-tie; " +
                   plural(bad, "such vertex", "such vertices") + " in the file)");
  // One new vertex per extra fan.
  // Allocate copies in label order.
  std::vector<int> max_label(nv, 0);
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) max_label[tr.t[f][c]] = std::max(max_label[tr.t[f][c]], fan[3 * f + c]);
  std::vector<int> base(nv, -1);
  for (std::size_t v = 0; v < nv; ++v)
    if (max_label[v] > 0) {
      base[v] = static_cast<int>(points.size());
      for (int l = 1; l <= max_label[v]; ++l) points.push_back(points[v]);
    }
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) {
      const int label = fan[3 * f + c];
      if (label > 0) tr.t[f][c] = base[tr.t[f][c]] + label - 1;
    }
  rep.split_vertices = bad;
  rep.repairs.push_back("split " + plural(bad, "non-manifold vertex", "non-manifold vertices") + " into " +
                        plural(bad + extra_fans, "vertex", "vertices") + " (one per fan of faces)");
}

// The mesh's arrays were reserved (allocated, not yet touched): ask for huge
// pages on them from their first element on (std::vector storage is contiguous).
// They are about to be written in full: fault them in at once.
template <class T>
void prepare(T& first, std::size_t n) {
  detail::advise_huge(&first, n * sizeof(T));
  detail::populate(&first, n * sizeof(T));
}

void advise_vertex_storage(Mesh& mesh, std::size_t nv) {
  const VertexHandle v0(0);
  prepare(mesh.vertex(v0), nv);
  prepare(mesh.point(v0), nv);
  prepare(mesh.status(v0), nv);
}


/// Builds the half-edge structure of the checked triangles (consistently
/// oriented, every edge with one or two faces, every vertex one fan) with the
/// kernel calls, without add_face: no per-vertex search for existing
/// half-edges, and every array is written in one sequential pass or one pass
/// over the faces. The result is the mesh that add_face called on the
/// triangles in order gives (tests/mesh/test_io_connectivity.cpp checks it
/// handle by handle):
/// - edge e is created by the e-th (face, local edge) in face order whose edge
///   is new; its half-edge 2e runs as in that face, 2e+1 the other way;
/// - a face's half-edge is the one of its last corner (v2 -> v0);
/// - next/prev: around each face, and along each boundary loop (unique, since
///   a boundary vertex has one outgoing boundary half-edge);
/// - a vertex's half-edge: on the boundary, its outgoing boundary half-edge
///   (add_face keeps that invariant); inside, the outgoing half-edge of its
///   last face in order (it was the boundary half-edge of the gap that face
///   closed).
/// O(F), two writes per half-edge.
void connect(Mesh& mesh, const Triangles& tr, const Adjacency& adj, const detail::BigVector<int>& remap,
             std::size_t n_edges) {
  const std::size_t nt = tr.t.size();
  detail::BigVector<int> he;  // half-edge of corner edge 3f+i (t[i] -> t[i+1])
  detail::reserve_huge(he, 3 * nt);
  he.resize(3 * nt);
  bool boundary = false;
  // new_edge(a, b) for edge e = push_back + resizing every edge and half-edge
  // property by one + to-vertices b of 2e and a of 2e+1. The first edge is
  // made so (its arrays are then advised and faulted in), the others are
  // created together by resize (the same default elements, the same sizes)
  // and get their to-vertices below: the same mesh, without the per-edge
  // resizing (~1.2 -> ~0.6 ms at 50k, docs/morse.md, "Eleventh session, fourth round").
  int next_edge = 0;
  for (std::size_t f = 0; f < nt; ++f) {
    const auto& t = tr.t[f];
    for (int i = 0; i < 3; ++i) {
      const int g = adj.across[3 * f + i];
      if (g < 0 || static_cast<std::size_t>(g) > f) {
        const VertexHandle from(remap[t[i]]), to(remap[t[(i + 1) % 3]]);
        HalfedgeHandle h;
        if (next_edge == 0) {
          h = mesh.new_edge(from, to);
          prepare(mesh.edge(EdgeHandle(0)), n_edges);
          prepare(mesh.status(EdgeHandle(0)), n_edges);
          prepare(mesh.status(HalfedgeHandle(0)), 2 * n_edges);
          mesh.resize(mesh.n_vertices(), n_edges, 0);
        } else {
          h = HalfedgeHandle(2 * next_edge);
          mesh.set_vertex_handle(h, to);
          mesh.set_vertex_handle(HalfedgeHandle(2 * next_edge + 1), from);
        }
        ++next_edge;
        he[3 * f + i] = h.idx();
        boundary |= g < 0;
      } else {
        // The earlier face g runs this edge the other way (t[i+1] -> t[i]).
        he[3 * f + i] = he[3 * static_cast<std::size_t>(g) + corner_of(tr.t[g], t[(i + 1) % 3])] ^ 1;
      }
    }
  }
  // Faces likewise (new_face = push_back + resizing every face property by one).
  for (std::size_t f = 0; f < nt; ++f) {
    const FaceHandle fh = f == 0 ? mesh.new_face() : FaceHandle(static_cast<int>(f));
    if (f == 0) {
      prepare(mesh.face(fh), nt);
      prepare(mesh.status(fh), nt);
      mesh.resize(mesh.n_vertices(), mesh.n_edges(), nt);
    }
    const int* h = &he[3 * f];
    mesh.set_halfedge_handle(fh, HalfedgeHandle(h[2]));
    for (int i = 0; i < 3; ++i) {
      mesh.set_face_handle(HalfedgeHandle(h[i]), fh);
      mesh.set_next_halfedge_handle(HalfedgeHandle(h[i]), HalfedgeHandle(h[(i + 1) % 3]));
      mesh.set_halfedge_handle(VertexHandle(remap[tr.t[f][i]]), HalfedgeHandle(h[i]));
    }
  }
  if (!boundary) return;
  // Boundary half-edge opposite corner edge t[i] -> t[i+1] runs t[i+1] -> t[i].
  detail::BigVector<int> out;  // the outgoing boundary half-edge of each vertex
  detail::assign_huge(out, mesh.n_vertices(), -1);
  for (std::size_t k = 0; k < 3 * nt; ++k)
    if (adj.across[k] < 0) out[remap[tr.t[k / 3][(k % 3 + 1) % 3]]] = he[k] ^ 1;
  for (std::size_t k = 0; k < 3 * nt; ++k)
    if (adj.across[k] < 0)
      mesh.set_next_halfedge_handle(HalfedgeHandle(he[k] ^ 1), HalfedgeHandle(out[remap[tr.t[k / 3][k % 3]]]));
  for (std::size_t v = 0; v < out.size(); ++v)
    if (out[v] >= 0) mesh.set_halfedge_handle(VertexHandle(static_cast<int>(v)), HalfedgeHandle(out[v]));
}

/// The mesh of the checked triangles, without the unreferenced vertices when
/// repairing (their number in `unused`). Reads tr, adj and points only.
void assemble(const Triangles& tr, const Adjacency& adj, const detail::BigVector<Vec3>& points,
              const LoadParams& params, Mesh& mesh, std::size_t& unused) {
  // Unreferenced vertices.
  detail::BigVector<int> remap;
  detail::assign_huge(remap, points.size(), -1);
  for (const auto& t : tr.t)
    for (int v : t) remap[v] = 0;
  unused = static_cast<std::size_t>(std::count(remap.begin(), remap.end(), -1));
  int next = 0;
  for (auto& r : remap)
    if (r == 0 || !params.repair || unused == 0) r = next++;

  // Exact element counts (an edge has one or two faces): nothing is reallocated.
  std::size_t n_edges = 0;
  for (std::size_t k = 0; k < adj.across.size(); ++k)
    if (adj.across[k] < 0 || static_cast<std::size_t>(adj.across[k]) > k / 3) ++n_edges;
  const std::size_t n_vertices = static_cast<std::size_t>(next), n_faces = tr.t.size();
  mesh.reserve(n_vertices, n_edges, n_faces);
  for (std::size_t v = 0; v < points.size(); ++v) {
    if (remap[v] < 0) continue;
    const VertexHandle vh = mesh.add_vertex(points[v]);
    if (vh.idx() == 0) advise_vertex_storage(mesh, n_vertices);
  }
  connect(mesh, tr, adj, remap, n_edges);
}

Mesh build(const std::string& path, Soup& soup, LoadReport& rep, const LoadParams& params) {
  if (soup.merge_duplicates && params.repair) merge_exact_duplicates(soup, rep);
  Triangles tr = triangulate(path, soup, rep);
  detail::BigVector<Vec3>& points = soup.points;
  const std::size_t n_polygons = soup.n_polygons();
  detail::BigVector<std::size_t>().swap(soup.offsets);
  detail::BigVector<Index>().swap(soup.indices);
  if (tr.t.empty())
  {
    std::string reasons;
    for (const auto& d : rep.drop_reasons) reasons += (reasons.empty() ? "" : "; ") + d;
    fail(path, "no usable faces (all " + plural(n_polygons, "face", "faces") + " were dropped: " + reasons + ")");
  }
  Adjacency adj;
  if (!build_adjacency(path, tr, points.size(), adj)) {
    drop_duplicate_faces(tr, points.size(), rep);
    build_adjacency(path, tr, points.size(), adj);
  }
  orient(path, tr, adj, params, rep);

  // The vertex-fan check reads tr and adj only, and so does the assembly of
  // the mesh: on large meshes the check runs on a helper thread beside the
  // assembly (the check's result is almost always "no bow-tie"; when it is not,
  // the mesh is assembled again after the repair, or the check's error is
  // thrown, as in the sequential order). Measured: docs/morse.md, "Eleventh
  // session, fourth round".
  VertexFans fans;
  Mesh mesh;
  std::size_t unused = 0;
  constexpr std::size_t min_parallel_faces = 16384;
  bool assembled = false;
  if (tr.t.size() >= min_parallel_faces && std::thread::hardware_concurrency() > 1) {
    std::exception_ptr failed;
    std::thread helper;
    try {
      helper = std::thread([&] {
        try {
          fans = find_vertex_fans(tr, adj, points.size());
        } catch (...) {
          failed = std::current_exception();
        }
      });
    } catch (const std::system_error&) {
      // no thread: the check runs below, sequentially
    }
    if (helper.joinable()) {
      detail::place_beside(helper);
      try {
        assemble(tr, adj, points, params, mesh, unused);
      } catch (...) {
        helper.join();
        throw;
      }
      helper.join();
      if (failed) std::rethrow_exception(failed);
      assembled = true;
    } else {
      fans = find_vertex_fans(tr, adj, points.size());
    }
  } else {
    fans = find_vertex_fans(tr, adj, points.size());
  }
  check_vertex_fans(path, tr, fans, points, params, rep);
  if (assembled && fans.bad != 0) {  // bow-ties split: the triangles changed
    mesh.clean();
    assembled = false;
  }
  if (!assembled) assemble(tr, adj, points, params, mesh, unused);
  if (unused && params.repair) {
    rep.removed_vertices = unused;
    rep.repairs.push_back("removed " + plural(unused, "unreferenced vertex", "unreferenced vertices"));
  }
  if (mesh.n_faces() == 0) fail(path, "no usable faces");
  return mesh;
}

// ---------------------------------------------------------------------------
// .om through OpenMesh (it carries persistent properties)

class QuietOpenMesh {
 public:
  QuietOpenMesh() {
    was_err_ = omerr().is_enabled();
    was_log_ = omlog().is_enabled();
    was_out_ = omout().is_enabled();
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~QuietOpenMesh() {
    if (was_err_) omerr().enable();
    if (was_log_) omlog().enable();
    if (was_out_) omout().enable();
  }

 private:
  bool was_err_, was_log_, was_out_;
};

Mesh load_om(const std::string& path, const std::string& data, LoadReport& rep) {
  if (data.size() < 16 || data[0] != 'O' || data[1] != 'M') fail(path, "not an OpenMesh .om file (no 'OM' magic)");
  std::uint32_t nv, nf;
  std::memcpy(&nv, data.data() + 4, 4);
  std::memcpy(&nf, data.data() + 8, 4);
  rep.declared_vertices = nv;
  rep.declared_faces = nf;
  if (nf == 0) fail(path, "no faces (the file declares none)");
  Mesh mesh;
  std::istringstream in(data, std::ios::binary);
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::Custom;
  bool ok;
  {
    QuietOpenMesh quiet;
    ok = OpenMesh::IO::read_mesh(mesh, in, ".om", opt);
  }
  if (!ok) fail(path, "the OpenMesh .om reader could not read the file (corrupt or truncated)");
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      fail(path, "vertex " + std::to_string(v.idx()) + " has a non-finite coordinate " + describe_point(p));
    if (std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])}) > kMaxCoordinate)
      fail(path, "vertex " + std::to_string(v.idx()) + " has a coordinate beyond 1e150 " + describe_point(p));
  }
  // OpenMesh's reader stops quietly at the end of the data: a short read is a truncated file.
  if (mesh.n_faces() < nf || mesh.n_vertices() < nv)
    fail(path, "truncated or corrupt .om file: read " + std::to_string(mesh.n_vertices()) + " of " +
                   std::to_string(nv) + " vertices and " + std::to_string(mesh.n_faces()) + " of " +
                   std::to_string(nf) + " faces");
  return mesh;
}

// ---------------------------------------------------------------------------
// Writers

class Out {
 public:
  void put(std::string_view s) { buf_.append(s.data(), s.size()); }
  void put(char c) { buf_.push_back(c); }
  void num(double x) {
    char b[40];
    auto r = std::to_chars(b, b + sizeof b, x);  // shortest round-trip form
    buf_.append(b, r.ptr);
  }
  void num(long long x) {
    char b[24];
    auto r = std::to_chars(b, b + sizeof b, x);
    buf_.append(b, r.ptr);
  }
  template <class T>
  void raw(T x) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    if (!host_little_endian()) std::reverse(b, b + sizeof(T));
    buf_.append(reinterpret_cast<const char*>(b), sizeof(T));
  }
  void write(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) fail(path, std::string("cannot open for writing (") + std::strerror(errno) + ")");
    const bool ok = std::fwrite(buf_.data(), 1, buf_.size(), f) == buf_.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) fail(path, "write failed");
  }

 private:
  std::string buf_;
};

struct Flat {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> tris;
};

Flat flatten(const Mesh& mesh) {
  Flat fl;
  std::vector<int> id(mesh.n_vertices(), -1);
  for (auto v : mesh.vertices()) {  // skips deleted elements
    id[v.idx()] = static_cast<int>(fl.points.size());
    fl.points.push_back(mesh.point(v));
  }
  fl.tris.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : mesh.fv_range(f))
      if (k < 3) t[k++] = id[v.idx()];
    fl.tris.push_back(t);
  }
  return fl;
}

Vec3 face_normal(const Flat& fl, const std::array<int, 3>& t) {
  Vec3 n = cross(fl.points[t[1]] - fl.points[t[0]], fl.points[t[2]] - fl.points[t[0]]);
  const double l = n.norm();
  return l > 0 ? n / l : Vec3(0, 0, 0);
}

void check_not_empty(const std::string& path, std::string_view data) {
  if (data.empty()) fail(path, "empty file");
  for (char ch : data)
    if (!is_space(ch)) return;
  fail(path, "empty file (only whitespace)");
}

}  // namespace

std::string mesh_extension(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  const auto dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return "";
  std::string ext = name.substr(dot + 1);
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}

Mesh load_mesh(const std::string& path, LoadReport* report, const LoadParams& params) {
  LoadReport local;
  LoadReport& rep = report ? *report : local;
  rep = LoadReport{};
  rep.path = path;
  const std::string ext = mesh_extension(path);
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl" && ext != "om")
    fail(path, "unknown mesh format '" + (ext.empty() ? std::string("(no extension)") : "." + ext) +
                   "' (expected .off, .obj, .ply, .stl or .om)");
  if (ext == "om") {
    rep.format = "om";
    const std::string data = read_whole_file(path);
    check_not_empty(path, data);
    return load_om(path, data, rep);
  }
  Soup soup;
  {
  const detail::FileData file(path);
  const std::string_view data = file.view();
  check_not_empty(path, data);
  if (ext == "off") {
    rep.format = "off";
    soup = parse_off(path, data);
  } else if (ext == "obj") {
    rep.format = "obj";
    soup = parse_obj(path, data);
  } else if (ext == "ply") {
    soup = parse_ply(path, data, rep.format);
  } else {
    soup = parse_stl(path, data, rep.format);
  }
  }
  rep.declared_vertices = soup.declared_vertices;
  rep.declared_faces = soup.declared_faces;
  return build(path, soup, rep, params);
}

void save_mesh(const Mesh& mesh, const std::string& path, const SaveParams& params) {
  const std::string ext = mesh_extension(path);
  if (ext == "om") {
    bool has_deleted = false;
    for (auto v : mesh.all_vertices()) has_deleted |= mesh.status(v).deleted();
    for (auto f : mesh.all_faces()) has_deleted |= mesh.status(f).deleted();
    std::ofstream out(path, std::ios::binary);
    if (!out) fail(path, std::string("cannot open for writing (") + std::strerror(errno) + ")");
    OpenMesh::IO::Options opt = OpenMesh::IO::Options::Binary | OpenMesh::IO::Options::Custom;
    bool ok;
    QuietOpenMesh quiet;
    if (has_deleted) {
      Mesh copy = mesh;
      copy.garbage_collection();
      ok = OpenMesh::IO::write_mesh(copy, out, ".om", opt);
    } else {
      ok = OpenMesh::IO::write_mesh(mesh, out, ".om", opt);
    }
    out.close();
    if (!ok || !out) fail(path, "the OpenMesh .om writer failed");
    return;
  }
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    fail(path, "unknown mesh format '" + (ext.empty() ? std::string("(no extension)") : "." + ext) +
                   "' for writing (expected .off, .obj, .ply, .stl or .om)");
  const Flat fl = flatten(mesh);
  Out o;
  const auto nv = static_cast<long long>(fl.points.size());
  const auto nf = static_cast<long long>(fl.tris.size());
  if (ext == "off") {
    o.put("OFF\n");
    o.num(nv);
    o.put(' ');
    o.num(nf);
    o.put(" 0\n");
    for (const auto& p : fl.points) {
      o.num(p[0]); o.put(' '); o.num(p[1]); o.put(' '); o.num(p[2]); o.put('\n');
    }
    for (const auto& t : fl.tris) {
      o.put("3 ");
      o.num(static_cast<long long>(t[0])); o.put(' ');
      o.num(static_cast<long long>(t[1])); o.put(' ');
      o.num(static_cast<long long>(t[2])); o.put('\n');
    }
  } else if (ext == "obj") {
    o.put("# written by reebtool\n");
    for (const auto& p : fl.points) {
      o.put("v "); o.num(p[0]); o.put(' '); o.num(p[1]); o.put(' '); o.num(p[2]); o.put('\n');
    }
    for (const auto& t : fl.tris) {
      o.put("f ");
      o.num(static_cast<long long>(t[0]) + 1); o.put(' ');
      o.num(static_cast<long long>(t[1]) + 1); o.put(' ');
      o.num(static_cast<long long>(t[2]) + 1); o.put('\n');
    }
  } else if (ext == "ply") {
    o.put("ply\n");
    o.put(params.binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n");
    o.put("comment written by reebtool\nelement vertex ");
    o.num(nv);
    o.put("\nproperty double x\nproperty double y\nproperty double z\nelement face ");
    o.num(nf);
    o.put("\nproperty list uchar int vertex_indices\nend_header\n");
    for (const auto& p : fl.points) {
      if (params.binary) {
        o.raw(p[0]); o.raw(p[1]); o.raw(p[2]);
      } else {
        o.num(p[0]); o.put(' '); o.num(p[1]); o.put(' '); o.num(p[2]); o.put('\n');
      }
    }
    for (const auto& t : fl.tris) {
      if (params.binary) {
        o.raw(static_cast<std::uint8_t>(3));
        for (int v : t) o.raw(static_cast<std::int32_t>(v));
      } else {
        o.put("3 ");
        o.num(static_cast<long long>(t[0])); o.put(' ');
        o.num(static_cast<long long>(t[1])); o.put(' ');
        o.num(static_cast<long long>(t[2])); o.put('\n');
      }
    }
  } else {  // stl
    if (params.binary) {
      std::string header = "binary STL written by reebtool";
      header.resize(80, ' ');
      o.put(header);
      o.raw(static_cast<std::uint32_t>(nf));
      for (const auto& t : fl.tris) {
        const Vec3 n = face_normal(fl, t);
        for (int k = 0; k < 3; ++k) o.raw(static_cast<float>(n[k]));
        for (int v : t)
          for (int k = 0; k < 3; ++k) o.raw(static_cast<float>(fl.points[v][k]));
        o.raw(static_cast<std::uint16_t>(0));
      }
    } else {
      o.put("solid reebtool\n");
      for (const auto& t : fl.tris) {
        const Vec3 n = face_normal(fl, t);
        o.put(" facet normal "); o.num(n[0]); o.put(' '); o.num(n[1]); o.put(' '); o.num(n[2]);
        o.put("\n  outer loop\n");
        for (int v : t) {
          o.put("   vertex ");
          o.num(fl.points[v][0]); o.put(' '); o.num(fl.points[v][1]); o.put(' '); o.num(fl.points[v][2]);
          o.put('\n');
        }
        o.put("  endloop\n endfacet\n");
      }
      o.put("endsolid reebtool\n");
    }
  }
  o.write(path);
}

}  // namespace reeb
