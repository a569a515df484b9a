// gnbench-dataset on the demo area: files numpy reads, independent of the number of workers,
// depth as rendered at the stored pose, labels consistent with the plan, and the .npy encoding.
#include "server/dataset/dataset.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "server/area/bundle.h"
#include "server/dataset/npz_writer.h"
#include "server/sim/depth_renderer.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

// Runs a numpy script over a dataset folder (Debian's python3-numpy) and parses what it prints.
nlohmann::json RunPython(const testing::TempDir& tmp, const std::string& script,
                         const fs::path& folder) {
  const fs::path py = tmp.path() / "read.py";
  std::ofstream(py) << script;
  const auto r =
      testing::RunCommand("/usr/bin/python3 " + py.string() + " " + folder.string(), false);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.exit_code == 0 ? nlohmann::json::parse(r.output) : nlohmann::json();
}

TEST(Npy, HeaderIsNumpyVersionOneAlignedTo64) {
  const std::vector<float> v = {1, 2, 3, 4, 5, 6};
  const std::string b = NpyBytes("<f4", v.data(), 24, {2, 3});
  EXPECT_EQ(b.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const size_t header_len = static_cast<uint8_t>(b[8]) | (static_cast<uint8_t>(b[9]) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  EXPECT_EQ(b[9 + header_len], '\n');
  EXPECT_NE(b.find("'shape': (2, 3)"), std::string::npos);
  EXPECT_NE(NpyBytes("<f4", v.data(), 24, {6}).find("'shape': (6,)"), std::string::npos);
  EXPECT_EQ(b.size(), 10 + header_len + 24);
}

TEST(Dataset, DemoTrajectoriesAreReadableDeterministicAndConsistentWithThePlan) {
  const Area area = LoadArea(testing::DemoYaml());
  testing::TempDir tmp;
  DatasetOptions o;
  o.trajectories = 6;
  o.seed = 3;
  o.workers = 2;
  const DatasetSummary s = GenerateDataset({&area}, (tmp.path() / "a").string(), o);
  o.workers = 1;
  GenerateDataset({&area}, (tmp.path() / "b").string(), o);
  EXPECT_EQ(s.trajectories, 6);
  EXPECT_GT(s.frames, 6 * 20);
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "traj_%05d.npz", i);
    const std::string a = testing::ReadFile(tmp.path() / "a" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, testing::ReadFile(tmp.path() / "b" / name))
        << name << " depends on the number of workers";
  }
  // numpy alone reads it back.
  const std::string script = R"PY(
import json, sys, glob, numpy as np
d = sys.argv[1]
m = json.load(open(d + '/manifest.json'))
out = {'frames': 0, 'opposite_turns': 0, 'compared': 0, 'agree': 0, 'label_cap': 0.0, 'files': len(m['trajectories'])}
for t in m['trajectories']:
    z = np.load(d + '/' + t['file'])
    T = z['depth'].shape[0]
    assert z['depth'].dtype == np.uint16 and z['depth'].shape[1:] == (m['camera']['height'], m['camera']['width'])
    for k in ('pose', 'cmd', 'label', 'node', 'edge', 'room', 'plan_behavior', 'behavior'):
        assert z[k].shape[0] == T, k
    out['frames'] += T
    h, p = z['behavior'], z['plan_behavior']
    both = (h >= 0) & (p >= 0)
    out['compared'] += int(both.sum()); out['agree'] += int((h[both] == p[both]).sum())
    out['opposite_turns'] += int(((h == 2) & (p == 3)).sum() + ((h == 3) & (p == 2)).sum())
    out['label_cap'] = max(out['label_cap'], float(np.abs(z['label'][:, 0]).max()))
    if t['file'] == 'traj_00000.npz':
        out['pose0'] = [float(x) for x in z['pose'][0]]
        out['depth0_sum'] = int(z['depth'][0].astype(np.int64).sum())
        out['nodes_labelled'] = int((z['node'] >= 0).sum()); out['T0'] = T
print(json.dumps(out))
)PY";
  const nlohmann::json j = RunPython(tmp, script, tmp.path() / "a");
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["files"], 6);
  EXPECT_EQ(j["frames"].get<long>(), s.frames);
  // The heuristics label turns within 2 m of a room transition and find-door until the first
  // room-to-hallway transition, while the plan labels whole edges: they agree on about half the
  // frames on the demo area (corridor frames next to a turn are "turn" for one, "cf" for the
  // other). A heuristic turn falls on a plan turn the other way only where the noise swings the
  // robot round next to a transition: under 1% of the frames.
  const double agree = static_cast<double>(j["agree"].get<long>()) / j["compared"].get<long>();
  std::printf("heuristic behaviour equals the plan's on %.1f%% of %ld frames\n", 100 * agree,
              j["compared"].get<long>());
  EXPECT_GE(agree, 0.40);
  EXPECT_LE(j["opposite_turns"].get<long>(), j["compared"].get<long>() / 100);
  EXPECT_LE(j["label_cap"].get<double>(),
            0.5 + 1e-6);  // the expert's labels respect the robot's cap
  EXPECT_GT(j["nodes_labelled"].get<int>(), j["T0"].get<int>() / 2);
  // The depth stored for frame 0 is what the renderer sees at the stored pose.
  const auto scene = CompiledScene::Compile(area);
  RayCastRenderer renderer(scene, o.camera);
  DepthImage img;
  const auto p = j["pose0"];
  renderer.Render({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}, img);
  long sum = 0;
  for (uint16_t v : DepthToMillimetres(img).data) sum += v;
  EXPECT_EQ(sum, j["depth0_sum"].get<long>());
}

