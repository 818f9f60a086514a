#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "reeb/mesh/errors.h"
#include "reeb/shapes/shapes.h"

namespace reeb::shapes {

namespace {

void append_number(std::string& out, double x) {
  if (!std::isfinite(x)) {  // JSON has no inf/nan; never produced, but stay valid
    out += "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x == 0.0 ? 0.0 : x);  // no "-0"
  out += buf;
}

void append_string(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

void append_vec(std::string& out, const Vec3& p) {
  out += '[';
  for (int i = 0; i < 3; ++i) {
    if (i) out += ", ";
    append_number(out, p[i]);
  }
  out += ']';
}

}  // namespace

std::string truth_json(const GroundTruth& truth) {
  std::string out;
  out.reserve(64 + 8 * truth.face_part.size());
  out += "{\n  \"kind\": ";
  append_string(out, truth.kind);
  out += ",\n  \"genus\": " + std::to_string(truth.genus);
  out += ",\n  \"tips\": [";
  for (std::size_t i = 0; i < truth.tips.size(); ++i) {
    out += i ? ", " : "";
    append_vec(out, truth.tips[i]);
  }
  out += "],\n  \"tip_names\": [";
  for (std::size_t i = 0; i < truth.tip_names.size(); ++i) {
    out += i ? ", " : "";
    append_string(out, truth.tip_names[i]);
  }
  out += "],\n  \"joints\": [";
  for (std::size_t i = 0; i < truth.joints.size(); ++i) {
    const Joint& j = truth.joints[i];
    out += i ? ",\n    " : "\n    ";
    out += "{\"name\": ";
    append_string(out, j.name);
    out += ", \"parent\": " + std::to_string(j.parent) + ", \"position\": ";
    append_vec(out, j.position);
    out += '}';
  }
  out += truth.joints.empty() ? "]" : "\n  ]";
  out += ",\n  \"bones\": [";
  for (std::size_t i = 0; i < truth.bones.size(); ++i) {
    out += i ? ", " : "";
    out += "[" + std::to_string(truth.bones[i][0]) + ", " + std::to_string(truth.bones[i][1]) + "]";
  }
  out += "],\n  \"part_names\": [";
  for (std::size_t i = 0; i < truth.part_names.size(); ++i) {
    out += i ? ", " : "";
    append_string(out, truth.part_names[i]);
  }
  out += "],\n  \"part_joint\": [";
  for (std::size_t i = 0; i < truth.part_joint.size(); ++i) {
    out += i ? ", " : "";
    out += std::to_string(truth.part_joint[i]);
  }
  out += "],\n  \"face_part\": [";
  for (std::size_t i = 0; i < truth.face_part.size(); ++i) {
    out += i ? "," : "";
    out += std::to_string(truth.face_part[i]);
  }
  out += "]\n}\n";
  return out;
}

void write_truth_json(const GroundTruth& truth, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InvalidInputError(path + ": cannot open the truth file for writing");
  out << truth_json(truth);
  out.flush();
  if (!out) throw InvalidInputError(path + ": writing the truth file failed");
}

}  // namespace reeb::shapes
