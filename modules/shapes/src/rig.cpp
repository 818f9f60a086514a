#include "rig.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reeb/mesh/errors.h"

namespace reeb::shapes::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt3 = 1.7320508075688772;
double deg(double d) { return d * kPi / 180.0; }

// ---- rig builder ------------------------------------------------------------

class Builder {
 public:
  explicit Builder(Rig& rig) : rig_(rig) {}

  int joint(const std::string& name, int parent, const Vec3& p, double bend = 0, const Vec3& hinge = Vec3(0, 0, 0),
            double bend_min = 0) {
    JointDef j;
    j.name = name;
    j.parent = parent;
    j.rest = p;
    j.bend = bend;
    j.bend_min = bend_min;
    j.hinge = hinge.norm() > 0 ? hinge.normalized() : hinge;
    rig_.joints.push_back(j);
    return static_cast<int>(rig_.joints.size()) - 1;
  }

  /// A limb between joints `from` and `to`, driven by `from`: a round cone
  /// r_from -> r_mid at fraction `mid` of the length, then r_mid -> r_to
  /// (a "spindle", narrower at the joints); r_mid < 0 gives one cone.
  int limb(const std::string& name, int from, int to, double r_from, double r_mid, double r_to, double mid = 0.5) {
    PartDef part;
    part.name = name;
    part.joint = from;
    part.touches = {from, to};
    part.limb = true;
    part.from = from;
    part.to = to;
    int id = static_cast<int>(rig_.parts.size());
    Vec3 a = rig_.joints[from].rest, b = rig_.joints[to].rest;
    rig_.joints[from].bone = (b - a).normalized();
    if (r_mid < 0) {
      part.prims.push_back(cone(a, r_from, b, r_to, id));
    } else {
      Vec3 m = a + (b - a) * mid;
      part.prims.push_back(cone(a, r_from, m, r_mid, id));
      part.prims.push_back(cone(m, r_mid, b, r_to, id));
    }
    rig_.parts.push_back(part);
    return id;
  }

  int blob(const std::string& name, int joint, std::vector<int> touches, std::vector<Prim> prims) {
    PartDef part;
    part.name = name;
    part.joint = joint;
    part.touches = std::move(touches);
    int id = static_cast<int>(rig_.parts.size());
    for (Prim& p : prims) {
      p.part = id;
      p.prepare();
      rig_.prims.push_back(p);
      part.prims.push_back(static_cast<int>(rig_.prims.size()) - 1);
    }
    rig_.parts.push_back(part);
    return id;
  }

  /// Tip at the `to` end of limb `part` (on its end cap, along the last cone).
  void limb_tip(const std::string& name, int part) {
    const Prim& last = rig_.prims[rig_.parts[part].prims.back()];
    Vec3 dir = (last.b - last.a).normalized();
    rig_.tips.push_back({name, part, last.b + dir * last.r2});
  }
  void tip(const std::string& name, int part, const Vec3& p) { rig_.tips.push_back({name, part, p}); }

 private:
  int cone(const Vec3& a, double ra, const Vec3& b, double rb, int part) {
    Prim p;
    p.type = PrimType::round_cone;
    p.a = a;
    p.b = b;
    p.r1 = ra;
    p.r2 = rb;
    p.part = part;
    if (std::abs(ra - rb) >= (b - a).norm()) throw ComputationError("shapes: degenerate round cone in rig");
    p.prepare();
    rig_.prims.push_back(p);
    return static_cast<int>(rig_.prims.size()) - 1;
  }
  Rig& rig_;
};

Prim sphere(const Vec3& c, double r) {
  Prim p;
  p.type = PrimType::sphere;
  p.a = c;
  p.r1 = r;
  return p;
}

Prim ellipsoid(const Vec3& c, const Vec3& radii, const Mat3& frame = Mat3()) {
  Prim p;
  p.type = PrimType::ellipsoid;
  p.a = c;
  p.radii = radii;
  p.frame = frame;
  return p;
}

Prim torus(const Vec3& c, double major, double minor) {
  Prim p;
  p.type = PrimType::torus;
  p.a = c;
  p.r1 = major;
  p.r2 = minor;
  return p;
}

// ---- kinds ------------------------------------------------------------------

void build_sphere(Rig& rig) {
  Builder b(rig);
  int c = b.joint("center", -1, Vec3(0, 0, 0));
  b.blob("body", c, {c}, {sphere(Vec3(0, 0, 0), 1.0)});
  rig.h_max = 1.0 / 1.3;
}