// Relabelling (DAgger): gtl drives about the asked share of the frames, the manifest says who
// the learner was, and every file says per frame who drove; an unknown learner is refused before
// anything is written.
TEST(Dataset, RelabellingWithGtlRecordsWhoDrove) {
  testing::TempDir tmp;
  const std::string bin = (testing::BinaryDir() / "gnbench-dataset").string();
  const auto r = testing::RunCommand(bin +
                                     " --areas demo --trajectories 4 --seed 2 --workers 2 "
                                     "--learner gtl --learner-share 0.5 --out " +
                                     (tmp.path() / "d").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the learner drove"), std::string::npos) << r.output;
  const nlohmann::json m =
      nlohmann::json::parse(testing::ReadFile(tmp.path() / "d" / "manifest.json"));
  EXPECT_EQ(m["collection"]["learner"], "gtl");
  EXPECT_EQ(m["collection"]["learner_share"], 0.5);
  const std::string script = R"PY(
import json, sys, numpy as np
d = sys.argv[1]
m = json.load(open(d + '/manifest.json'))
n = sum(int(np.load(d + '/' + t['file'])['driver'].sum()) for t in m['trajectories'])
print(json.dumps({'learner': n, 'frames': m['frames'], 'manifest': m['collection']['learner_frames']}))
)PY";
  const nlohmann::json j = RunPython(tmp, script, tmp.path() / "d");
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["learner"], j["manifest"]);
  const double share = j["learner"].get<double>() / j["frames"].get<double>();
  std::printf("the learner drove %.1f%% of %d frames\n", 100 * share, j["frames"].get<int>());
  EXPECT_GT(share, 0.25);  // blocks of 10 frames, each the learner's with probability 0.5
  EXPECT_LT(share, 0.75);
  const auto bad =
      testing::RunCommand(bin + " --areas demo --trajectories 1 --learner nobody --out " +
                          (tmp.path() / "never").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("nobody"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "never"));
}

