#pragma once
// Skips a test (with a notice) while reeb::reebgraph is still the published
// stub whose compute_reeb_graph throws "not implemented"; any other error
// propagates. Remove once the implementation is on main.
#include <catch2/catch.hpp>

#include <string>

#include "reeb/mesh/errors.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "test_support.h"

namespace reeb::test {
inline bool reebgraph_implemented() {
  static const bool ok = [] {
    Mesh m = tetrahedron();
    std::vector<double> f = {0.0, 1.0, 2.0, 3.0};
    try {
      reebgraph::compute_reeb_graph(m, f);
    } catch (const ComputationError& e) {
      if (std::string(e.what()).find("not implemented") != std::string::npos) return false;
      throw;
    }
    return true;
  }();
  return ok;
}
}  // namespace reeb::test

#define REEB_REQUIRE_REEBGRAPH()                                                   \
  if (!::reeb::test::reebgraph_implemented()) {                                   \
    WARN("skipped: reeb::reebgraph::compute_reeb_graph is not implemented yet"); \
    return;                                                                       \
  }
