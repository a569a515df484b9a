// libFuzzer target: the map-bundle loader. The input's first byte picks the bundle file it
// replaces (0 the yaml, 1 the graph json, 2 the authors' tasks json, 3 the png), the rest is that
// file's bytes; the demo bundle supplies the others. Loading may refuse (BundleError, any
// std::exception naming the file): it must never crash, leak or hit undefined behaviour. The
// .mat (3.4 MB for the demo, matio's parser) is left out: inputs stay under 64 KB.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "server/area/bundle.h"
#include "server/eval/task.h"

namespace {

namespace fs = std::filesystem;

const char* const kFiles[] = {"demo.yaml", "demo_graph_v1.json", "demo_tasks.json", "demo.png"};

// A private copy of the demo bundle (in /dev/shm when there is one), made once per process.
const fs::path& Bundle() {
  static const fs::path dir = [] {
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path d = base / ("gnbench_bundle_fuzz_" + std::to_string(getpid()));
    fs::create_directories(d);
    for (const char* f :
         {"demo.yaml", "demo_graph_v1.json", "demo_tasks.json", "demo.png", "demo.mat"})
      fs::copy_file(fs::path(GNBENCH_DEMO_MAPS_DIR) / f, d / f,
                    fs::copy_options::overwrite_existing);
    return d;
  }();
  return dir;
}

void Write(const fs::path& p, const uint8_t* data, size_t size) {
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const fs::path& dir = Bundle();
  const int kind = data[0] % 4;
  const fs::path target = dir / kFiles[kind];
  Write(target, data + 1, size - 1);
  try {
    const gnbench::Area area = gnbench::LoadArea((dir / "demo.yaml").string());
    if (kind == 2) gnbench::AuthorsTasks(area, (dir / "demo_tasks.json").string());
  } catch (const std::exception&) {
    // refused, with a message: what bad input should get
  }
  // Put the demo's own file back for the next input.
  fs::copy_file(fs::path(GNBENCH_DEMO_MAPS_DIR) / kFiles[kind], target,
                fs::copy_options::overwrite_existing);
  return 0;
}