void build_ellipsoid(Rig& rig) {
  Builder b(rig);
  int c = b.joint("center", -1, Vec3(0, 0, 0));
  int part = b.blob("body", c, {c}, {ellipsoid(Vec3(0, 0, 0), Vec3(1.5, 1.0, 0.75))});
  // tips: the two ends of the longest axis (x)
  b.tip("x_plus", part, Vec3(1.5, 0, 0));
  b.tip("x_minus", part, Vec3(-1.5, 0, 0));
  rig.h_max = 0.75 / 1.3;
}

void build_torus(Rig& rig) {
  Builder b(rig);
  int c = b.joint("center", -1, Vec3(0, 0, 0));
  b.blob("ring", c, {c}, {torus(Vec3(0, 0, 0), 1.0, 0.4)});
  rig.genus = 1;
  rig.h_max = 0.4 / 1.3;
}

void build_genus(Rig& rig, int g) {
  Builder b(rig);
  rig.genus = g;
  rig.blend = 0.1;
  if (g == 0) {
    int c0 = b.joint("end_0", -1, Vec3(-1, 0, 0));
    int c1 = b.joint("end_1", c0, Vec3(1, 0, 0));
    b.limb("bar", c0, c1, 0.5, -1, 0.5);
    rig.h_max = 0.5 / 1.3;
    return;
  }
  const double major = 1.0, minor = 0.32, spacing = 2 * major - 0.4 * minor;
  int prev = -1;
  std::vector<int> centers;
  for (int i = 0; i < g; ++i)
    centers.push_back(prev = b.joint("torus_" + std::to_string(i), prev, Vec3(spacing * i, 0, 0)));
  for (int i = 0; i < g; ++i) {
    std::vector<int> touches = {centers[i]};
    if (i > 0) touches.push_back(centers[i - 1]);
    b.blob("torus_" + std::to_string(i), centers[i], touches, {torus(Vec3(spacing * i, 0, 0), major, minor)});
  }
  rig.h_max = minor / 1.3;
}

/// k unit directions spread evenly on the sphere: a Fibonacci start refined by
/// a few hundred steps of Coulomb repulsion (deterministic).
std::vector<Vec3> spread_directions(int k) {
  std::vector<Vec3> d(k);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < k; ++i) {
    double y = 1 - 2 * (i + 0.5) / k;
    double r = std::sqrt(std::max(0.0, 1 - y * y));
    d[i] = Vec3(r * std::cos(golden * i), y, r * std::sin(golden * i));
  }
  for (int it = 0; it < 400; ++it) {
    std::vector<Vec3> force(k, Vec3(0, 0, 0));
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        if (i == j) continue;
        Vec3 diff = d[i] - d[j];
        double l = std::max(1e-6, diff.norm());
        force[i] += diff / (l * l * l);
      }
    for (int i = 0; i < k; ++i) {
      Vec3 f = force[i] - d[i] * OpenMesh::dot(force[i], d[i]);
      d[i] = (d[i] + f * (0.05 / k)).normalized();
    }
  }
  return d;
}

void build_star(Rig& rig, int arms) {
  Builder b(rig);
  rig.blend = 0.1;
  rig.gap = 0.08;
  int c = b.joint("center", -1, Vec3(0, 0, 0));
  std::vector<Vec3> dirs = spread_directions(arms);
  std::vector<int> touches = {c};
  std::vector<int> roots;
  for (int i = 0; i < arms; ++i) {
    std::string n = "arm_" + std::to_string(i);
    int root = b.joint(n + "_root", c, Vec3(0, 0, 0), 1.0);
    int end = b.joint(n + "_end", root, dirs[i] * 1.8);
    touches.push_back(root);
    roots.push_back(root);
    (void)end;
  }
  b.blob("center", c, touches, {sphere(Vec3(0, 0, 0), 0.55)});
  for (int i = 0; i < arms; ++i) {
    std::string n = "arm_" + std::to_string(i);
    int part = b.limb(n, roots[i], roots[i] + 1, 0.26, -1, 0.13);
    b.limb_tip(n + "_tip", part);
  }
  rig.h_max = std::min(rig.gap / kSqrt3, 0.13 / 1.3);
}

