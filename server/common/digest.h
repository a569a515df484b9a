#pragma once
// Sha256 digests of parts, files and folders, written once (OpenSSL): suites' and areas' digests,
// weight sets, the server's derived secrets.
#include <memory>
#include <string>
#include <vector>

namespace gnbench {

// The hex sha256 of the parts, each prefixed with its length (so that no two lists of parts
// give the same bytes).
std::string Sha256Hex(const std::vector<std::string>& parts);

// Sha256Hex's digest taken one part at a time, so that no part (a file's bytes) need be held
// with the others: a split of a hundred floors is half a gigabyte of files.
class PartsDigest {
 public:
  PartsDigest();
  ~PartsDigest();
  PartsDigest(const PartsDigest&) = delete;
  PartsDigest& operator=(const PartsDigest&) = delete;
  void Add(const std::string& part);
  // The file's bytes as one part, read in pieces; throws std::invalid_argument naming the file
  // when it cannot be read whole.
  void AddFile(const std::string& path);
  std::string Hex();  // the digest; the object is spent

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
// Sha256Hex of the files' contents, in the order given; throws std::invalid_argument naming an
// unreadable file.
std::string FilesDigest(const std::vector<std::string>& paths);
// Sha256Hex of (name, contents) of each regular file of `dir` (not its subfolders), by name: a
// weight set's or a models folder's digest. Throws std::invalid_argument for an unreadable folder.
std::string FolderDigest(const std::string& dir);

}  // namespace gnbench
