// Vectors of elements that own storage (cell lists and the like), resized so that the
// elements keep their storage from frame to frame: elements a frame does not need wait
// in a spare vector for a later one, so a count that goes down and up again allocates
// nothing once both vectors have met it. An element may come back holding another's
// contents, so the callers reserve each element's lists to the most they have held
// (a high-water mark) before filling them.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace saa {

// v takes n elements: surplus ones are moved to spare, missing ones taken from it (their
// contents stale: the caller overwrites them), or made when it is empty.
template <typename T>
void ResizeReusing(std::vector<T>& v, std::size_t n, std::vector<T>& spare) {
  // Room for the whole pool in spare, so that it grows only with the pool, not with
  // the largest drop in count.
  spare.reserve(v.size() + spare.size());
  while (v.size() > n) {
    spare.push_back(std::move(v.back()));
    v.pop_back();
  }
  while (v.size() < n) {
    if (spare.empty()) {
      v.emplace_back();
    } else {
      v.push_back(std::move(spare.back()));
      spare.pop_back();
    }
  }
}

}  // namespace saa