void build_hand(Rig& rig) {
  Builder b(rig);
  rig.blend = 0.03;
  rig.gap = 0.04;
  int forearm = b.joint("forearm", -1, Vec3(0, -0.35, 0));
  int wrist = b.joint("wrist", forearm, Vec3(0, 0, 0));
  const Vec3 palm_normal(0, 0, 1);
  struct Finger {
    const char* name;
    double x, y, angle_deg;  // knuckle position, fan angle (positive toward +x)
    double len[3];
    double scale;
  };
  const Finger fingers[4] = {{"index", 0.3, 0.85, 7, {0.42, 0.25, 0.2}, 1.0},
                             {"middle", 0.1, 0.9, 1, {0.45, 0.28, 0.22}, 1.0},
                             {"ring", -0.1, 0.87, -5, {0.42, 0.26, 0.2}, 0.97},
                             {"pinky", -0.3, 0.8, -12, {0.33, 0.21, 0.18}, 0.88}};
  std::vector<int> palm_touches = {wrist};
  struct Chain {
    std::string name;
    int j[4];
    double scale;
  };
  std::vector<Chain> chains;
  for (const Finger& f : fingers) {
    Vec3 dir(std::sin(deg(f.angle_deg)), std::cos(deg(f.angle_deg)), 0);
    Vec3 hinge = OpenMesh::cross(dir, palm_normal);
    Chain ch{f.name, {}, f.scale};
    Vec3 p(f.x, f.y, 0);
    ch.j[0] = b.joint(std::string(f.name) + "_mcp", wrist, p, 1.0, hinge, -0.1);
    p += dir * f.len[0];
    ch.j[1] = b.joint(std::string(f.name) + "_pip", ch.j[0], p, 1.0, hinge);
    p += dir * f.len[1];
    ch.j[2] = b.joint(std::string(f.name) + "_dip", ch.j[1], p, 1.0, hinge);
    p += dir * f.len[2];
    ch.j[3] = b.joint(std::string(f.name) + "_end", ch.j[2], p);
    palm_touches.push_back(ch.j[0]);
    chains.push_back(ch);
  }
  {  // thumb: from the side of the palm, pointing up and out, slightly forward
    Vec3 dir = Vec3(std::cos(deg(42)), std::sin(deg(42)), 0.3).normalized();
    Vec3 hinge = OpenMesh::cross(dir, palm_normal).normalized();
    Chain ch{"thumb", {}, 1.12};
    Vec3 p(0.28, 0.36, 0.03);
    ch.j[0] = b.joint("thumb_cmc", wrist, p, 1.0, hinge, -0.1);
    p += dir * 0.36;
    ch.j[1] = b.joint("thumb_mcp", ch.j[0], p, 1.0, hinge);
    p += dir * 0.25;
    ch.j[2] = b.joint("thumb_ip", ch.j[1], p, 1.0, hinge);
    p += dir * 0.21;
    ch.j[3] = b.joint("thumb_end", ch.j[2], p);
    palm_touches.push_back(ch.j[0]);
    chains.push_back(ch);
  }
  int stump = b.blob("wrist", forearm, {forearm, wrist},
                     {ellipsoid(Vec3(0, -0.3, 0), Vec3(0.24, 0.42, 0.14)), ellipsoid(Vec3(0, 0.03, 0), Vec3(0.3, 0.17, 0.13))});
  b.tip("wrist_end", stump, Vec3(0, -0.72, 0));
  b.blob("palm", wrist, palm_touches, {ellipsoid(Vec3(0, 0.45, 0), Vec3(0.44, 0.5, 0.15))});
  for (const Chain& ch : chains) {
    double s = ch.scale;
    const char* seg[3] = {"_1", "_2", "_3"};
    double r[4] = {0.068 * s, 0.064 * s, 0.058 * s, 0.05 * s};
    double mid[3] = {0.078 * s, 0.072 * s, 0.064 * s};
    int part = -1;
    for (int i = 0; i < 3; ++i) part = b.limb(ch.name + seg[i], ch.j[i], ch.j[i + 1], r[i], mid[i], r[i + 1]);
    b.limb_tip(ch.name + "_tip", part);
  }
  rig.h_max = std::min(rig.gap / kSqrt3, 0.044 / 1.3);
}

// The humanoid's arms, neck and head, shared with the centaur (whose upper
// body is the humanoid's moved by `offset`).
struct Arm {
  int shoulder, elbow, wrist, hand_end;
};

// Joints of arm `s` (0 left, 1 right) under `chest`.
Arm humanoid_arm_joints(Builder& b, int chest, int s, const Vec3& offset) {
  const Vec3 z(0, 0, 1);
  const double sg = s == 0 ? 1.0 : -1.0;
  const std::string suf = s == 0 ? "_l" : "_r";
  const Vec3 arm_dir = Vec3(sg * std::sin(deg(48)), -std::cos(deg(48)), 0);
  const Vec3 elbow_hinge = OpenMesh::cross(arm_dir, z);  // flexes the forearm forward
  const Vec3 sh = Vec3(sg * 0.155, 1.45, 0) + offset;
  Arm a{};
  a.shoulder = b.joint("shoulder" + suf, chest, sh, 1.0);
  a.elbow = b.joint("elbow" + suf, a.shoulder, sh + arm_dir * 0.28, 1.0, elbow_hinge);
  a.wrist = b.joint("wrist" + suf, a.elbow, sh + arm_dir * 0.53, 0.5);
  a.hand_end = b.joint("hand_end" + suf, a.wrist, sh + arm_dir * 0.70);
  return a;
}

