// Lookup by name in a list that lowering only ever appends to (signals, parameters, vectors,
// modules, constants), in constant time: the index catches up with the list on each lookup, so
// that a module of a hundred thousand signals, or a program of thousands of modules, lowers in
// linear time. The first item of a name wins, as a search in declaration order would find it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_map>

namespace dyson::compiler::ir {

class NameIndex {
 public:
  // The position in `items` of the first item whose `name_of(item)` is `name`, or -1.
  template <typename Items, typename NameOf>
  int find(const Items& items, std::string_view name, const NameOf& name_of) const {
    if (indexed_ > items.size()) {  // the list was replaced by a shorter one
      index_.clear();
      indexed_ = 0;
    }
    for (; indexed_ < items.size(); ++indexed_) {
      index_.emplace(std::string(name_of(items[indexed_])), static_cast<int>(indexed_));
    }
    const auto it = index_.find(std::string(name));
    if (it == index_.end()) return -1;
    if (name_of(items[static_cast<std::size_t>(it->second)]) == name) return it->second;
    // Renamed since it was indexed (nothing does that today): search in declaration order.
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (name_of(items[i]) == name) return static_cast<int>(i);
    }
    return -1;
  }

 private:
  mutable std::unordered_map<std::string, int> index_;
  mutable std::size_t indexed_ = 0;
};

}  // namespace dyson::compiler::ir
