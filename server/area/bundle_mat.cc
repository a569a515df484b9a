// The bundle's .mat: the walls, clutter and semantic layers and the rooms, each checked.
#include <matio.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include "server/area/bundle_readers.h"
#include "server/area/errors.h"

namespace gnbench::bundle {
namespace fs = std::filesystem;
namespace {

struct MatCloser {
  void operator()(mat_t* m) const {
    if (m) Mat_Close(m);
  }
};
struct VarFree {
  void operator()(matvar_t* v) const {
    if (v) Mat_VarFree(v);
  }
};

bool IsNumeric(const matvar_t* v) {
  switch (v->class_type) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return v->data != nullptr && !v->isComplex;
    default:
      return false;
  }
}

size_t NumElements(const matvar_t* v) {
  size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return n;
}

double MatAt(const matvar_t* v, size_t i) {
  switch (v->class_type) {
    case MAT_C_DOUBLE:
      return static_cast<const double*>(v->data)[i];
    case MAT_C_SINGLE:
      return static_cast<const float*>(v->data)[i];
    case MAT_C_INT8:
      return static_cast<const int8_t*>(v->data)[i];
    case MAT_C_UINT8:
      return static_cast<const uint8_t*>(v->data)[i];
    case MAT_C_INT16:
      return static_cast<const int16_t*>(v->data)[i];
    case MAT_C_UINT16:
      return static_cast<const uint16_t*>(v->data)[i];
    case MAT_C_INT32:
      return static_cast<const int32_t*>(v->data)[i];
    case MAT_C_UINT32:
      return static_cast<const uint32_t*>(v->data)[i];
    case MAT_C_INT64:
      return static_cast<double>(static_cast<const int64_t*>(v->data)[i]);
    case MAT_C_UINT64:
      return static_cast<double>(static_cast<const uint64_t*>(v->data)[i]);
    default:
      return 0.0;
  }
}

matvar_t* Field(matvar_t* s, const char* name, size_t index, const std::string& file,
                const std::string& where) {
  matvar_t* f = Mat_VarGetStructFieldByName(s, name, index);
  if (!f) throw BundleError(file, where + "." + name, "missing field");
  return f;
}

// Reads an H x W numeric layer (MATLAB stores columns first).
template <typename T, typename Fn>
Grid<T> ReadLayer(matvar_t* area_data, const char* name, int rows, int cols,
                  const std::string& file, Fn convert) {
  matvar_t* v = Field(area_data, name, 0, file, "area_data");
  if (!IsNumeric(v) || v->rank != 2) {
    throw BundleError(file, std::string("area_data.") + name, "must be a real numeric matrix");
  }
  if (static_cast<int>(v->dims[0]) != rows || static_cast<int>(v->dims[1]) != cols) {
    std::ostringstream msg;
    msg << "size " << v->dims[0] << " x " << v->dims[1] << " differs from the png's " << rows
        << " x " << cols;
    throw BundleError(file, std::string("area_data.") + name, msg.str());
  }
  Grid<T> g(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r)
      g.at(r, c) = convert(MatAt(v, static_cast<size_t>(c) * rows + r));
  }
  return g;
}

std::string MatString(const matvar_t* v) {
  if (v->class_type != MAT_C_CHAR || !v->data) return "";
  const size_t n = NumElements(v);
  std::string s;
  if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    const auto* d = static_cast<const uint16_t*>(v->data);
    for (size_t i = 0; i < n; ++i) s.push_back(static_cast<char>(d[i]));
  } else {
    s.assign(static_cast<const char*>(v->data), n);
  }
  return s;
}

}  // namespace