// Upper arm, forearm and hand of arm `s`, with the hand's tip.
void humanoid_arm_limbs(Builder& b, const Arm& a, int s) {
  const std::string suf = s == 0 ? "_l" : "_r";
  b.limb("upper_arm" + suf, a.shoulder, a.elbow, 0.05, 0.056, 0.04);
  b.limb("forearm" + suf, a.elbow, a.wrist, 0.04, 0.046, 0.032);
  int hand = b.limb("hand" + suf, a.wrist, a.hand_end, 0.032, 0.045, 0.028, 0.4);
  b.limb_tip("hand" + suf + "_tip", hand);
}

// Neck limb, head blob and the head's tip.
void humanoid_neck_and_head(Builder& b, int neck, int head, const Vec3& offset) {
  b.limb("neck", neck, head, 0.052, 0.048, 0.05);
  int head_part =
      b.blob("head", head, {head}, {ellipsoid(Vec3(0, 1.725, 0.012) + offset, Vec3(0.082, 0.108, 0.098))});
  b.tip("head_top", head_part, Vec3(0, 1.833, 0.012) + offset);
}

void build_humanoid(Rig& rig) {
  Builder b(rig);
  rig.blend = 0.02;
  rig.gap = 0.035;
  const Vec3 x(1, 0, 0), z(0, 0, 1);
  int pelvis = b.joint("pelvis", -1, Vec3(0, 0.98, 0));
  int chest = b.joint("chest", pelvis, Vec3(0, 1.3, 0));
  int neck = b.joint("neck", chest, Vec3(0, 1.5, 0), 0.4);
  int head = b.joint("head", neck, Vec3(0, 1.62, 0.005), 0.4, x, -0.5);
  std::vector<int> torso_touches = {pelvis, chest, neck};
  struct Side {
    Arm arm;
    int hip, knee, ankle, toe;
  };
  Side side[2];
  for (int s = 0; s < 2; ++s) {
    double sg = s == 0 ? 1.0 : -1.0;
    std::string suf = s == 0 ? "_l" : "_r";
    Side& sd = side[s];
    sd.arm = humanoid_arm_joints(b, chest, s, Vec3(0, 0, 0));
    sd.hip = b.joint("hip" + suf, pelvis, Vec3(sg * 0.095, 0.93, 0), 1.0);
    sd.knee = b.joint("knee" + suf, sd.hip, Vec3(sg * 0.13, 0.52, 0.0), 1.0, x);  // shin flexes backward
    sd.ankle = b.joint("ankle" + suf, sd.knee, Vec3(sg * 0.15, 0.1, -0.01), 0.5, x, -0.6);
    sd.toe = b.joint("toe" + suf, sd.ankle, Vec3(sg * 0.16, 0.04, 0.16));
    torso_touches.push_back(sd.arm.shoulder);
    torso_touches.push_back(sd.hip);
  }
  b.blob("torso", pelvis, torso_touches,
         {ellipsoid(Vec3(0, 1.33, 0), Vec3(0.185, 0.2, 0.115)), ellipsoid(Vec3(0, 1.14, 0), Vec3(0.155, 0.2, 0.105)),
          ellipsoid(Vec3(0, 0.97, 0), Vec3(0.165, 0.11, 0.11))});
  humanoid_neck_and_head(b, neck, head, Vec3(0, 0, 0));
  for (int s = 0; s < 2; ++s) {
    std::string suf = s == 0 ? "_l" : "_r";
    const Side& sd = side[s];
    humanoid_arm_limbs(b, sd.arm, s);
    b.limb("thigh" + suf, sd.hip, sd.knee, 0.075, 0.083, 0.056, 0.4);
    b.limb("shin" + suf, sd.knee, sd.ankle, 0.056, 0.06, 0.042, 0.4);
    int foot = b.limb("foot" + suf, sd.ankle, sd.toe, 0.042, 0.048, 0.034);
    b.limb_tip("foot" + suf + "_tip", foot);
  }
  rig.h_max = std::min(rig.gap / kSqrt3, 0.028 / 1.3);
}

// The quadruped's legs, shared with the centaur.
struct Leg {
  std::string name;
  int j[4];  // hip, knee, fetlock, hoof
};

