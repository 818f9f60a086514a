#include "reeb/reebgraph/reeb_graph.h"

#include "reeb/mesh/errors.h"

namespace reeb::reebgraph {

const char* to_string(NodeType type) {
  switch (type) {
    case NodeType::minimum: return "minimum";
    case NodeType::maximum: return "maximum";
    case NodeType::split_saddle: return "split_saddle";
    case NodeType::merge_saddle: return "merge_saddle";
  }
  return "?";
}

const char* to_string(ChartType type) { return type == ChartType::disk ? "disk" : "annulus"; }

// The sweep lands in the next commit; the header is published first so that
// dependent modules can compile against it.
ReebGraph compute_reeb_graph(Mesh&, const std::vector<double>&, const ReebParams&) {
  throw ComputationError("reebgraph: compute_reeb_graph is not implemented yet (work in progress)");
}

ReebGraph compute_reeb_graph(Mesh&, const ReebParams&) {
  throw ComputationError("reebgraph: compute_reeb_graph is not implemented yet (work in progress)");
}

Contour extract_contour(const Mesh&, const std::vector<double>&, VertexHandle) {
  throw ComputationError("reebgraph: extract_contour is not implemented yet (work in progress)");
}

}  // namespace reeb::reebgraph
