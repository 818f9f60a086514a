#include "reeb/dynamic/animation.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>

#include "frame_text.h"
#include "reeb/mesh/attributes.h"
#include "reeb/mesh/errors.h"

namespace reeb::dynamic {

namespace fs = std::filesystem;

bool natural_less(const std::string& a, const std::string& b) {
  auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      // Compare the values without converting (runs may exceed 64 bits): skip
      // leading zeros, then longer is larger, then lexicographic.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      for (std::size_t k = 0; k < ie - is; ++k)
        if (a[is + k] != b[js + k]) return a[is + k] < b[js + k];
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if (i < a.size() || j < b.size()) return i >= a.size();  // a proper prefix comes first
  return a < b;  // equal up to leading zeros: plain order keeps the order strict
}

std::vector<std::string> list_frames(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InvalidInputError(dir + ": not a folder (expected a folder of frame meshes)");
  std::vector<std::pair<std::string, std::string>> files;  // (file name, path)
  fs::directory_iterator it(dir, ec);
  if (ec) throw InvalidInputError(dir + ": cannot read the folder (" + ec.message() + ")");
  for (const auto& entry : it) {
    std::error_code e2;
    if (!entry.is_regular_file(e2)) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl" && ext != ".om") continue;
    files.emplace_back(entry.path().filename().string(), entry.path().string());
  }
  if (files.empty()) throw InvalidInputError(dir + ": no mesh files (off, obj, ply, stl, om) in the folder");
  std::sort(files.begin(), files.end(), [](const auto& x, const auto& y) { return natural_less(x.first, y.first); });
  std::vector<std::string> out;
  out.reserve(files.size());
  for (auto& f : files) out.push_back(std::move(f.second));
  return out;
}

namespace {

/// Flat face list (3 vertex indices per face, in face order).
std::vector<int> face_list(const Mesh& mesh) {
  std::vector<int> out;
  out.reserve(mesh.n_faces() * 3);
  for (auto f : mesh.faces())
    for (auto v : mesh.fv_range(f)) out.push_back(v.idx());
  return out;
}

std::string face_text(const std::vector<int>& faces, std::size_t f) {
  return "(" + std::to_string(faces[3 * f]) + " " + std::to_string(faces[3 * f + 1]) + " " +
         std::to_string(faces[3 * f + 2]) + ")";
}

/// Builds an animation frame by frame; `add` is called for frames 0, 1, ... in order.
class Builder {
 public:
  Builder(const AnimationParams& params, std::size_t n) : params_(params), n_(n) {
    if (n < 2)
      throw InvalidInputError("an animation needs at least 2 frames (" + std::to_string(n) + " given)");
    anim_.frames.reserve(n);
    anim_.names.reserve(n);
  }