// Joints of the four legs under `spine` (front pair first, left before right);
// each hip is appended to `body_touches`.
std::vector<Leg> quadruped_leg_joints(Builder& b, int spine, std::vector<int>& body_touches) {
  const Vec3 x(1, 0, 0);
  std::vector<Leg> legs;
  for (int front = 1; front >= 0; --front)
    for (int s = 0; s < 2; ++s) {
      double sg = s == 0 ? 1.0 : -1.0, zc = front ? 0.45 : -0.45;
      std::string n = std::string(front ? "front" : "hind") + (s == 0 ? "_l" : "_r");
      Leg leg{n, {}};
      // hinge axes: +x swings the leg backward; knees bend back in front and forward behind
      leg.j[0] = b.joint(n + "_hip", spine, Vec3(sg * 0.16, 0.88, zc), 0.6, x, -1.0);
      leg.j[1] = b.joint(n + "_knee", leg.j[0], Vec3(sg * 0.16, 0.5, zc + 0.02), 1.0, front ? x : -x);
      leg.j[2] = b.joint(n + "_fetlock", leg.j[1], Vec3(sg * 0.16, 0.15, zc + 0.02), 0.5, front ? -x : x, -0.4);
      leg.j[3] = b.joint(n + "_hoof", leg.j[2], Vec3(sg * 0.16, 0.02, zc + 0.05));
      body_touches.push_back(leg.j[0]);
      legs.push_back(leg);
    }
  return legs;
}

// The tail's two limbs and the legs' three limbs each, with their tips.
void quadruped_tail_and_leg_limbs(Builder& b, Rig& rig, int tail, int tail_mid, int tail_end,
                                  const std::vector<Leg>& legs) {
  b.limb("tail_1", tail, tail_mid, 0.055, 0.05, 0.042);
  int t2 = b.limb("tail_2", tail_mid, tail_end, 0.042, 0.045, 0.028);
  b.limb_tip("tail_tip", t2);
  for (const Leg& leg : legs) {
    b.limb(leg.name + "_upper", leg.j[0], leg.j[1], 0.085, 0.088, 0.06, 0.4);
    b.limb(leg.name + "_lower", leg.j[1], leg.j[2], 0.06, 0.064, 0.045, 0.5);
    int hoof = b.limb(leg.name + "_hoof", leg.j[2], leg.j[3], 0.045, -1, 0.07);
    rig.tips.push_back({leg.name + "_hoof_tip", hoof, rig.joints[leg.j[3]].rest + Vec3(0, -0.07, 0)});
  }
}

void build_quadruped(Rig& rig) {
  Builder b(rig);
  rig.blend = 0.03;
  rig.gap = 0.04;
  const Vec3 x(1, 0, 0);
  int spine = b.joint("spine", -1, Vec3(0, 1.0, 0));
  int neck = b.joint("neck", spine, Vec3(0, 1.12, 0.52), 0.4);
  int head = b.joint("head", neck, Vec3(0, 1.55, 0.88), 0.5, x, -0.6);
  int head_end = b.joint("nose", head, Vec3(0, 1.3, 1.3));
  int tail = b.joint("tail", spine, Vec3(0, 1.1, -0.66), 1.0);
  int tail_mid = b.joint("tail_mid", tail, Vec3(0, 0.98, -0.95), 1.0);
  int tail_end = b.joint("tail_end", tail_mid, Vec3(0, 0.7, -1.08));
  std::vector<int> body_touches = {spine, neck, tail};
  std::vector<Leg> legs = quadruped_leg_joints(b, spine, body_touches);
  b.blob("body", spine, body_touches,
         {ellipsoid(Vec3(0, 1.0, 0.0), Vec3(0.25, 0.27, 0.7)), ellipsoid(Vec3(0, 1.03, 0.38), Vec3(0.24, 0.28, 0.32))});
  b.limb("neck", neck, head, 0.16, 0.13, 0.09, 0.45);
  // head: an ellipsoid along the head -> nose direction
  Vec3 hd = (rig.joints[head_end].rest - rig.joints[head].rest).normalized();
  Mat3 frame;
  frame.col[2] = hd;
  frame.col[0] = Vec3(1, 0, 0);
  frame.col[1] = OpenMesh::cross(frame.col[2], frame.col[0]);
  double hl = (rig.joints[head_end].rest - rig.joints[head].rest).norm();
  int head_part = b.blob("head", head, {head, head_end},
                         {ellipsoid(rig.joints[head].rest + hd * (0.5 * hl), Vec3(0.1, 0.12, 0.5 * hl + 0.02), frame)});
  b.tip("nose_tip", head_part, rig.joints[head].rest + hd * (hl + 0.02));
  quadruped_tail_and_leg_limbs(b, rig, tail, tail_mid, tail_end, legs);
  rig.h_max = std::min(rig.gap / kSqrt3, 0.028 / 1.3);
}

