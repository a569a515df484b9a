// server/replay on the demo area: a replay's plan, frame and failure; films checked by ffprobe
// (codec, frames, size, rate); the offline page's data.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "server/area/draw.h"
#include "server/expert/expert_agent.h"
#include "server/jobs/episode_codec.h"
#include "server/replay/film.h"
#include "server/replay/offline_html.h"
#include "server/replay/replay_data.h"
#include "tests/support/episodes.h"

namespace gnbench {
namespace {

namespace fs = std::filesystem;

// ffprobe's answer for the film's video stream: "codec,width,height,frames,rate".
std::string Probe(const std::string& path) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,nb_read_frames,r_frame_rate -of csv=p=0 '" +
      path + "' 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[256];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  if (p) pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == ',')) out.pop_back();
  return out;
}

class ReplayTest : public testing::DemoEval {
 protected:
  void SetUp() override {
    DemoEval::SetUp();
    tasks_ = AuthorsTasks(
        area_, (fs::path(testing::DemoYaml()).parent_path() / "demo_tasks.json").string());
  }
  // Task 0 driven straight ahead: it fails on its first edge's way.
  proto::EpisodeResult Failed() {
    testing::ConstantAgent agent(0.4, 0.0);
    EpisodeOptions o;
    o.max_steps = 60;
    return EncodeEpisode(testing::Runner(scene_, area_, o).Run(tasks_[0], agent, 0), 0);
  }
  std::vector<NavTask> tasks_;
  testing::TempDir tmp_;
};

TEST_F(ReplayTest, HoldsThePlanTheFrameAndWhereItFailed) {
  const proto::EpisodeResult e = Failed();
  ASSERT_NE(e.outcome(), "success");
  ASSERT_GT(e.trace_size(), 1);
  const proto::Replay r = BuildReplay(area_, tasks_[0], e);
  const ResolvedTask resolved = ResolveTask(area_, tasks_[0]);
  ASSERT_EQ(r.plan_size(), static_cast<int>(resolved.plan.nodes.size()));
  for (int i = 0; i < r.plan_size(); ++i) {
    EXPECT_EQ(r.nodes(r.plan(i)).name(), tasks_[0].plan[i]);
    EXPECT_DOUBLE_EQ(r.nodes(r.plan(i)).x(), area_.topo.nodes[resolved.plan.nodes[i]].world.x());
  }
  ASSERT_EQ(r.behaviors_size(), r.plan_size() - 1);
  EXPECT_EQ(r.behaviors(0), BehaviorName(resolved.plan.behaviors[0]));
  EXPECT_EQ(r.nodes_size(), static_cast<int>(area_.topo.nodes.size()));
  EXPECT_EQ(r.map_width(), area_.cols * r.scale());
  EXPECT_EQ(r.map_height(), area_.rows * r.scale());
  const RgbImage map = ReplayMap(area_);
  EXPECT_EQ(map.cols, r.map_width());
  EXPECT_EQ(map.rows, r.map_height());
  // The frame's formula puts a node where DrawArea's does.
  const Node& n = area_.topo.nodes[resolved.plan.nodes[0]];
  const Eigen::Vector2d px = WorldToImage(area_, n.world, r.scale());
  EXPECT_NEAR(((n.world.x() - r.origin_x()) / r.resolution() + 0.5) * r.scale(), px.x(), 1e-9);
  EXPECT_NEAR((r.rows() - 1 - (n.world.y() - r.origin_y()) / r.resolution() + 0.5) * r.scale(),
              px.y(), 1e-9);
  ASSERT_TRUE(r.has_failed_step());
  EXPECT_EQ(r.failed_step(), e.trace(e.trace_size() - 1).step());
  EXPECT_EQ(r.failed_edge(), std::min(e.last_valid_index(), r.behaviors_size() - 1));
  const proto::FailedEpisode f = FailureOf(r);
  EXPECT_EQ(f.outcome(), e.outcome());
  EXPECT_EQ(f.from_node(), tasks_[0].plan[r.failed_edge()]);
  EXPECT_EQ(f.to_node(), tasks_[0].plan[r.failed_edge() + 1]);
  EXPECT_EQ(f.behavior(), r.behaviors(r.failed_edge()));
}

TEST_F(ReplayTest, ASuccessHasNoFailure) {
  ExpertAgent expert;
  const proto::EpisodeResult e =
      EncodeEpisode(testing::Runner(scene_, area_).Run(tasks_[0], expert, 0), 0);
  ASSERT_EQ(e.outcome(), "success");
  EXPECT_FALSE(BuildReplay(area_, tasks_[0], e).has_failed_step());
}

TEST_F(ReplayTest, FilmsHaveAFrameAStepAtTheStatedSizeAndRate) {
  const proto::EpisodeResult e = Failed();
  const proto::Replay r = BuildReplay(area_, tasks_[0], e);
  const RgbImage map = ReplayMap(area_);
  const std::string real = (tmp_.path() / "real.mp4").string();
  const FilmInfo info = WriteFilm(real, r, map, scene_);
  EXPECT_EQ(info.frames, e.trace_size());
  const std::string frames = std::to_string(e.trace_size());
  EXPECT_EQ(Probe(real), "h264,800,450,5/1," + frames);
  FilmOptions fast;
  fast.speed = 4;
  const std::string quick = (tmp_.path() / "fast.mp4").string();
  WriteFilm(quick, r, map, scene_, fast);
  EXPECT_EQ(Probe(quick), "h264,800,450,20/1," + frames);
  fast.speed = 0;
  EXPECT_THROW(WriteFilm(quick, r, map, scene_, fast), std::invalid_argument);
  proto::Replay empty = r;
  empty.mutable_episode()->clear_trace();
  EXPECT_THROW(WriteFilm(quick, empty, map, scene_), std::invalid_argument);
  try {
    WriteFilm((tmp_.path() / "no" / "such" / "dir.mp4").string(), r, map, scene_);
    ADD_FAILURE() << "wrote into a folder that does not exist";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("dir.mp4"), std::string::npos) << err.what();
  }
}

