#include "frame_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <system_error>

#include "reeb/mesh/io.h"

namespace reeb::dynamic::detail {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_space(char c) { return is_blank(c) || c == '\n'; }

bool read_file(const std::string& path, std::string& buffer) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  bool ok = std::fseek(f, 0, SEEK_END) == 0;
  const long size = ok ? std::ftell(f) : -1;
  ok = ok && size >= 0 && std::fseek(f, 0, SEEK_SET) == 0;
  if (ok) {
    buffer.resize(static_cast<std::size_t>(size));
    ok = std::fread(buffer.data(), 1, buffer.size(), f) == buffer.size();
    // A file that grew while being read is left to load_mesh.
    ok = ok && std::fgetc(f) == EOF;
  }
  std::fclose(f);
  return ok;
}

/// Appends (record mode) or compares (reference mode) the layout bytes.
class LayoutSink {
 public:
  LayoutSink(const std::string* reference, std::string& out) : ref_(reference), out_(out) {
    if (!ref_) out_.clear();
  }
  /// False when the bytes differ from the reference.
  bool put(const char* b, std::size_t n) {
    if (!ref_) {
      out_.append(b, n);
      return true;
    }
    if (n > ref_->size() - pos_ || std::memcmp(ref_->data() + pos_, b, n) != 0) return false;
    pos_ += n;
    return true;
  }
  bool put(std::string_view s) { return put(s.data(), s.size()); }
  /// True when the whole reference has been matched.
  bool complete() const { return !ref_ || pos_ == ref_->size(); }

 private:
  const std::string* ref_;
  std::string& out_;
  std::size_t pos_ = 0;
};

/// load_mesh's number rule: blanks, an optional '+', a number that ends at a
/// blank, a newline or the end. Out-of-range values are left to load_mesh.
bool read_double(const char*& p, const char* end, double& x) {
  while (p < end && is_blank(*p)) ++p;
  const char* b = p;
  if (b < end && *b == '+') ++b;
  auto r = std::from_chars(b, end, x);
  if (r.ec != std::errc()) return false;
  if (r.ptr < end && !is_space(*r.ptr)) return false;
  if (!std::isfinite(x)) return false;
  p = r.ptr;
  return true;
}

bool read_point(const char*& p, const char* end, std::vector<Vec3>& points) {
  Vec3 v;
  for (int k = 0; k < 3; ++k)
    if (!read_double(p, end, v[k])) return false;
  points.push_back(v);
  return true;
}

FrameRead read_obj(std::string_view data, LayoutSink& sink, FrameText& out) {
  static const char kMarker[] = "v\n";
  const char* p = data.data();
  const char* const end = p + data.size();
  out.points.reserve(data.size() / 40);
  while (p < end) {
    const char* line = p;
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* line_end = nl ? nl : end;  // excluding the newline
    const char* q = p;
    while (q < line_end && is_blank(*q)) ++q;
    const char* key = q;
    while (q < line_end && !is_blank(*q)) ++q;
    if (q - key == 1 && *key == 'v') {
      if (!sink.put(kMarker, 2)) return FrameRead::differs;
      if (!read_point(q, line_end, out.points)) return FrameRead::unsupported;
    } else if (q - key == 1 && *key == 'f') {
      if (!sink.put(line, static_cast<std::size_t>(line_end - line)) || !sink.put("\n", 1)) return FrameRead::differs;
    }
    p = nl ? nl + 1 : end;
  }
  return sink.complete() ? FrameRead::ok : FrameRead::differs;
}

/// Blanks, newlines and '#' comments (load_mesh's OFF rule).
void skip_space(const char*& p, const char* end) {
  while (p < end) {
    if (is_space(*p)) {
      ++p;
    } else if (*p == '#') {
      while (p < end && *p != '\n') ++p;
    } else {
      break;
    }
  }
}

void next_line(const char*& p, const char* end) {
  while (p < end && *p != '\n') ++p;
  if (p < end) ++p;
}

bool read_count(const char*& p, const char* end, long& n) {
  while (p < end && is_blank(*p)) ++p;
  const char* b = p;
  if (b < end && *b == '+') ++b;
  auto r = std::from_chars(b, end, n);
  if (r.ec != std::errc() || n < 0 || (r.ptr < end && !is_space(*r.ptr))) return false;
  p = r.ptr;
  return true;
}

FrameRead read_off(std::string_view data, LayoutSink& sink, FrameText& out) {
  const char* p = data.data();
  const char* const end = p + data.size();
  skip_space(p, end);
  const char* w = p;
  while (p < end && !is_space(*p)) ++p;
  const std::string_view head(w, static_cast<std::size_t>(p - w));
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF") return FrameRead::unsupported;
  if (head.substr(0, head.size() - 3).find_first_not_of("STCN") != std::string_view::npos)
    return FrameRead::unsupported;
  while (p < end && is_blank(*p)) ++p;
  if (p < end && *p != '\n' && *p != '#') {
    // Counts on the header line, or "OFF BINARY".
    const char* b = p;
    while (b < end && !is_space(*b)) ++b;
    if (std::string_view(p, static_cast<std::size_t>(b - p)) == "BINARY") return FrameRead::unsupported;
  }
  skip_space(p, end);
  long nv = 0, nf = 0;
  if (!read_count(p, end, nv) || !read_count(p, end, nf)) return FrameRead::unsupported;
  next_line(p, end);
  if (!sink.put(std::to_string(nv) + " " + std::to_string(nf) + "\n")) return FrameRead::differs;
  // Every vertex line needs at least 6 bytes: do not trust a huge count.
  if (static_cast<std::size_t>(nv) > data.size() / 6 + 1) return FrameRead::unsupported;
  out.points.reserve(static_cast<std::size_t>(nv));
  for (long i = 0; i < nv; ++i) {
    skip_space(p, end);
    if (p >= end) return FrameRead::unsupported;
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* line_end = nl ? nl : end;
    if (!read_point(p, line_end, out.points)) return FrameRead::unsupported;
    p = nl ? nl + 1 : end;
  }
  if (!sink.put(p, static_cast<std::size_t>(end - p))) return FrameRead::differs;
  return sink.complete() ? FrameRead::ok : FrameRead::differs;
}

}  // namespace

FrameRead read_frame_text(const std::string& path, const std::string* reference, FrameText& out,
                          std::string& buffer) {
  out.points.clear();
  const std::string ext = mesh_extension(path);
  if (ext != "obj" && ext != "off") return FrameRead::unsupported;
  if (!read_file(path, buffer)) return FrameRead::unsupported;
  LayoutSink sink(reference, out.layout);
  const std::string_view data(buffer);
  return ext == "obj" ? read_obj(data, sink, out) : read_off(data, sink, out);
}

}  // namespace reeb::dynamic::detail