// A centaur (thesis Fig. 7.16): the quadruped's body, tail and legs with a
// humanoid's upper body (waist, chest, neck, head, arms) in place of the
// quadruped's neck and head. The humanoid parts keep their sizes and are
// translated so that the waist sits in the front of the horse body; the two
// are joined by the same smooth union as every other part.
void build_centaur(Rig& rig) {
  Builder b(rig);
  rig.blend = 0.025;
  rig.gap = 0.04;
  const Vec3 x(1, 0, 0), z(0, 0, 1);
  // quadruped part (as build_quadruped, without neck and head)
  int spine = b.joint("spine", -1, Vec3(0, 1.0, 0));
  int tail = b.joint("tail", spine, Vec3(0, 1.1, -0.66), 1.0);
  int tail_mid = b.joint("tail_mid", tail, Vec3(0, 0.98, -0.95), 1.0);
  int tail_end = b.joint("tail_end", tail_mid, Vec3(0, 0.7, -1.08));
  // humanoid part: the humanoid's pelvis (0, 0.98, 0) moves to the waist
  const Vec3 d(0, 0.24, 0.55);
  int waist = b.joint("waist", spine, Vec3(0, 0.98, 0) + d);  // rigid: a tilted chest could touch the body
  int chest = b.joint("chest", waist, Vec3(0, 1.3, 0) + d);
  int neck = b.joint("neck", chest, Vec3(0, 1.5, 0) + d, 0.4);
  int head = b.joint("head", neck, Vec3(0, 1.62, 0.005) + d, 0.4, x, -0.5);
  std::vector<int> body_touches = {spine, tail, waist};
  std::vector<int> torso_touches = {waist, chest, neck};
  std::vector<Leg> legs = quadruped_leg_joints(b, spine, body_touches);
  Arm arm[2];
  for (int s = 0; s < 2; ++s) {
    arm[s] = humanoid_arm_joints(b, chest, s, d);
    torso_touches.push_back(arm[s].shoulder);
  }
  b.blob("body", spine, body_touches,
         {ellipsoid(Vec3(0, 1.0, 0.0), Vec3(0.25, 0.27, 0.7)), ellipsoid(Vec3(0, 1.03, 0.38), Vec3(0.24, 0.28, 0.32))});
  b.blob("torso", waist, torso_touches,
         {ellipsoid(Vec3(0, 1.33, 0) + d, Vec3(0.185, 0.2, 0.115)),
          ellipsoid(Vec3(0, 1.14, 0) + d, Vec3(0.155, 0.2, 0.105))});
  humanoid_neck_and_head(b, neck, head, d);
  for (int s = 0; s < 2; ++s) humanoid_arm_limbs(b, arm[s], s);
  quadruped_tail_and_leg_limbs(b, rig, tail, tail_mid, tail_end, legs);
  rig.h_max = std::min(rig.gap / kSqrt3, 0.028 / 1.3);
}

// ---- clearance samples --------------------------------------------------------

struct Ring {
  Vec3 center;
  std::vector<Vec3> points;
};

std::vector<Ring> part_rings(const Rig& rig, const std::vector<Prim>& prims, int part) {
  std::vector<Ring> rings;
  const auto& ids = rig.parts[part].prims;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const Prim& p = prims[ids[k]];
    if (p.type == PrimType::round_cone) {
      Vec3 axis = p.b - p.a;
      Vec3 n = axis.normalized(), e1(0, 0, 0), e2(0, 0, 0);
      orthonormal_basis(n, e1, e2);
      const int nt = 8, na = 12;
      for (int i = 0; i <= nt; ++i) {
        double t = static_cast<double>(i) / nt;
        Ring ring;
        ring.center = p.a + axis * t;
        double r = p.r1 + (p.r2 - p.r1) * t;
        for (int a = 0; a < na; ++a) {
          double phi = 2 * kPi * a / na;
          ring.points.push_back(ring.center + (e1 * std::cos(phi) + e2 * std::sin(phi)) * r);
        }
        // end caps only at the ends of the limb, not between its cones
        if (i == nt && k + 1 == ids.size()) ring.points.push_back(p.b + n * p.r2);
        if (i == 0 && k == 0) ring.points.push_back(p.a - n * p.r1);
        rings.push_back(std::move(ring));
      }
    } else {
      const int n = 96;
      const double golden = kPi * (3.0 - std::sqrt(5.0));
      for (int i = 0; i < n; ++i) {
        double y = 1 - 2 * (i + 0.5) / n;
        double r = std::sqrt(std::max(0.0, 1 - y * y));
        Vec3 u(r * std::cos(golden * i), y, r * std::sin(golden * i));
        Vec3 q(0, 0, 0);
        if (p.type == PrimType::sphere) {
          q = p.a + u * p.r1;
        } else if (p.type == PrimType::ellipsoid) {
          q = p.a + p.frame * Vec3(u[0] * p.radii[0], u[1] * p.radii[1], u[2] * p.radii[2]);
        } else {
          double th = 2 * kPi * i / n, ph = golden * i;
          Vec3 c(std::cos(th) * (p.r1 + p.r2 * std::cos(ph)), std::sin(th) * (p.r1 + p.r2 * std::cos(ph)),
                 p.r2 * std::sin(ph));
          q = p.a + p.frame * c;
        }
        rings.push_back({q, {q}});
      }
    }
  }
  return rings;
}