void ReadMat(const std::string& file, Area& area, double yaml_resolution) {
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    throw BundleError(file, "mat", fs::exists(file) ? "not a readable MAT file" : "file not found");
  }
  std::unique_ptr<matvar_t, VarFree> data(Mat_VarRead(mat.get(), "area_data"));
  if (!data) throw BundleError(file, "area_data", "missing variable");
  if (data->class_type != MAT_C_STRUCT) throw BundleError(file, "area_data", "must be a struct");
  const int rows = area.rows, cols = area.cols;
  area.walls = ReadLayer<uint8_t>(data.get(), "occupancy_grid", rows, cols, file,
                                  [](double v) -> uint8_t { return v == 0.0 ? 1 : 0; });
  area.clutter = ReadLayer<uint8_t>(data.get(), "clutter_grid", rows, cols, file,
                                    [](double v) -> uint8_t { return v == 1.0 ? 1 : 0; });
  area.semantic = ReadLayer<int>(data.get(), "semantic_map", rows, cols, file,
                                 [](double v) { return static_cast<int>(std::lround(v)); });
  matvar_t* res = Field(data.get(), "resolution", 0, file, "area_data");
  if (!IsNumeric(res) || NumElements(res) != 1) {
    throw BundleError(file, "area_data.resolution", "must be a number");
  }
  if (std::abs(MatAt(res, 0) - yaml_resolution) > 1e-9) {
    std::ostringstream msg;
    msg << MatAt(res, 0) << " differs from the yaml's " << yaml_resolution;
    throw BundleError(file, "area_data.resolution", msg.str());
  }
  matvar_t* rooms = Field(data.get(), "rooms", 0, file, "area_data");
  if (rooms->class_type != MAT_C_STRUCT)
    throw BundleError(file, "area_data.rooms", "must be a struct array");
  const size_t n = NumElements(rooms);
  std::set<int> ids;
  for (size_t i = 0; i < n; ++i) {
    const std::string where = "area_data.rooms(" + std::to_string(i + 1) + ")";
    Room room;
    room.name = MatString(Field(rooms, "name", i, file, where));
    if (room.name.empty()) throw BundleError(file, where + ".name", "must be a non-empty string");
    matvar_t* id = Field(rooms, "id", i, file, where);
    if (!IsNumeric(id) || NumElements(id) != 1)
      throw BundleError(file, where + ".id", "must be a number");
    room.id = static_cast<int>(std::lround(MatAt(id, 0)));
    if (room.id <= 0 || !ids.insert(room.id).second) {
      throw BundleError(file, where + ".id",
                        "must be a positive id used once, got " + std::to_string(room.id));
    }
    Field(rooms, "points", i, file, where);
    matvar_t* bb = Field(rooms, "bounding_box", i, file, where);
    if (bb->class_type != MAT_C_STRUCT)
      throw BundleError(file, where + ".bounding_box", "must be a struct");
    matvar_t* ul = Field(bb, "upper_left_px", 0, file, where + ".bounding_box");
    matvar_t* lr = Field(bb, "lower_right_px", 0, file, where + ".bounding_box");
    if (!IsNumeric(ul) || NumElements(ul) != 2 || !IsNumeric(lr) || NumElements(lr) != 2) {
      throw BundleError(file, where + ".bounding_box", "corners must be [row, col] pairs");
    }
    // The .mat holds MATLAB's 1-based (row, col).
    room.bbox_min = {static_cast<int>(std::lround(MatAt(ul, 0))) - 1,
                     static_cast<int>(std::lround(MatAt(ul, 1))) - 1};
    room.bbox_max = {static_cast<int>(std::lround(MatAt(lr, 0))) - 1,
                     static_cast<int>(std::lround(MatAt(lr, 1))) - 1};
    room.prefix = NamePrefix(room.name);
    const auto category = CategoryOfPrefix(room.prefix);
    if (!category)
      throw BundleError(file, where + ".name", "unknown room category of '" + room.name + "'");
    room.category = *category;
    room.enclosed = IsEnclosedRoomPrefix(room.prefix);
    area.rooms.push_back(std::move(room));
  }
}

}  // namespace gnbench::bundle