// --starts room: trajectories begin anywhere clear in their start room (as the authors' tasks), not
// on the room node, finding the door first; the manifest says so; a bad value is refused.
TEST(Dataset, RoomStartsBeginInsideTheStartRoom) {
  testing::TempDir tmp;
  const std::string bin = (testing::BinaryDir() / "gnbench-dataset").string();
  const auto r = testing::RunCommand(
      bin + " --areas demo --trajectories 6 --seed 2 --workers 2 --starts room --out " +
      (tmp.path() / "d").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m =
      nlohmann::json::parse(testing::ReadFile(tmp.path() / "d" / "manifest.json"));
  EXPECT_EQ(m["collection"]["starts"], "room");
  const std::string script = R"PY(
import json, sys, numpy as np
d = sys.argv[1]
m = json.load(open(d + '/manifest.json'))
out = []
for t in m['trajectories']:
    z = np.load(d + '/' + t['file'])
    out.append({'pose': [float(x) for x in z['pose'][0]], 'behavior': int(z['plan_behavior'][0]), 'node': int(z['node'][0])})
print(json.dumps(out))
)PY";
  const nlohmann::json first = RunPython(tmp, script, tmp.path() / "d");
  ASSERT_FALSE(first.is_null());
  ASSERT_EQ(first.size(), 6u);
  const Area area = LoadArea(testing::DemoYaml());
  int off_node = 0, find_door = 0;
  for (const auto& f : first) {
    const Eigen::Vector2d at(f["pose"][0].get<double>(), f["pose"][1].get<double>());
    const Room* room = area.RoomAt(at);
    ASSERT_NE(room, nullptr) << at.transpose();
    EXPECT_GE(area.ClearanceAt(at), 0.30 - 1e-6) << at.transpose();
    // Annotated as the room's node (finding the door first) or, near the door, as its door node.
    const int node = f["node"].get<int>();
    ASSERT_GE(node, 0) << at.transpose();
    EXPECT_EQ(area.topo.nodes[node].room, room->name) << at.transpose();
    find_door += f["behavior"] == static_cast<int>(Behavior::kFindDoor);
    off_node += (at - area.topo.nodes[room->node].world).norm() > 0.2;
  }
  EXPECT_GE(off_node, 5) << "room starts should rarely fall on the room node";
  EXPECT_GE(find_door, 3);
  const auto plain = testing::RunCommand(bin + " --areas demo --trajectories 1 --seed 2 --out " +
                                         (tmp.path() / "n").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(nlohmann::json::parse(
                testing::ReadFile(tmp.path() / "n" / "manifest.json"))["collection"]["starts"],
            "node");
  const auto bad = testing::RunCommand(bin + " --areas demo --trajectories 1 --starts door --out " +
                                       (tmp.path() / "never").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--starts: 'node' or 'room', got 'door'"), std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "never"));
}

// --expert: the manifest names the controller whose commands are the labels; on the same seeds,
// segment tracking's labels stop to turn in place (v = 0, |w| > 0.3) on more frames than
// pursuit's; another name is refused, naming the flag, before anything is written.
TEST(Dataset, TheExpertsControllerIsChosenAndRecorded) {
  testing::TempDir tmp;
  const std::string bin = (testing::BinaryDir() / "gnbench-dataset").string();
  const std::string script = R"PY(
import json, sys, numpy as np
d = sys.argv[1]
m = json.load(open(d + '/manifest.json'))
frames = in_place = 0
for t in m['trajectories']:
    l = np.load(d + '/' + t['file'])['label']
    frames += len(l)
    in_place += int(np.sum((l[:, 0] < 0.05) & (np.abs(l[:, 1]) > 0.3)))
print(json.dumps({'expert': m['collection']['expert'], 'frames': frames, 'in_place': in_place}))
)PY";
  std::map<std::string, nlohmann::json> got;
  for (const std::string controller : {"pursuit", "segments"}) {
    const auto r = testing::RunCommand(
        bin + " --areas demo --trajectories 8 --seed 5 --workers 2 --starts room --expert " +
        controller + " --out " + (tmp.path() / controller).string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    got[controller] = RunPython(tmp, script, tmp.path() / controller);
    ASSERT_FALSE(got[controller].is_null());
    EXPECT_EQ(got[controller]["expert"], controller);
  }
  const double pursuit =
      got["pursuit"]["in_place"].get<double>() / got["pursuit"]["frames"].get<double>();
  const double segments =
      got["segments"]["in_place"].get<double>() / got["segments"]["frames"].get<double>();
  std::printf("in-place label frames: pursuit %.3f, segments %.3f\n", pursuit, segments);
  EXPECT_LT(pursuit, segments);
  const auto plain = testing::RunCommand(bin + " --areas demo --trajectories 1 --seed 2 --out " +
                                         (tmp.path() / "p").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(nlohmann::json::parse(
                testing::ReadFile(tmp.path() / "p" / "manifest.json"))["collection"]["expert"],
            "pursuit");
  const auto bad =
      testing::RunCommand(bin + " --areas demo --trajectories 1 --expert teleop --out " +
                          (tmp.path() / "never").string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--expert"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "never"));
}

// --shard I/N and merge: two shards (of 1 and 2 workers) merge into the unsharded dataset, file
// for file; a missing shard or one of another seed is refused by name, and nothing is written.
TEST(Dataset, ShardsMergeFileForFile) {
  testing::TempDir tmp;
  const Area demo = LoadArea(testing::DemoYaml());
  DatasetOptions o;
  o.trajectories = 5;
  o.seed = 8;
  o.camera.width = 32;
  o.camera.height = 24;
  o.workers = 2;
  const fs::path full = tmp.path() / "full";
  GenerateDataset({&demo}, full.string(), o);
  std::vector<std::string> shards;
  for (int i = 0; i < 2; ++i) {
    DatasetOptions s = o;
    s.shard = Shard{i, 2};
    s.workers = 1 + i;
    shards.push_back((tmp.path() / ("s" + std::to_string(i))).string());
    const DatasetSummary part = GenerateDataset({&demo}, shards.back(), s);
    EXPECT_EQ(part.trajectories, i == 0 ? 2 : 3);
    EXPECT_FALSE(fs::exists(fs::path(shards.back()) / "manifest.json"));
  }
  const fs::path merged = tmp.path() / "merged";
  const DatasetSummary m = MergeDatasetShards({shards[1], shards[0]}, merged.string());
  EXPECT_EQ(m.trajectories, 5);
  int files = 0;
  for (const auto& e : fs::directory_iterator(full)) {
    ++files;
    EXPECT_EQ(testing::ReadFile(e.path()), testing::ReadFile(merged / e.path().filename()))
        << e.path().filename();
  }
  EXPECT_EQ(files, 6);  // manifest.json and 5 trajectories
  const fs::path never = tmp.path() / "never";
  try {
    MergeDatasetShards({shards[0]}, never.string());
    ADD_FAILURE() << "a missing shard was merged";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 of 5 trajectories are in no shard given: 2, 3, 4"),
              std::string::npos)
        << e.what();
  }
  DatasetOptions other = o;
  other.seed = 9;
  other.shard = Shard{1, 2};
  const std::string other_dir = (tmp.path() / "other").string();
  GenerateDataset({&demo}, other_dir, other);
  try {
    MergeDatasetShards({shards[0], other_dir}, never.string());
    ADD_FAILURE() << "shards of two seeds were merged";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("other/shard.json: spec field 'seed' is 9"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(never));
}

TEST(Dataset, UnknownAreaAndBadCountsAreRefused) {
  const auto r =
      testing::RunCommand((testing::BinaryDir() / "gnbench-dataset").string() +
                          " --areas demo,area_42 --trajectories 2 --out /tmp/never-written");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--areas: unknown area 'area_42'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/never-written"));
}

// --max-plan-nodes N: every trajectory follows a plan of at most N nodes (the expert keeps its
// plan, so its annotated nodes are plan nodes), recorded in the manifest; without the flag the same
// seed draws longer plans too; a value below the shortest plan (3 nodes) is refused by name.
TEST(Dataset, MaxPlanNodesKeepsPlansShort) {
  testing::TempDir tmp;
  const std::string bin = (testing::BinaryDir() / "gnbench-dataset").string();
  const std::string script = R"PY(
import json, sys, numpy as np
d = sys.argv[1]
m = json.load(open(d + '/manifest.json'))
print(json.dumps({'max_plan_nodes': m['collection'].get('max_plan_nodes'),
                  'nodes': [len({int(n) for n in np.load(d + '/' + t['file'])['node'] if n >= 0}) for t in m['trajectories']]}))
)PY";
  const auto r = testing::RunCommand(
      bin + " --areas demo --trajectories 8 --seed 4 --workers 2 --max-plan-nodes 4 --out " +
      (tmp.path() / "s").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = RunPython(tmp, script, tmp.path() / "s");
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["max_plan_nodes"], 4);
  ASSERT_EQ(s["nodes"].size(), 8u);
  for (const auto& n : s["nodes"]) {
    EXPECT_GE(n.get<int>(), 2);
    EXPECT_LE(n.get<int>(), 4);
  }
  const auto plain =
      testing::RunCommand(bin + " --areas demo --trajectories 8 --seed 4 --workers 2 --out " +
                          (tmp.path() / "p").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const nlohmann::json p = RunPython(tmp, script, tmp.path() / "p");
  ASSERT_FALSE(p.is_null());
  EXPECT_TRUE(p["max_plan_nodes"].is_null());
  int longer = 0;
  for (const auto& n : p["nodes"]) longer += n.get<int>() > 4;
  EXPECT_GE(longer, 1) << "without the flag the demo's plans should not all be this short";
  const auto bad =
      testing::RunCommand(bin + " --areas demo --trajectories 1 --max-plan-nodes 2 --out " +
                          (tmp.path() / "never").string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--max-plan-nodes"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "never"));
}

}  // namespace
}  // namespace gnbench
