#include "compiler/passes/schedule.hpp"

#include <algorithm>

namespace dyson::compiler::passes {

namespace {

std::vector<std::vector<int>> dependencies(const ir::Network& network) {
  std::vector<std::vector<int>> deps(network.signals.size());
  for (std::size_t i = 0; i < network.signals.size(); ++i) {
    const auto& definition = network.signals[i].definition;
    if (!definition) continue;
    ir::for_each_ref(*definition, [&](const ir::Ref& r) {
      if (r.kind == ir::RefKind::signal) deps[i].push_back(r.index);
    });
    std::sort(deps[i].begin(), deps[i].end());
    deps[i].erase(std::unique(deps[i].begin(), deps[i].end()), deps[i].end());
  }
  return deps;
}

void report_loop(const ir::Network& network, const std::vector<int>& cycle,
                 Diagnostics& diagnostics) {
  // `cycle` lists signals so that each reads the next; print it in data-flow order instead.
  std::vector<int> flow(cycle.rbegin(), cycle.rend());
  std::string path;
  for (int s : flow) path += "'" + network.signals[static_cast<std::size_t>(s)].name + "' -> ";
  path += "'" + network.signals[static_cast<std::size_t>(flow.front())].name + "'";
  const auto& first = network.signals[static_cast<std::size_t>(flow.front())];
  diagnostics.error(first.location,
                    "instantaneous loop: " + path + "; break it with a state, e.g. integrate()");
  for (std::size_t k = 0; k < flow.size(); ++k) {
    const auto& s = network.signals[static_cast<std::size_t>(flow[k])];
    const auto& next = network.signals[static_cast<std::size_t>(flow[(k + 1) % flow.size()])];
    diagnostics.note(next.location,
                     "'" + next.name + "' (in " + next.module + ") reads '" + s.name + "' here");
  }
}

}  // namespace

bool schedule(ir::Network& network, Diagnostics& diagnostics) {
  const auto deps = dependencies(network);
  const std::size_t n = network.signals.size();
  enum class Mark : unsigned char { unvisited, active, done };
  std::vector<Mark> mark(n, Mark::unvisited);
  std::vector<int> order;
  order.reserve(n);
  bool ok = true;
  // Iterative depth-first search in declaration order, so the order is stable and deep
  // networks cannot overflow the stack.
  struct Visit {
    int signal;
    std::size_t next_dep;
  };
  std::vector<Visit> stack;
  for (std::size_t root = 0; root < n; ++root) {
    if (mark[root] != Mark::unvisited) continue;
    stack.push_back({static_cast<int>(root), 0});
    mark[root] = Mark::active;
    while (!stack.empty()) {
      Visit& top = stack.back();
      const auto& d = deps[static_cast<std::size_t>(top.signal)];
      if (top.next_dep == d.size()) {
        mark[static_cast<std::size_t>(top.signal)] = Mark::done;
        order.push_back(top.signal);
        stack.pop_back();
        continue;
      }
      const int dep = d[top.next_dep++];
      if (mark[static_cast<std::size_t>(dep)] == Mark::done) continue;
      if (mark[static_cast<std::size_t>(dep)] == Mark::active) {
        std::vector<int> cycle;
        auto it = std::find_if(stack.begin(), stack.end(),
                               [dep](const Visit& v) { return v.signal == dep; });
        for (; it != stack.end(); ++it) cycle.push_back(it->signal);
        report_loop(network, cycle, diagnostics);
        ok = false;
        continue;  // a loop is reported once; the search goes on for others
      }
      mark[static_cast<std::size_t>(dep)] = Mark::active;
      stack.push_back({dep, 0});
    }
  }
  network.evaluation_order = std::move(order);
  return ok;
}

}  // namespace dyson::compiler::passes