double part_distance(const Rig& rig, const std::vector<Prim>& prims, int part, const Vec3& x) {
  double d = std::numeric_limits<double>::infinity();
  for (int pi : rig.parts[part].prims) d = std::min(d, prims[pi].eval(x));
  return d;
}

int shared_joint(const PartDef& a, const PartDef& b) {
  for (int j : a.touches)
    if (std::find(b.touches.begin(), b.touches.end(), j) != b.touches.end()) return j;
  return -1;
}

}  // namespace

int Rig::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

Rig build_rig(const ShapeParams& params) {
  Rig rig;
  rig.kind = kind_name(params.kind);
  switch (params.kind) {
    case Kind::sphere: build_sphere(rig); break;
    case Kind::ellipsoid: build_ellipsoid(rig); break;
    case Kind::torus: build_torus(rig); break;
    case Kind::genus: build_genus(rig, params.genus); break;
    case Kind::star: build_star(rig, params.arms); break;
    case Kind::hand: build_hand(rig); break;
    case Kind::humanoid: build_humanoid(rig); break;
    case Kind::quadruped: build_quadruped(rig); break;
    case Kind::centaur: build_centaur(rig); break;
  }
  Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (const Prim& p : rig.prims) {
    Vec3 a(0, 0, 0), b(0, 0, 0);
    p.bounds(a, b);
    lo.minimize(a);
    hi.maximize(b);
  }
  Vec3 ext = hi - lo;
  rig.extent = std::max({ext[0], ext[1], ext[2]});
  return rig;
}

std::vector<Rigid> joint_transforms(const Rig& rig, const Pose& pose, double t) {
  std::vector<Rigid> xf(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    Mat3 r;
    if (!pose.random.empty()) r = rotation(pose.random[j] * t);
    if (!pose.explicit_.empty()) r = rotation(pose.explicit_[j] * t) * r;
    Rigid local = rotation_about(r, rig.joints[j].rest);
    int parent = rig.joints[j].parent;
    xf[j] = parent >= 0 ? xf[parent] * local : local;
  }
  return xf;
}

std::vector<Prim> posed_prims(const Rig& rig, const std::vector<Rigid>& xf) {
  std::vector<Prim> out(rig.prims.size());
  for (std::size_t i = 0; i < rig.prims.size(); ++i)
    out[i] = rig.prims[i].transformed(xf[rig.parts[rig.prims[i].part].joint]);
  return out;
}

std::vector<Vec3> posed_joints(const Rig& rig, const std::vector<Rigid>& xf) {
  std::vector<Vec3> out(rig.joints.size());
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    int parent = rig.joints[j].parent;
    out[j] = parent >= 0 ? xf[parent].apply(rig.joints[j].rest) : xf[j].apply(rig.joints[j].rest);
  }
  return out;
}

