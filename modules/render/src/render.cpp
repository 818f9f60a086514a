#include "reeb/render/render.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "reeb/mesh/errors.h"

namespace reeb::render {
namespace {

constexpr int kMaxSize = 16384;

void check_params(const Mesh& mesh, const RenderParams& p) {
  auto bad = [](const std::string& what) { throw InvalidInputError("render: " + what); };
  if (p.width < 1 || p.height < 1 || p.width > kMaxSize || p.height > kMaxSize)
    bad("image size " + std::to_string(p.width) + "x" + std::to_string(p.height) + " is outside [1, " +
        std::to_string(kMaxSize) + "]");
  if (p.supersample < 1 || p.supersample > 4)
    bad("supersample must be 1, 2, 3 or 4 (got " + std::to_string(p.supersample) + ")");
  if (static_cast<long long>(p.width) * p.height * p.supersample * p.supersample > (1LL << 28))
    bad("image too large with supersampling");
  if (!p.face_colors.empty() && p.face_colors.size() != mesh.n_faces())
    bad("face_colors has " + std::to_string(p.face_colors.size()) + " entries for " +
        std::to_string(mesh.n_faces()) + " faces");
  if (!p.vertex_colors.empty() && p.vertex_colors.size() != mesh.n_vertices())
    bad("vertex_colors has " + std::to_string(p.vertex_colors.size()) + " entries for " +
        std::to_string(mesh.n_vertices()) + " vertices");
  auto finite = [](const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); };
  if (!finite(p.view) || p.view.norm() == 0) bad("view direction must be finite and non-zero");
  if (!finite(p.up) || p.up.norm() == 0) bad("up direction must be finite and non-zero");
  if (!finite(p.light) || p.light.norm() == 0) bad("light direction must be finite and non-zero");
  if (!(p.margin >= 0 && p.margin < 0.5)) bad("margin must be in [0, 0.5)");
  if (p.perspective && !(p.fov_degrees > 1 && p.fov_degrees < 170)) bad("fov_degrees must be in (1, 170)");
  if (p.fit_box && (!finite((*p.fit_box)[0]) || !finite((*p.fit_box)[1]))) bad("fit_box must be finite");
  for (const auto& s : p.segments)
    if (!finite(s.a) || !finite(s.b) || !std::isfinite(s.width) || s.width < 0) bad("overlay segment is not finite");
  for (const auto& q : p.points)
    if (!finite(q.position) || !std::isfinite(q.radius) || q.radius < 0) bad("overlay point is not finite");
  if (!std::isfinite(p.outline_width) || p.outline_width < 0) bad("outline_width must be >= 0");
  for (auto v : mesh.vertices())
    if (!finite(mesh.point(v))) bad("vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
}

/// Orthographic or perspective camera fitted to a set of points.
struct Camera {
  Vec3 u, v, w, center;
  bool perspective = false;
  double eye_distance = 0;
  double scale = 1, cx = 0, cy = 0;  // projected-plane centre
  double half_w = 0, half_h = 0;     // half the (supersampled) image size