TEST_F(ReplayTest, OfflinePageHoldsEveryReplayAndNoMarkupClosesItsData) {
  proto::EpisodeResult e = Failed();
  e.set_reason("</script><script>window.pwned = 1</script>");
  OfflineEpisode ep;
  ep.replay = BuildReplay(area_, tasks_[0], e);
  CameraSpec small;
  small.width = kOfflinePreviewWidth;
  small.height = kOfflinePreviewHeight;
  for (const proto::StepResult& s : e.trace())
    ep.previews.push_back(
        DepthPreviewAt(scene_, Pose2{s.pose().x(), s.pose().y(), s.pose().yaw()}, small));
  const std::string html = OfflineHtml("constant on demo", {{"demo", ReplayMap(area_)}}, {ep, ep});
  size_t scripts = 0;
  for (size_t i = html.find("</script>"); i != std::string::npos; i = html.find("</script>", i + 1))
    ++scripts;
  EXPECT_EQ(scripts, 3u);  // the data, replay.js and the page's own: the reason stays text
  EXPECT_NE(html.find("GnbenchReplay"), std::string::npos);
  EXPECT_NE(html.find("\"demo\": \"data:image/png;base64,iVBOR"), std::string::npos);
  size_t sheets = 0;
  for (size_t i = html.find("\"sheet\": \"data:image/png"); i != std::string::npos;
       i = html.find("\"sheet\": \"data:image/png", i + 1))
    ++sheets;
  EXPECT_EQ(sheets, 2u);
  // Nothing comes from a network: no addresses to load, no requests.
  for (const char* load : {"src=\"http", "href=\"http", "url(http", "fetch(", "XMLHttpRequest"})
    EXPECT_EQ(html.find(load), std::string::npos) << load;
}

}  // namespace
}  // namespace gnbench
