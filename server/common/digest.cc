#include "server/common/digest.h"

#include <openssl/evp.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace gnbench {

struct PartsDigest::Impl {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() { EVP_MD_CTX_free(ctx); }
  void Update(const void* data, size_t n) { EVP_DigestUpdate(ctx, data, n); }
  void Length(uint64_t n) {
    const std::string len = std::to_string(n) + ":";
    Update(len.data(), len.size());
  }
};

PartsDigest::PartsDigest() : impl_(std::make_unique<Impl>()) {
  EVP_DigestInit_ex(impl_->ctx, EVP_sha256(), nullptr);
}

PartsDigest::~PartsDigest() = default;

void PartsDigest::Add(const std::string& part) {
  impl_->Length(part.size());
  impl_->Update(part.data(), part.size());
}

void PartsDigest::AddFile(const std::string& path) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) throw std::invalid_argument(path + ": cannot read");
  impl_->Length(size);
  std::vector<char> buf(1 << 16);
  uintmax_t read = 0;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize n = in.gcount();
    if (n <= 0) break;
    impl_->Update(buf.data(), static_cast<size_t>(n));
    read += static_cast<uintmax_t>(n);
  }
  if (read != size) throw std::invalid_argument(path + ": cannot read (changed while read)");
}

std::string PartsDigest::Hex() {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(impl_->ctx, md, &n);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    out += hex[md[i] >> 4];
    out += hex[md[i] & 15];
  }
  return out;
}

std::string Sha256Hex(const std::vector<std::string>& parts) {
  PartsDigest d;
  for (const std::string& p : parts) d.Add(p);
  return d.Hex();
}

std::string FilesDigest(const std::vector<std::string>& paths) {
  PartsDigest d;
  for (const std::string& p : paths) d.AddFile(p);
  return d.Hex();
}

std::string FolderDigest(const std::string& dir) {
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file()) names.push_back(e.path().filename().string());
  }
  if (ec) throw std::invalid_argument(dir + ": cannot list: " + ec.message());
  std::sort(names.begin(), names.end());
  PartsDigest d;
  for (const std::string& n : names) {
    d.Add(n);
    d.AddFile((std::filesystem::path(dir) / n).string());
  }
  return d.Hex();
}

}  // namespace gnbench