  // Camera-plane coordinates before fitting.
  void plane(const Vec3& p, double& x, double& y, double& depth) const {
    const Vec3 d = p - center;
    x = OpenMesh::dot(d, u);
    y = OpenMesh::dot(d, v);
    const double z = OpenMesh::dot(d, w);
    if (perspective) {
      const double ze = std::max(eye_distance - z, 1e-12 * eye_distance);
      x /= ze;
      y /= ze;
      depth = -1.0 / ze;  // affine in screen space, smaller = nearer
    } else {
      depth = -z;
    }
  }
  // Screen coordinates (pixels, y down) and depth key.
  void project(const Vec3& p, double& sx, double& sy, double& depth) const {
    double x, y;
    plane(p, x, y, depth);
    sx = half_w + scale * (x - cx);
    sy = half_h - scale * (y - cy);
  }
};

Camera make_camera(const Mesh& mesh, const RenderParams& p, int ws, int hs) {
  Camera cam;
  cam.w = p.view.normalized();
  Vec3 up = p.up - OpenMesh::dot(p.up, cam.w) * cam.w;
  if (up.norm() < 1e-9 * p.up.norm()) {  // looking along `up`: pick any perpendicular
    up = std::abs(cam.w[2]) < 0.9 ? Vec3(0, 0, 1) : Vec3(1, 0, 0);
    up -= OpenMesh::dot(up, cam.w) * cam.w;
  }
  cam.v = up.normalized();
  cam.u = OpenMesh::cross(cam.v, cam.w);
  cam.perspective = p.perspective;
  cam.half_w = 0.5 * ws;
  cam.half_h = 0.5 * hs;

  // Fit set: the fit box corners, or every vertex and overlay element.
  std::vector<Vec3> fit;
  if (p.fit_box) {
    const Vec3 a = (*p.fit_box)[0], b = (*p.fit_box)[1];
    for (int i = 0; i < 8; ++i) fit.emplace_back(i & 1 ? b[0] : a[0], i & 2 ? b[1] : a[1], i & 4 ? b[2] : a[2]);
  } else {
    fit.reserve(mesh.n_vertices() + 2 * p.segments.size() + p.points.size());
    for (auto v : mesh.vertices()) fit.push_back(mesh.point(v));
    for (const auto& s : p.segments) {
      fit.push_back(s.a);
      fit.push_back(s.b);
    }
    for (const auto& q : p.points) fit.push_back(q.position);
  }
  if (fit.empty()) fit.emplace_back(0, 0, 0);
  Vec3 lo = fit[0], hi = fit[0];
  for (const auto& q : fit) {
    lo.minimize(q);
    hi.maximize(q);
  }
  cam.center = 0.5 * (lo + hi);
  double radius = 0.5 * (hi - lo).norm();
  if (!(radius > 0)) radius = 1;
  if (cam.perspective) {
    // Bounding sphere fits the field of view, eye outside the sphere.
    cam.eye_distance = radius / std::sin(0.5 * p.fov_degrees * M_PI / 180) * 1.02;
  }
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& q : fit) {
    double x, y, d;
    cam.plane(q, x, y, d);
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  double ex = x1 - x0, ey = y1 - y0;
  const double tiny = 1e-12 * (cam.perspective ? 1.0 : radius);
  if (!(ex > tiny) && !(ey > tiny)) ex = ey = (cam.perspective ? 1.0 : 2 * radius);
  const double avail_w = ws * (1 - 2 * p.margin), avail_h = hs * (1 - 2 * p.margin);
  double s = std::numeric_limits<double>::infinity();
  if (ex > tiny) s = std::min(s, avail_w / ex);
  if (ey > tiny) s = std::min(s, avail_h / ey);
  cam.scale = s;
  cam.cx = 0.5 * (x0 + x1);
  cam.cy = 0.5 * (y0 + y1);
  return cam;
}

inline std::uint8_t to_byte(double x) { return static_cast<std::uint8_t>(std::clamp(x, 0.0, 255.0) + 0.5); }

Color hsv(double h, double s, double v) {
  h = (h - std::floor(h)) * 6;
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r, g, b;
  switch (i) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  return {to_byte(255 * r), to_byte(255 * g), to_byte(255 * b)};
}

template <std::size_t N>
Color ramp(const Color (&keys)[N], double t) {
  if (std::isnan(t)) return {128, 128, 128};
  t = std::clamp(t, 0.0, 1.0) * (N - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), N - 2);
  const double f = t - i;
  Color c;
  for (int k = 0; k < 3; ++k) c[k] = to_byte(keys[i][k] + f * (keys[i + 1][k] - keys[i][k]));
  return c;
}

/// Overlay drawing on the supersampled colour buffer.
struct Canvas {
  int w, h;
  std::vector<std::uint8_t>& rgb;
  const std::vector<float>& depth;
  bool depth_test;

  void put(int x, int y, const Color& c) {
    std::uint8_t* px = &rgb[3 * (static_cast<std::size_t>(y) * w + x)];
    px[0] = c[0];
    px[1] = c[1];
    px[2] = c[2];
  }
  bool visible(int x, int y, double d) const {
    if (!depth_test) return true;
    return d <= depth[static_cast<std::size_t>(y) * w + x];
  }
  // Capsule of radius r around screen segment (ax, ay) - (bx, by).
  void capsule(double ax, double ay, double da, double bx, double by, double db, double r, const Color& c) {
    if (r <= 0) return;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min(ax, bx) - r)));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max(ax, bx) + r)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min(ay, by) - r)));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max(ay, by) + r)));
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    const double r2 = r * r;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5 - ax, py = y + 0.5 - ay;
        double t = len2 > 0 ? (px * dx + py * dy) / len2 : 0.0;
        t = std::clamp(t, 0.0, 1.0);
        const double qx = px - t * dx, qy = py - t * dy;
        if (qx * qx + qy * qy > r2) continue;
        if (!visible(x, y, da + t * (db - da))) continue;
        put(x, y, c);
      }
  }
};

}  // namespace

