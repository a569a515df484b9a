#include "server/area/mat_writer.h"

#include <matio.h>

#include <algorithm>
#include <stdexcept>

namespace gnbench {

namespace {

// Room i of the rooms struct array: its name, id, cells ("points", MATLAB's 1-based (row, col))
// and bounding box.
void SetRoom(matvar_t* rv, size_t i, const MatRoom& room, const Grid<int>& semantic) {
  const int kRows = semantic.rows, kCols = semantic.cols;
  size_t one[2] = {1, 1};
  const int id = room.id;
  std::vector<double> rows_1, cols_1;  // MATLAB 1-based (row, col) of every cell of the room
  int rmin = kRows, rmax = -1, cmin = kCols, cmax = -1;
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      if (semantic.at(r, c) != id) continue;
      rows_1.push_back(r + 1);
      cols_1.push_back(c + 1);
      rmin = std::min(rmin, r);
      rmax = std::max(rmax, r);
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
    }
  }
  std::vector<double> pts(rows_1);
  pts.insert(pts.end(), cols_1.begin(), cols_1.end());
  size_t pdims[2] = {rows_1.size(), 2};
  size_t ndims[2] = {1, room.name.size()};
  size_t two[2] = {1, 2};
  double ul[2] = {static_cast<double>(rmin + 1), static_cast<double>(cmin + 1)};
  double lr[2] = {static_cast<double>(rmax + 1), static_cast<double>(cmax + 1)};
  const char* bb_fields[] = {"upper_left_px", "lower_right_px"};
  matvar_t* bb = Mat_VarCreateStruct(nullptr, 2, one, bb_fields, 2);
  Mat_VarSetStructFieldByName(bb, "upper_left_px", 0,
                              Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, two, ul, 0));
  Mat_VarSetStructFieldByName(bb, "lower_right_px", 0,
                              Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, two, lr, 0));
  Mat_VarSetStructFieldByName(rv, "name", i,
                              Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, ndims,
                                            const_cast<char*>(room.name.data()), 0));
  double idv = id;
  Mat_VarSetStructFieldByName(rv, "id", i,
                              Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &idv, 0));
  Mat_VarSetStructFieldByName(
      rv, "points", i, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, pdims, pts.data(), 0));
  Mat_VarSetStructFieldByName(rv, "bounding_box", i, bb);
}

}  // namespace

void WriteAreaMat(const std::string& path, const Grid<uint8_t>& occupancy,
                  const Grid<uint8_t>& clutter, const Grid<int>& semantic,
                  const std::vector<MatRoom>& rooms, double resolution, const char* header) {
  const int kRows = occupancy.rows, kCols = occupancy.cols;

  mat_t* mat = Mat_CreateVer(path.c_str(), header, MAT_FT_MAT5);
  if (!mat) throw std::runtime_error(path + ": cannot create");
  size_t dims[2] = {static_cast<size_t>(kRows), static_cast<size_t>(kCols)};
  auto column_major = [&](const auto& grid, auto type_tag) {
    using T = decltype(type_tag);
    std::vector<T> out(static_cast<size_t>(kRows) * kCols);
    for (int c = 0; c < kCols; ++c) {
      for (int r = 0; r < kRows; ++r)
        out[static_cast<size_t>(c) * kRows + r] = static_cast<T>(grid.at(r, c));
    }
    return out;
  };
  auto occ = column_major(occupancy, uint8_t{});
  auto clu = column_major(clutter, uint8_t{});
  auto sem = column_major(semantic, double{});
  const char* fields[] = {"occupancy_grid", "clutter_grid", "semantic_map", "rooms", "resolution"};
  size_t one[2] = {1, 1};
  matvar_t* area = Mat_VarCreateStruct("area_data", 2, one, fields, 5);
  Mat_VarSetStructFieldByName(
      area, "occupancy_grid", 0,
      Mat_VarCreate(nullptr, MAT_C_UINT8, MAT_T_UINT8, 2, dims, occ.data(), 0));
  Mat_VarSetStructFieldByName(
      area, "clutter_grid", 0,
      Mat_VarCreate(nullptr, MAT_C_UINT8, MAT_T_UINT8, 2, dims, clu.data(), 0));
  Mat_VarSetStructFieldByName(
      area, "semantic_map", 0,
      Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, sem.data(), 0));
  double res = resolution;
  Mat_VarSetStructFieldByName(area, "resolution", 0,
                              Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &res, 0));
  const char* room_fields[] = {"name", "id", "points", "bounding_box"};
  size_t rdims[2] = {1, rooms.size()};
  matvar_t* rv = Mat_VarCreateStruct(nullptr, 2, rdims, room_fields, 4);
  for (size_t i = 0; i < rooms.size(); ++i) SetRoom(rv, i, rooms[i], semantic);
  Mat_VarSetStructFieldByName(area, "rooms", 0, rv);
  // Uncompressed: matio 1.5.23 writes nested struct arrays under zlib so that fields after
  // them (here `resolution`) cannot be read back.
  if (Mat_VarWrite(mat, area, MAT_COMPRESSION_NONE) != 0)
    throw std::runtime_error(path + ": write failed");
  Mat_VarFree(area);
  Mat_Close(mat);
}

}  // namespace gnbench