  void add(const Mesh& frame, const std::string& name) {
    for (auto v : frame.vertices()) {
      const Vec3& p = frame.point(v);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw InvalidInputError(name + ": vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
    }
    if (anim_.frames.empty()) {
      first(frame, name);
    } else {
      check(frame, name);
      std::vector<Vec3> pos(anim_.mesh.n_vertices());
      for (auto v : frame.vertices()) pos[v.idx()] = frame.point(v);
      place_caps(pos);
      anim_.frames.push_back(std::move(pos));
    }
    anim_.names.push_back(name);
    progress(static_cast<double>(anim_.frames.size()) / n_);
  }

  /// Reports `fraction` unless a larger one was reported (frames read ahead
  /// positions-only report first).
  void progress(double fraction) {
    if (fraction <= reported_) return;
    reported_ = fraction;
    report_progress(params_.progress, "loading frames", fraction);
  }

  /// A later frame read positions-only (original vertices, connectivity
  /// known to equal the first frame's).
  void add_positions(std::vector<Vec3>&& pos, const std::string& name) {
    pos.resize(anim_.mesh.n_vertices());
    place_caps(pos);
    anim_.frames.push_back(std::move(pos));
    anim_.names.push_back(name);
    progress(static_cast<double>(anim_.frames.size()) / n_);
  }

  Animation finish() { return std::move(anim_); }

 private:
  void first(const Mesh& frame, const std::string& name) {
    if (frame.n_faces() == 0) throw InvalidInputError(name + ": the first frame has no faces");
    anim_.mesh = frame;
    anim_.original_vertices = frame.n_vertices();
    anim_.original_faces = frame.n_faces();
    faces0_ = face_list(frame);
    name0_ = name;
    bool open = false;
    for (auto h : anim_.mesh.halfedges())
      if (anim_.mesh.is_boundary(h)) {
        open = true;
        break;
      }
    if (params_.cap && open) {
      try {
        anim_.cap = cap_boundaries(anim_.mesh);
      } catch (const Error& e) {
        throw InvalidInputError(name + ": " + e.what());
      }
      // A cap vertex's one-ring is exactly its boundary loop.
      for (std::size_t c = anim_.original_vertices; c < anim_.mesh.n_vertices(); ++c) {
        std::vector<int> loop;
        for (auto w : anim_.mesh.vv_range(VertexHandle(static_cast<int>(c)))) loop.push_back(w.idx());
        anim_.cap_loops.push_back(std::move(loop));
      }
    }
    std::vector<Vec3> pos(anim_.mesh.n_vertices());
    for (auto v : anim_.mesh.vertices()) pos[v.idx()] = anim_.mesh.point(v);
    anim_.frames.push_back(std::move(pos));
  }

  void check(const Mesh& frame, const std::string& name) const {
    const std::string head = name + ": connectivity differs from frame 0 (" + name0_ + "): ";
    if (frame.n_vertices() != anim_.original_vertices)
      throw InvalidInputError(head + std::to_string(frame.n_vertices()) + " vertices, frame 0 has " +
                              std::to_string(anim_.original_vertices));
    if (frame.n_faces() != anim_.original_faces)
      throw InvalidInputError(head + std::to_string(frame.n_faces()) + " faces, frame 0 has " +
                              std::to_string(anim_.original_faces));
    const std::vector<int> faces = face_list(frame);
    for (std::size_t f = 0; f < anim_.original_faces; ++f)
      if (faces[3 * f] != faces0_[3 * f] || faces[3 * f + 1] != faces0_[3 * f + 1] ||
          faces[3 * f + 2] != faces0_[3 * f + 2])
        throw InvalidInputError(head + "face " + std::to_string(f) + " is " + face_text(faces, f) +
                                ", frame 0 has " + face_text(faces0_, f));
  }

  void place_caps(std::vector<Vec3>& pos) const {
    for (std::size_t i = 0; i < anim_.cap_loops.size(); ++i) {
      Vec3 c(0, 0, 0);
      for (int v : anim_.cap_loops[i]) c += pos[v];
      pos[anim_.original_vertices + i] = c / static_cast<double>(anim_.cap_loops[i].size());
    }
  }

  const AnimationParams& params_;
  std::size_t n_;
  Animation anim_;
  std::vector<int> faces0_;
  std::string name0_;
  double reported_ = 0;
};

/// Positions of frames 1..n-1 read positions-only when their layout equals
/// `reference` (empty vector: left to load_mesh). Frames are taken from a
/// shared counter by `threads` threads; only the calling thread reports progress.
std::vector<std::vector<Vec3>> read_positions(const std::vector<std::string>& paths, const std::string& reference,
                                              std::size_t n_vertices, unsigned threads, Builder& builder) {
  const std::size_t n = paths.size();
  std::vector<std::vector<Vec3>> pos(n);
  std::atomic<std::size_t> next{1}, done{1};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  auto work = [&](bool reporter) {
    try {
      detail::FrameText text;
      std::string buffer;
      for (std::size_t t; !failed && (t = next++) < n;) {
        if (detail::read_frame_text(paths[t], &reference, text, buffer) == detail::FrameRead::ok &&
            text.points.size() == n_vertices)
          pos[t] = std::move(text.points);
        const std::size_t d = ++done;
        if (reporter) builder.progress(static_cast<double>(d) / n);
      }
    } catch (...) {
      if (!failed.exchange(true)) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  try {
    for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work, false);
  } catch (const std::system_error&) {
    // No thread available: the calling thread reads every frame.
  }
  work(true);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return pos;
}

}  // namespace

Animation load_animation(const std::vector<std::string>& paths, const AnimationParams& params) {
  Builder b(params, paths.size());
  report_progress(params.progress, "loading frames", 0.0);
  LoadReport report;
  const Mesh first = load_mesh(paths[0], &report, params.load);
  b.add(first, paths[0]);
  // The fast path needs frame 0's vertices exactly as the file lists them.
  detail::FrameText text0;
  bool fast = params.positions_only && paths.size() > 1 && report.removed_vertices == 0 &&
              report.merged_vertices == 0 && report.split_vertices == 0;
  if (fast) {
    std::string buffer;
    fast = detail::read_frame_text(paths[0], nullptr, text0, buffer) == detail::FrameRead::ok &&
           text0.points.size() == first.n_vertices();
    for (std::size_t v = 0; fast && v < text0.points.size(); ++v)
      fast = text0.points[v] == first.point(VertexHandle(static_cast<int>(v)));
  }
  std::vector<std::vector<Vec3>> pos;
  if (fast) {
    unsigned threads = params.threads ? params.threads : std::min(2u, std::max(1u, std::thread::hardware_concurrency()));
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, paths.size() - 1));
    pos = read_positions(paths, text0.layout, first.n_vertices(), threads, b);
  }
  for (std::size_t t = 1; t < paths.size(); ++t) {
    if (t < pos.size() && !pos[t].empty()) {
      b.add_positions(std::move(pos[t]), paths[t]);
    } else {
      Mesh m = load_mesh(paths[t], nullptr, params.load);
      b.add(m, paths[t]);
    }
  }
  return b.finish();
}

Animation load_animation_folder(const std::string& dir, const AnimationParams& params) {
  return load_animation(list_frames(dir), params);
}

Animation animation_from_meshes(const std::vector<Mesh>& frames, const std::vector<std::string>& names,
                                const AnimationParams& params) {
  if (!names.empty() && names.size() != frames.size())
    throw InvalidInputError("animation_from_meshes: " + std::to_string(names.size()) + " names for " +
                            std::to_string(frames.size()) + " frames");
  Builder b(params, frames.size());
  for (std::size_t t = 0; t < frames.size(); ++t) b.add(frames[t], names.empty() ? "frame " + std::to_string(t) : names[t]);
  return b.finish();
}

std::vector<double> original_vertex_values(const Animation& anim, const std::vector<double>& values) {
  if (values.size() != anim.mesh.n_vertices())
    throw InvalidInputError("original_vertex_values: " + std::to_string(values.size()) + " values for " +
                            std::to_string(anim.mesh.n_vertices()) + " vertices");
  return std::vector<double>(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(anim.original_vertices));
}

}  // namespace reeb::dynamic