Color Image::at(int x, int y) const {
  assert(x >= 0 && y >= 0 && x < width && y < height);
  const std::uint8_t* p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
  return {p[0], p[1], p[2]};
}

Image render(const Mesh& mesh, const RenderParams& params) {
  check_params(mesh, params);
  const int ss = params.supersample;
  const int ws = params.width * ss, hs = params.height * ss;
  const Camera cam = make_camera(mesh, params, ws, hs);

  // Flat copies: screen positions, depth keys, faces.
  const std::size_t nv = mesh.n_vertices();
  std::vector<double> sx(nv), sy(nv), sd(nv);
  for (auto v : mesh.all_vertices()) cam.project(mesh.point(v), sx[v.idx()], sy[v.idx()], sd[v.idx()]);
  std::vector<std::array<int, 3>> faces;
  std::vector<int> face_index;  // original face index, only for per-face colours
  const bool face_colored = !params.face_colors.empty();
  faces.reserve(mesh.n_faces());
  if (face_colored) face_index.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_begin(f);
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k, ++it) t[k] = it->idx();
    faces.push_back(t);
    if (face_colored) face_index.push_back(f.idx());
  }
  const std::size_t nf = faces.size();

  // Lighting happens in world space: the camera-space light is turned into a world direction.
  const Vec3 lc = params.light.normalized();
  const Vec3 light = lc[0] * cam.u + lc[1] * cam.v + lc[2] * cam.w;
  const Vec3 eye = cam.center + cam.eye_distance * cam.w;
  const Vec3* pts = nv ? mesh.points() : nullptr;
  // Unit normal of face i turned towards the viewer (two-sided lighting); recomputed
  // per sample rather than stored (memory traffic dominates on big meshes).
  auto facing_normal = [&](const std::array<int, 3>& t) {
    const Vec3 &a = pts[t[0]], &b = pts[t[1]], &c = pts[t[2]];
    Vec3 n = OpenMesh::cross(b - a, c - a);
    const double len = n.norm();
    if (!(len > 0)) return cam.w;
    n /= len;
    const Vec3 to_viewer = cam.perspective ? eye - (a + b + c) / 3.0 : cam.w;
    return OpenMesh::dot(n, to_viewer) < 0 ? Vec3(-n) : n;
  };
  std::vector<Vec3> vnormal(params.smooth_shading ? nv : 0, Vec3(0, 0, 0));
  if (params.smooth_shading) {
    for (const auto& t : faces) {
      const Vec3 n = OpenMesh::cross(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]);
      for (int k = 0; k < 3; ++k) vnormal[t[k]] += n;
    }
    for (auto& n : vnormal) {
      const double len = n.norm();
      n = len > 0 ? n / len : Vec3(0, 0, 0);
    }
  }

  // Rasterisation into a z-buffer holding face id and barycentrics.
  const std::size_t npx = static_cast<std::size_t>(ws) * hs;
  std::vector<float> depth(npx, std::numeric_limits<float>::infinity());
  std::vector<int> fid(npx, -1);
  const bool need_bary = params.smooth_shading || (params.face_colors.empty() && !params.vertex_colors.empty());
  for (std::size_t i = 0; i < nf; ++i) {
    const auto& t = faces[i];
    const double x0 = sx[t[0]], y0 = sy[t[0]], x1 = sx[t[1]], y1 = sy[t[1]], x2 = sx[t[2]], y2 = sy[t[2]];
    const double area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (!(std::abs(area) > 1e-12)) continue;
    const int bx0 = std::max(0, static_cast<int>(std::floor(std::min({x0, x1, x2}))));
    const int bx1 = std::min(ws - 1, static_cast<int>(std::ceil(std::max({x0, x1, x2}))));
    const int by0 = std::max(0, static_cast<int>(std::floor(std::min({y0, y1, y2}))));
    const int by1 = std::min(hs - 1, static_cast<int>(std::ceil(std::max({y0, y1, y2}))));
    if (bx0 > bx1 || by0 > by1) continue;
    const double inv = 1.0 / area;
    const double d0 = sd[t[0]], d1 = sd[t[1]], d2 = sd[t[2]];
    // Barycentric of vertex 1 and 2 as affine functions of the sample position.
    const double b1x = (y2 - y0) * inv, b1y = -(x2 - x0) * inv;  // d b1 / dx, d b1 / dy
    const double b2x = -(y1 - y0) * inv, b2y = (x1 - x0) * inv;
    for (int y = by0; y <= by1; ++y) {
      const double py = y + 0.5 - y0;
      double px = bx0 + 0.5 - x0;
      double b1 = b1x * px + b1y * py, b2 = b2x * px + b2y * py;
      std::size_t idx = static_cast<std::size_t>(y) * ws + bx0;
      for (int x = bx0; x <= bx1; ++x, ++idx, b1 += b1x, b2 += b2x) {
        const double b0 = 1 - b1 - b2;
        if (b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9) continue;  // tolerance: no pinholes on shared edges
        const float d = static_cast<float>(b0 * d0 + b1 * d1 + b2 * d2);
        if (d < depth[idx]) {
          depth[idx] = d;
          fid[idx] = static_cast<int>(i);
        }
      }
    }
  }

  // Shading.
  std::vector<std::uint8_t> rgb(3 * npx);
  for (std::size_t idx = 0, x = 0, y = 0; idx < npx; ++idx, x = (x + 1 == static_cast<std::size_t>(ws) ? (++y, 0) : x + 1)) {
    std::uint8_t* px = &rgb[3 * idx];
    const int i = fid[idx];
    if (i < 0) {
      px[0] = params.background[0];
      px[1] = params.background[1];
      px[2] = params.background[2];
      continue;
    }
    const auto& t = faces[i];
    double b1 = 0, b2 = 0;
    if (need_bary) {  // recomputed here rather than stored per sample (memory traffic)
      const double x0 = sx[t[0]], y0 = sy[t[0]];
      const double e1x = sx[t[1]] - x0, e1y = sy[t[1]] - y0, e2x = sx[t[2]] - x0, e2y = sy[t[2]] - y0;
      const double inv = 1.0 / (e1x * e2y - e2x * e1y);
      const double px_ = x + 0.5 - x0, py_ = y + 0.5 - y0;
      b1 = std::clamp((px_ * e2y - py_ * e2x) * inv, 0.0, 1.0);
      b2 = std::clamp((e1x * py_ - e1y * px_) * inv, 0.0, 1.0 - b1);
    }
    const double b0 = 1 - b1 - b2;
    const Vec3 nf_ = facing_normal(t);
    Vec3 n = nf_;
    if (params.smooth_shading) {
      n = b0 * vnormal[t[0]] + b1 * vnormal[t[1]] + b2 * vnormal[t[2]];
      const double len = n.norm();
      n = len > 0 ? n / len : nf_;
      const double side = OpenMesh::dot(n, nf_);
      if (side < 0) n = -n;          // face seen from its back: turn the vertex normals with it
      if (std::abs(side) < 0.2) n = nf_;  // normals disagree (crease, inconsistent neighbours): flat
    }
    const double lambert = std::max(0.0, OpenMesh::dot(n, light));
    const double shade = params.ambient + params.diffuse * lambert;
    double c[3];
    if (!params.face_colors.empty()) {
      const Color& fc = params.face_colors[face_index[i]];
      for (int k = 0; k < 3; ++k) c[k] = fc[k];
    } else if (!params.vertex_colors.empty()) {
      const Color &c0 = params.vertex_colors[t[0]], &c1 = params.vertex_colors[t[1]], &c2 = params.vertex_colors[t[2]];
      for (int k = 0; k < 3; ++k) c[k] = b0 * c0[k] + b1 * c1[k] + b2 * c2[k];
    } else {
      for (int k = 0; k < 3; ++k) c[k] = params.base_color[k];
    }
    for (int k = 0; k < 3; ++k) px[k] = to_byte(c[k] * shade);
  }

  // Overlay: segment outlines, segment fills, then points (outline + fill).
  Canvas canvas{ws, hs, rgb, depth, params.overlay_depth_test};
  const double outline = params.outline_width * ss;
  auto proj = [&](const Vec3& p, double& x, double& y, double& d) {
    cam.project(p, x, y, d);
    // Small bias so that overlay lying on the surface is not hidden by it.
    d -= 1e-4 * std::abs(d) + 1e-7;
  };
  struct Screen { double ax, ay, ad, bx, by, bd; };
  std::vector<Screen> seg(params.segments.size());
  for (std::size_t i = 0; i < seg.size(); ++i) {
    proj(params.segments[i].a, seg[i].ax, seg[i].ay, seg[i].ad);
    proj(params.segments[i].b, seg[i].bx, seg[i].by, seg[i].bd);
  }
  if (outline > 0)
    for (std::size_t i = 0; i < seg.size(); ++i) {
      const double r = 0.5 * params.segments[i].width * ss + outline;
      canvas.capsule(seg[i].ax, seg[i].ay, seg[i].ad, seg[i].bx, seg[i].by, seg[i].bd, r, params.outline);
    }
  for (std::size_t i = 0; i < seg.size(); ++i) {
    const double r = 0.5 * params.segments[i].width * ss;
    canvas.capsule(seg[i].ax, seg[i].ay, seg[i].ad, seg[i].bx, seg[i].by, seg[i].bd, r, params.segments[i].color);
  }
  for (const auto& q : params.points) {
    double x, y, d;
    proj(q.position, x, y, d);
    const double r = q.radius * ss;
    if (outline > 0) canvas.capsule(x, y, d, x, y, d, r + outline, params.outline);
    canvas.capsule(x, y, d, x, y, d, r, q.color);
  }

  // Box-filter downsampling.
  Image img;
  img.width = params.width;
  img.height = params.height;
  img.rgb.resize(3 * static_cast<std::size_t>(img.width) * img.height);
  const int n2 = ss * ss;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      int acc[3] = {0, 0, 0};
      for (int j = 0; j < ss; ++j) {
        const std::uint8_t* row = &rgb[3 * (static_cast<std::size_t>(y * ss + j) * ws + x * ss)];
        for (int i = 0; i < ss; ++i)
          for (int k = 0; k < 3; ++k) acc[k] += row[3 * i + k];
      }
      std::uint8_t* out = &img.rgb[3 * (static_cast<std::size_t>(y) * img.width + x)];
      for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>((acc[k] + n2 / 2) / n2);
    }
  return img;
}

