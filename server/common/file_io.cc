#include "server/common/file_io.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gnbench {

std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument((what.empty() ? std::string() : what + ": ") + "cannot read " +
                                path);
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace gnbench
