#include "server/dataset/npz_writer.h"

#include <zip.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace gnbench {

std::string NpyBytes(const char* descr, const void* data, size_t bytes,
                     const std::vector<size_t>& shape) {
  std::string dims;  // "3, 4" or "3,"
  for (size_t i = 0; i < shape.size(); ++i) dims += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) dims += ",";
  std::string header =
      std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(1);
  out += static_cast<char>(0);
  const uint16_t len = static_cast<uint16_t>(header.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  out += header;
  out.append(static_cast<const char*>(data), bytes);
  return out;
}

void NpzWriter::AddRaw(const std::string& name, const char* descr, const void* data, size_t bytes,
                       const std::vector<size_t>& shape) {
  size_t n = 1;
  for (size_t d : shape) n *= d;
  const size_t item = bytes / (n ? n : 1);
  if (n * item != bytes)
    throw std::invalid_argument("npz: " + name + ": shape does not match the data");
  members_.emplace_back(name + ".npy", NpyBytes(descr, data, bytes, shape));
}

void NpzWriter::Add(const std::string& name, const std::vector<uint16_t>& d,
                    const std::vector<size_t>& s) {
  AddRaw(name, "<u2", d.data(), d.size() * 2, s);
}
void NpzWriter::Add(const std::string& name, const std::vector<float>& d,
                    const std::vector<size_t>& s) {
  AddRaw(name, "<f4", d.data(), d.size() * 4, s);
}
void NpzWriter::Add(const std::string& name, const std::vector<double>& d,
                    const std::vector<size_t>& s) {
  AddRaw(name, "<f8", d.data(), d.size() * 8, s);
}
void NpzWriter::Add(const std::string& name, const std::vector<int32_t>& d,
                    const std::vector<size_t>& s) {
  AddRaw(name, "<i4", d.data(), d.size() * 4, s);
}
void NpzWriter::Add(const std::string& name, const std::vector<int8_t>& d,
                    const std::vector<size_t>& s) {
  AddRaw(name, "|i1", d.data(), d.size(), s);
}

void NpzWriter::Write(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  int err = 0;
  zip_t* z = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z)
    throw std::runtime_error("npz: cannot create " + tmp + " (libzip error " + std::to_string(err) +
                             ")");
  for (const auto& [name, bytes] : members_) {
    zip_source_t* src = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    const zip_int64_t idx = src ? zip_file_add(z, name.c_str(), src, ZIP_FL_OVERWRITE) : -1;
    if (idx < 0) {
      if (src) zip_source_free(src);
      zip_discard(z);
      throw std::runtime_error("npz: " + path + ": cannot add " + name);
    }
    zip_set_file_compression(z, static_cast<zip_uint64_t>(idx), ZIP_CM_DEFLATE, 6);
    zip_file_set_mtime(z, static_cast<zip_uint64_t>(idx), 315532800,
                       0);  // fixed: identical files for identical data
  }
  if (zip_close(z) != 0) {
    const std::string e = zip_strerror(z);
    zip_discard(z);
    throw std::runtime_error("npz: cannot write " + path + ": " + e);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace gnbench