Color label_color(int label) {
  static const Color palette[20] = {
      {230, 25, 75},   {60, 180, 75},   {255, 225, 25},  {67, 99, 216},   {245, 130, 49},
      {145, 30, 180},  {66, 212, 244},  {240, 50, 230},  {191, 239, 69},  {255, 140, 180},
      {70, 153, 144},  {150, 130, 255}, {154, 99, 36},   {255, 255, 140}, {128, 0, 0},
      {120, 255, 200}, {100, 140, 0},   {255, 180, 120}, {0, 0, 117},     {169, 169, 169}};
  if (label < 0) return {150, 150, 150};
  if (label < 20) return palette[label];
  const double h = std::fmod(0.13 + 0.6180339887498949 * label, 1.0);
  const double s = 0.55 + 0.35 * ((label * 7) % 3) / 2.0;
  const double v = 0.75 + 0.2 * ((label * 5) % 2);
  return hsv(h, s, v);
}

Color scalar_color(double t) {
  static const Color viridis[9] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142}, {38, 130, 142},
                                   {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};
  return ramp(viridis, t);
}

Color diverging_color(double t) {
  static const Color coolwarm[5] = {{59, 76, 192}, {141, 176, 254}, {221, 221, 221}, {244, 154, 123}, {180, 4, 38}};
  return ramp(coolwarm, t);
}

std::vector<Color> colors_from_labels(const std::vector<int>& labels) {
  std::vector<Color> c(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) c[i] = label_color(labels[i]);
  return c;
}

std::vector<Color> colors_from_scalar(const std::vector<double>& values, double lo, double hi, bool diverging) {
  if (!(lo < hi)) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (double x : values)
      if (std::isfinite(x)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    if (!(lo < hi)) {  // constant or no finite value
      if (!std::isfinite(lo)) lo = 0;
      hi = lo + 1;
      lo = lo - 1;
    }
  }
  std::vector<Color> c(values.size());
  const double inv = 1.0 / (hi - lo);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double t = (values[i] - lo) * inv;
    c[i] = diverging ? diverging_color(t) : scalar_color(t);
  }
  return c;
}

}  // namespace reeb::render
