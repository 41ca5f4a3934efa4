// `dyson graph`'s diagram of a system (or of one module, or of a file's modules) as its source
// writes it: a block per
// block of the DND text, instances as clusters with their parameters (or as one block each,
// beyond `depth` levels), machines as state diagrams, FOX units with their inputs, gate and
// error wired in, and the plant as one block with its actuators and sensors. Reads the syntax
// trees of a checked program; the lowered network's own picture is codegen/dot_emitter's.
#pragma once

#include "compiler/graph/diagram.hpp"
#include "compiler/ir/module.hpp"
#include "compiler/passes/lower.hpp"

#include <string>
#include <vector>

namespace dyson::compiler::graph {

struct SourceDiagramOptions {
  // Instance levels drawn with their contents; deeper instances are one block each. < 0: all.
  int depth = 0;
};

// The diagram of module `root` (a system or a module) of a program that passes/lower checked
// without errors; `files` are the syntax trees it was lowered from.
Diagram source_diagram(const std::vector<passes::ParsedFile>& files, const ir::Program& program,
                       const ir::Module& root, const SourceDiagramOptions& options);

// Several modules side by side, each in a cluster of its own with its ports and blocks, as
// source_diagram draws one (`dyson graph` of a file of modules, which has no system to draw).
Diagram modules_diagram(const std::vector<passes::ParsedFile>& files, const ir::Program& program,
                        const std::vector<const ir::Module*>& modules, std::string title,
                        const SourceDiagramOptions& options);

}  // namespace dyson::compiler::graph
