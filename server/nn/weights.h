#pragma once
// Weight files (.gnw) written by scripts/nn/gnbench_nn.py: "GNBNNW1\n", a little-endian uint32
// header length, a JSON header (network, kind, profile, config, meta, and per tensor its name,
// shape, byte offset and CRC-32), then float32 little-endian data.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gnbench {

struct NamedTensor {
  std::vector<int64_t> shape;
  std::vector<float> data;  // row-major
  int64_t size() const;
};

class WeightFile {
 public:
  // Throws std::runtime_error naming the file, and the tensor where one is at fault: a truncated
  // file ("tensor 'cnn.head.weight': truncated ..."), a checksum mismatch, a malformed header.
  static WeightFile Load(const std::string& path);

  const std::string& path() const { return path_; }
  const nlohmann::json& header() const { return header_; }
  std::string network() const { return header_.value("network", ""); }
  std::string kind() const { return header_.value("kind", ""); }
  std::string profile() const { return header_.value("profile", ""); }
  bool Has(const std::string& name) const { return tensors_.count(name) > 0; }
  // The tensor, checked against `shape`; throws naming the file and the tensor.
  const NamedTensor& Get(const std::string& name, const std::vector<int64_t>& shape) const;
  const NamedTensor& Get(const std::string& name) const;

 private:
  std::string path_;
  nlohmann::json header_;
  std::map<std::string, NamedTensor> tensors_;
};

}  // namespace gnbench
