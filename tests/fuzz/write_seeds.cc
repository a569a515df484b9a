// fuzz_seeds OUT [MAPS_DIR]: the fuzzers' seeds from real data, written at run time (never
// committed: the shared maps are other authors' data). OUT/bundle: each bundle text file and png
// of the demo and of the areas in MAPS_DIR, behind the byte that names its kind
// (bundle_fuzzer.cc). OUT/request: real requests as Submit receives them (serialised JobSpecs):
// the authors' tasks, random tasks of each start and difficulty, the demo's authors' tasks as a
// task list, several areas, each protocol, step limits.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "proto/gnbench.pb.h"
#include "server/area/bundle.h"
#include "server/eval/task.h"

namespace fs = std::filesystem;
using namespace gnbench;

namespace {

void Put(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_seeds OUT [MAPS_DIR]\n";
    return 2;
  }
  const fs::path out = argv[1];
  fs::create_directories(out / "bundle");
  fs::create_directories(out / "request");
  std::vector<std::pair<std::string, fs::path>> areas = {{"demo", GNBENCH_DEMO_MAPS_DIR}};
  if (argc > 2) {
    for (const auto& e : fs::directory_iterator(argv[2]))
      if (e.path().extension() == ".yaml") areas.emplace_back(e.path().stem(), argv[2]);
  }
  int n = 0;
  for (const auto& entry : areas) {
    const std::string& name = entry.first;  // not a structured binding: the lambda below uses it
    const fs::path& dir = entry.second;
    const fs::path yaml = dir / (name + ".yaml");
    const Area area = LoadArea(yaml.string());
    const std::pair<int, fs::path> files[] = {
        {0, yaml},
        {1, fs::path(area.meta.graph_file).is_absolute() ? fs::path(area.meta.graph_file)
                                                         : dir / area.meta.graph_file},
        {2, dir / (name + "_tasks.json")},
        {3, dir / area.meta.image}};
    for (const auto& [kind, path] : files) {
      const std::string bytes = Slurp(path);
      if (bytes.empty() || bytes.size() > 60000) continue;  // the fuzzer's inputs stay small
      Put(out / "bundle" / (name + "_" + std::to_string(kind)), std::string(1, char(kind)) + bytes);
      ++n;
    }
    auto request = [&](const std::string& tag, const proto::JobSpec& spec) {
      Put(out / "request" / (name + "_" + tag), spec.SerializeAsString());
      ++n;
    };
    proto::JobSpec s;
    s.add_areas(name);
    s.set_agent("expert");
    s.set_seed(7);
    s.mutable_tasks()->set_authors(true);
    request("authors", s);
    for (const char* starts : {"node", "room"}) {
      for (const char* d : {"", "I", "II", "III"}) {
        proto::JobSpec r = s;
        r.mutable_tasks()->mutable_random()->set_count(5);
        r.mutable_tasks()->mutable_random()->set_starts(starts);
        r.mutable_tasks()->mutable_random()->set_difficulty(d);
        r.set_protocol(static_cast<proto::Protocol>(n % 4));
        r.set_max_steps(n % 3 == 0 ? 0 : 40 * (n % 7));
        request(std::string("random_") + starts + "_" + d, r);
      }
    }
    if (name == "demo") {
      proto::JobSpec l = s;
      proto::TaskList* list = l.mutable_tasks()->mutable_list();
      list->set_area(name);
      for (const NavTask& t : AuthorsTasks(area, (dir / "demo_tasks.json").string())) {
        proto::Task* p = list->add_tasks();
        p->set_id(t.id);
        p->mutable_start()->set_x(t.start.x);
        p->mutable_start()->set_y(t.start.y);
        p->mutable_start()->set_yaw(t.start.yaw);
        p->set_start_node(t.start_node);
        p->set_goal_node(t.goal_node);
        for (const std::string& node : t.plan) p->add_plan(node);
      }
      request("list", l);
    }
  }
  proto::JobSpec all;
  all.set_agent("expert");
  for (const auto& [name, dir] : areas) all.add_areas(name);
  all.mutable_tasks()->mutable_random()->set_count(3);
  Put(out / "request" / "all_areas", all.SerializeAsString());
  std::cout << "fuzz_seeds: " << n + 1 << " seeds from " << areas.size() << " areas in " << out
            << "\n";
  return 0;
}
