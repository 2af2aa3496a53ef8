#include "sim/rare/cluster.h"

#include <numeric>

namespace saa::sim::rare {
namespace {

// The root of i's set, halving the path on the way (union-find).
int Root(std::vector<int>* parent, int i) {
  std::vector<int>& p = *parent;
  while (p[i] != i) i = p[i] = p[p[i]];
  return i;
}

// Same choices, and a root-mean-square coordinate difference of at most link.
bool Linked(const Draw& a, const Draw& b, double link) {
  if (a.k != b.k) return false;
  double d2 = 0;
  for (size_t i = 0; i < a.u.size(); ++i) d2 += (a.u[i] - b.u[i]) * (a.u[i] - b.u[i]);
  return d2 <= link * link * static_cast<double>(a.u.size());
}

}  // namespace

std::vector<int> Modes(const std::vector<Draw>& failures, double link) {
  const int n = static_cast<int>(failures.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i) {  // all pairs: failures are at most a search's budget
    for (int j = i + 1; j < n; ++j) {
      if (Linked(failures[i], failures[j], link)) parent[Root(&parent, j)] = Root(&parent, i);
    }
  }
  std::vector<int> mode(n), label(n, -1);
  int modes = 0;
  for (int i = 0; i < n; ++i) {
    int& l = label[Root(&parent, i)];
    if (l < 0) l = modes++;
    mode[i] = l;
  }
  return mode;
}

}  // namespace saa::sim::rare
