// A Diagram in Graphviz's DOT language: left to right, clusters nested as the diagram nests
// them, table blocks (instances, FOX units, the plant) as HTML-like labels with a port per input
// and output, and a legend of the kinds of block the picture uses. Every text from the source is
// escaped: names, expressions and paths are data, never DOT.
#pragma once

#include "compiler/graph/diagram.hpp"

#include <string>

namespace dyson::compiler::graph {

struct DotOptions {
  bool legend = true;
};

std::string write_dot(const Diagram& diagram, const DotOptions& options = {});

}  // namespace dyson::compiler::graph
