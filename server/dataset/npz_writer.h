#pragma once
// NumPy .npz files (a zip of .npy arrays, deflate-compressed, as numpy.savez_compressed writes
// them) written with libzip, so that Python reads a dataset with numpy.load alone.
#include <cstdint>
#include <string>
#include <vector>

namespace gnbench {

class NpzWriter {
 public:
  // Arrays are row-major (C order), little-endian.
  void Add(const std::string& name, const std::vector<uint16_t>& data,
           const std::vector<size_t>& shape);
  void Add(const std::string& name, const std::vector<float>& data,
           const std::vector<size_t>& shape);
  void Add(const std::string& name, const std::vector<double>& data,
           const std::vector<size_t>& shape);
  void Add(const std::string& name, const std::vector<int32_t>& data,
           const std::vector<size_t>& shape);
  void Add(const std::string& name, const std::vector<int8_t>& data,
           const std::vector<size_t>& shape);
  // Writes the archive (to PATH.tmp, then renamed: never a half-written file). Throws
  // std::runtime_error naming the file.
  void Write(const std::string& path) const;

 private:
  void AddRaw(const std::string& name, const char* descr, const void* data, size_t bytes,
              const std::vector<size_t>& shape);
  std::vector<std::pair<std::string, std::string>> members_;  // name.npy -> bytes
};

// The .npy v1.0 encoding of one array (header padded to 64 bytes, then the data).
std::string NpyBytes(const char* descr, const void* data, size_t bytes,
                     const std::vector<size_t>& shape);

}  // namespace gnbench
