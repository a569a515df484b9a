#include "server/nn/weights.h"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gnbench {
namespace {

std::string ShapeText(const std::vector<int64_t>& s) {
  std::string o = "[";
  for (size_t i = 0; i < s.size(); ++i) o += (i ? "," : "") + std::to_string(s[i]);
  return o + "]";
}

}  // namespace

int64_t NamedTensor::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

WeightFile WeightFile::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  const std::string magic = "GNBNNW1\n";
  if (bytes.size() < 12 || bytes.compare(0, magic.size(), magic) != 0) {
    throw std::runtime_error(path + ": not a gnbench weight file (bad magic)");
  }
  uint32_t n = 0;
  for (int i = 0; i < 4; ++i)
    n |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[8 + i])) << (8 * i);
  if (12 + static_cast<size_t>(n) > bytes.size())
    throw std::runtime_error(path + ": truncated header");
  WeightFile w;
  w.path_ = path;
  try {
    w.header_ = nlohmann::json::parse(bytes.substr(12, n));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": malformed header: " + e.what());
  }
  if (!w.header_.contains("tensors") || !w.header_["tensors"].is_array()) {
    throw std::runtime_error(path + ": header has no tensor list");
  }
  const size_t base = 12 + n;
  for (const auto& e : w.header_["tensors"]) {
    const std::string name = e.value("name", "");
    try {
      NamedTensor t;
      t.shape = e.at("shape").get<std::vector<int64_t>>();
      for (int64_t d : t.shape) {
        if (d < 0) throw std::runtime_error("negative dimension");
      }
      const int64_t count = t.size();
      const uint64_t offset = e.at("offset").get<uint64_t>();
      const uint64_t need = static_cast<uint64_t>(count) * 4;
      if (base + offset + need > bytes.size()) {
        throw std::runtime_error(
            "truncated: " + std::to_string(need) + " bytes at offset " + std::to_string(offset) +
            ", the file holds " +
            std::to_string(bytes.size() > base + offset ? bytes.size() - base - offset : 0));
      }
      const char* p = bytes.data() + base + offset;
      const uint32_t crc = static_cast<uint32_t>(
          crc32(0L, reinterpret_cast<const Bytef*>(p), static_cast<uInt>(need)));
      if (crc != e.at("crc32").get<uint32_t>())
        throw std::runtime_error("checksum mismatch (the file is corrupted)");
      t.data.resize(static_cast<size_t>(count));
      std::memcpy(t.data.data(), p, need);  // float32 little-endian, as this machine stores floats
      if (w.tensors_.count(name)) throw std::runtime_error("given twice");
      w.tensors_[name] = std::move(t);
    } catch (const nlohmann::json::exception& ex) {
      throw std::runtime_error(path + ": tensor '" + name + "': malformed entry: " + ex.what());
    } catch (const std::runtime_error& ex) {
      throw std::runtime_error(path + ": tensor '" + name + "': " + ex.what());
    }
  }
  return w;
}

const NamedTensor& WeightFile::Get(const std::string& name) const {
  auto it = tensors_.find(name);
  if (it == tensors_.end()) throw std::runtime_error(path_ + ": tensor '" + name + "': missing");
  return it->second;
}

const NamedTensor& WeightFile::Get(const std::string& name,
                                   const std::vector<int64_t>& shape) const {
  const NamedTensor& t = Get(name);
  if (t.shape != shape) {
    throw std::runtime_error(path_ + ": tensor '" + name + "': shape " + ShapeText(t.shape) +
                             ", expected " + ShapeText(shape));
  }
  return t;
}

}  // namespace gnbench
