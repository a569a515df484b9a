#pragma once
// Errors raised while importing a map bundle. Every message names the file, the item and why.
#include <stdexcept>
#include <string>

namespace gnbench {

class BundleError : public std::runtime_error {
 public:
  BundleError(std::string file, std::string item, std::string reason)
      : std::runtime_error(file + ": " + item + ": " + reason),
        file_(std::move(file)),
        item_(std::move(item)) {}
  const std::string& file() const { return file_; }
  const std::string& item() const { return item_; }

 private:
  std::string file_;
  std::string item_;
};

}  // namespace gnbench
