#include "sim/algorithms/registry.h"

#include <algorithm>
#include <stdexcept>

namespace saa::sim {
namespace {

std::vector<AlgorithmEntry>& Table() {
  static std::vector<AlgorithmEntry> table;  // built by static initialisers, read after main starts
  return table;
}

}  // namespace

bool RegisterAlgorithm(AlgorithmEntry entry) {
  std::vector<AlgorithmEntry>& t = Table();
  if (FindAlgorithm(entry.name)) throw std::logic_error("SAA algorithm '" + entry.name + "' registered twice");
  t.push_back(std::move(entry));
  std::sort(t.begin(), t.end(), [](const AlgorithmEntry& a, const AlgorithmEntry& b) { return a.name < b.name; });
  return true;
}

const AlgorithmEntry* FindAlgorithm(const std::string& name) {
  for (const AlgorithmEntry& e : Table()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<std::string> AlgorithmNames() {
  std::vector<std::string> names;
  for (const AlgorithmEntry& e : Table()) names.push_back(e.name);
  return names;
}

const std::vector<AlgorithmEntry>& Algorithms() { return Table(); }

}  // namespace saa::sim
