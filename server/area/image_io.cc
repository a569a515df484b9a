#include "server/area/image_io.h"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "server/area/errors.h"

namespace gnbench {
namespace {

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<FILE, FileCloser>;

[[noreturn]] void PngErrorHandler(png_structp png, png_const_charp message) {
  auto* err = static_cast<std::string*>(png_get_error_ptr(png));
  if (err) *err = message ? message : "libpng error";
  png_longjmp(png, 1);
}

void PngWarningHandler(png_structp, png_const_charp) {}

void AppendToString(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void NoFlush(png_structp) {}

// The PNG bytes of `rows` rows of `row_bytes` bytes each (16-bit samples little-endian in memory).
std::string EncodePng(int rows, int cols, int color_type, int bit_depth, const uint8_t* data,
                      size_t row_bytes) {
  std::string out, error;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, PngErrorHandler, PngWarningHandler);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot encode png: " + error);
  }
  png_set_write_fn(png, &out, AppendToString, NoFlush);
  png_set_IHDR(png, info, cols, rows, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);
  for (int r = 0; r < rows; ++r)
    png_write_row(png, const_cast<uint8_t*>(data + static_cast<size_t>(r) * row_bytes));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void WritePng(const std::string& path, int rows, int cols, int color_type, int bit_depth,
              const uint8_t* data, size_t row_bytes) {
  const std::string bytes = EncodePng(rows, cols, color_type, bit_depth, data, row_bytes);
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file || std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size()) {
    throw std::runtime_error(path + ": cannot write");
  }
}

}  // namespace

std::string EncodePngRgb(const RgbImage& image) {
  return EncodePng(image.rows, image.cols, PNG_COLOR_TYPE_RGB, 8,
                   reinterpret_cast<const uint8_t*>(image.data.data()),
                   static_cast<size_t>(image.cols) * 3);
}

Grid<uint8_t> ReadPngGray(const std::string& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw BundleError(path, "image", "file not found or unreadable");
  uint8_t header[8] = {};
  if (std::fread(header, 1, 8, file.get()) != 8 || png_sig_cmp(header, 0, 8) != 0) {
    throw BundleError(path, "image", "not a PNG file");
  }
  std::string error;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, PngErrorHandler, PngWarningHandler);
  png_infop info = png_create_info_struct(png);
  Grid<uint8_t> image;
  std::vector<png_bytep> row_ptrs;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw BundleError(path, "image", "corrupt PNG: " + error);
  }
  png_init_io(png, file.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (bit_depth == 16) png_set_strip_16(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color_type & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  if (color_type == PNG_COLOR_TYPE_RGB || color_type == PNG_COLOR_TYPE_RGB_ALPHA ||
      color_type == PNG_COLOR_TYPE_PALETTE) {
    // Equal weights: map_server averages the channels.
    png_set_rgb_to_gray_fixed(png, 1, 33333, 33333);
  }
  png_read_update_info(png, info);
  const int rows = static_cast<int>(png_get_image_height(png, info));
  const int cols = static_cast<int>(png_get_image_width(png, info));
  if (png_get_rowbytes(png, info) != static_cast<size_t>(cols)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw BundleError(path, "image", "unsupported PNG pixel layout");
  }
  image = Grid<uint8_t>(rows, cols);
  row_ptrs.resize(rows);
  for (int r = 0; r < rows; ++r) row_ptrs[r] = &image.at(r, 0);
  png_read_image(png, row_ptrs.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

Grid<uint16_t> ReadPngGray16(const std::string& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw BundleError(path, "image", "file not found or unreadable");
  std::string error;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, PngErrorHandler, PngWarningHandler);
  png_infop info = png_create_info_struct(png);
  Grid<uint16_t> image;
  std::vector<png_bytep> row_ptrs;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw BundleError(path, "image", "corrupt PNG: " + error);
  }
  png_init_io(png, file.get());
  png_read_info(png, info);
  if (png_get_color_type(png, info) != PNG_COLOR_TYPE_GRAY) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw BundleError(path, "image", "not a grey PNG");
  }
  if (png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_bit_depth(png, info) == 8) png_set_expand_16(png);
  png_set_swap(png);  // little-endian samples in memory
  png_read_update_info(png, info);
  const int rows = static_cast<int>(png_get_image_height(png, info));
  const int cols = static_cast<int>(png_get_image_width(png, info));
  image = Grid<uint16_t>(rows, cols);
  row_ptrs.resize(rows);
  for (int r = 0; r < rows; ++r) row_ptrs[r] = reinterpret_cast<png_bytep>(&image.at(r, 0));
  png_read_image(png, row_ptrs.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

void WritePngGray(const std::string& path, const Grid<uint8_t>& image) {
  WritePng(path, image.rows, image.cols, PNG_COLOR_TYPE_GRAY, 8, image.data.data(),
           static_cast<size_t>(image.cols));
}

void WritePngGray16(const std::string& path, const Grid<uint16_t>& image) {
  WritePng(path, image.rows, image.cols, PNG_COLOR_TYPE_GRAY, 16,
           reinterpret_cast<const uint8_t*>(image.data.data()),
           static_cast<size_t>(image.cols) * 2);
}

void WritePngRgb(const std::string& path, const RgbImage& image) {
  WritePng(path, image.rows, image.cols, PNG_COLOR_TYPE_RGB, 8,
           reinterpret_cast<const uint8_t*>(image.data.data()),
           static_cast<size_t>(image.cols) * 3);
}

}  // namespace gnbench
