#include "reeb/mesh/components.h"

#include <numeric>

#include "reeb/mesh/attributes.h"

namespace reeb {

Components label_components(Mesh& mesh) {
  Components c;
  const int nv = static_cast<int>(mesh.n_vertices());
  c.vertex_label.assign(nv, -1);
  c.face_label.assign(mesh.n_faces(), -1);
  std::vector<int> stack;
  for (auto f : mesh.faces()) {
    if (c.face_label[f.idx()] >= 0) continue;
    const int label = c.count++;
    c.face_label[f.idx()] = label;
    stack.push_back(f.idx());
    while (!stack.empty()) {
      FaceHandle cur(stack.back());
      stack.pop_back();
      for (auto v : mesh.fv_range(cur)) {
        if (c.vertex_label[v.idx()] >= 0) continue;
        c.vertex_label[v.idx()] = label;
        for (auto g : mesh.vf_range(v))
          if (c.face_label[g.idx()] < 0) {
            c.face_label[g.idx()] = label;
            stack.push_back(g.idx());
          }
      }
    }
  }
  auto vl = publish(mesh, attr::vertex_component);
  for (auto v : mesh.vertices()) vl[v] = c.vertex_label[v.idx()];
  auto fl = publish(mesh, attr::face_component);
  for (auto f : mesh.faces()) fl[f] = c.face_label[f.idx()];
  return c;
}

}  // namespace reeb