bool clearances_ok(const Rig& rig, const std::vector<Prim>& prims, const std::vector<Vec3>& joints,
                   std::string* why) {
  const int np = static_cast<int>(rig.parts.size());
  const double margin = rig.gap + 0.5 * rig.blend;
  std::vector<std::vector<Ring>> rings(np);
  for (int p = 0; p < np; ++p) rings[p] = part_rings(rig, prims, p);
  auto fail = [&](int a, int b, const char* rule) {
    if (why) *why = rig.parts[a].name + " / " + rig.parts[b].name + " (" + rule + ")";
    return false;
  };
  for (int a = 0; a < np; ++a)
    for (int b = 0; b < np; ++b) {
      if (a == b) continue;
      const PartDef& pa = rig.parts[a];
      const PartDef& pb = rig.parts[b];
      int shared = shared_joint(pa, pb);
      if (shared >= 0) {
        // adjacent: walking along limb b away from the shared joint, once b has
        // left a it must never come back within the margin
        if (!pb.limb) continue;
        std::vector<std::pair<double, int>> order;
        for (std::size_t r = 0; r < rings[b].size(); ++r)
          order.push_back({(rings[b][r].center - joints[shared]).norm(), static_cast<int>(r)});
        std::sort(order.begin(), order.end());
        bool left = false;
        for (const auto& [dist, r] : order) {
          (void)dist;
          bool clear = true;
          for (const Vec3& x : rings[b][r].points)
            if (part_distance(rig, prims, a, x) <= margin) {
              clear = false;
              break;
            }
          if (clear) left = true;
          else if (left) return fail(a, b, "limb comes back to its neighbour");
        }
        continue;
      }
      // not adjacent: every sample of b outside their common neighbours keeps the margin
      std::vector<int> common;
      for (int c = 0; c < np; ++c)
        if (c != a && c != b && shared_joint(rig.parts[c], pa) >= 0 && shared_joint(rig.parts[c], pb) >= 0)
          common.push_back(c);
      for (const Ring& ring : rings[b])
        for (const Vec3& x : ring.points) {
          bool hidden = false;
          for (int c : common)
            if (part_distance(rig, prims, c, x) < 0) hidden = true;
          if (hidden) continue;
          if (part_distance(rig, prims, a, x) <= margin) return fail(a, b, "parts too close");
        }
    }
  return true;
}

Pose choose_pose(const Rig& rig, const ShapeParams& params, bool force_random, std::uint64_t random_seed) {
  const std::size_t nj = rig.joints.size();
  Pose pose;
  if (!params.pose.empty()) {
    pose.explicit_.assign(nj, Vec3(0, 0, 0));
    for (const auto& [name, rot] : params.pose) {
      int j = rig.joint_index(name);
      if (j < 0) {
        std::string names;
        for (const JointDef& jd : rig.joints) names += (names.empty() ? "" : ", ") + jd.name;
        throw InvalidInputError("shapes: " + rig.kind + " has no joint '" + name + "' (joints: " + names + ")");
      }
      if (!std::isfinite(rot[0]) || !std::isfinite(rot[1]) || !std::isfinite(rot[2]))
        throw InvalidInputError("shapes: non-finite rotation for joint '" + name + "'");
      pose.explicit_[j] = rot * (kPi / 180.0);
    }
  }
  bool any_posable = false;
  for (const JointDef& j : rig.joints) any_posable = any_posable || j.bend > 0;
  if ((params.random_pose || force_random) && any_posable) {
    Rng rng(random_seed * 0x2545F4914F6CDD1DULL + 0x1234567ULL);
    double scale = 1.0;
    bool found = false;
    for (int attempt = 0; attempt < 400 && !found; ++attempt) {
      if (attempt > 0 && attempt % 50 == 0) scale *= 0.75;  // crowded rigs: smaller bends
      const double max_bend = deg(params.max_bend_deg) * scale;
      Pose candidate = pose;
      candidate.random.assign(nj, Vec3(0, 0, 0));
      for (std::size_t j = 0; j < nj; ++j) {
        const JointDef& jd = rig.joints[j];
        double u = rng.uniform(), v = rng.uniform();
        if (jd.bend <= 0) continue;
        double top = jd.bend * max_bend;
        if (jd.hinge.norm() > 0) {
          candidate.random[j] = jd.hinge * (jd.bend_min * top + (1 - jd.bend_min) * top * u);
        } else {
          Vec3 e1(0, 0, 0), e2(0, 0, 0);
          orthonormal_basis(jd.bone, e1, e2);
          double phi = 2 * kPi * v;
          candidate.random[j] = (e1 * std::cos(phi) + e2 * std::sin(phi)) * (top * u);
        }
      }
      auto xf = joint_transforms(rig, candidate, 1.0);
      if (clearances_ok(rig, posed_prims(rig, xf), posed_joints(rig, xf))) {
        pose = candidate;
        found = true;
      }
    }
    if (!found)
      throw ComputationError("shapes: no collision-free random pose found for " + rig.kind + " (seed " +
                             std::to_string(random_seed) + ")");
  }
  if (!pose.explicit_.empty()) {
    auto xf = joint_transforms(rig, pose, 1.0);
    std::string why;
    if (!clearances_ok(rig, posed_prims(rig, xf), posed_joints(rig, xf), &why))
      throw InvalidInputError("shapes: the requested pose makes parts touch, which would change the topology: " + why);
  }
  return pose;
}

}  // namespace reeb::shapes::detail
