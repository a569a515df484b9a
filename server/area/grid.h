#pragma once
// A dense row-major 2-D array indexed (row, col), row 0 at the top, as the map images are.
#include <cstddef>
#include <vector>

namespace gnbench {

template <typename T>
struct Grid {
  int rows = 0;
  int cols = 0;
  std::vector<T> data;

  Grid() = default;
  Grid(int r, int c, T value = T{}) : rows(r), cols(c), data(static_cast<size_t>(r) * c, value) {}

  bool contains(int r, int c) const { return r >= 0 && c >= 0 && r < rows && c < cols; }
  T& at(int r, int c) { return data[static_cast<size_t>(r) * cols + c]; }
  const T& at(int r, int c) const { return data[static_cast<size_t>(r) * cols + c]; }
  bool same_shape(int r, int c) const { return rows == r && cols == c; }
};

}  // namespace gnbench
