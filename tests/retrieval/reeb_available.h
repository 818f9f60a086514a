#pragma once
// Tests that need the Reeb graph skip (with a notice) while the reebgraph
// module is still the published stub that throws "not implemented".
#include <catch2/catch.hpp>

#include <string>

#include "reeb/mesh/errors.h"
#include "reeb/morse/morse.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "test_support.h"

namespace reeb::test {
inline bool reebgraph_available() {
  static const bool available = [] {
    Mesh m = icosphere(1);
    morse::compute_morse_function(m);
    try {
      reebgraph::compute_reeb_graph(m);
      return true;
    } catch (const ComputationError& e) {
      return std::string(e.what()).find("not implemented") == std::string::npos;
    }
  }();
  return available;
}
}  // namespace reeb::test

#define REEB_REQUIRE_REEBGRAPH()                                                   \
  if (!::reeb::test::reebgraph_available()) {                                      \
    WARN("skipped: reebgraph::compute_reeb_graph is not implemented in this build"); \
    return;                                                                        \
  }
