// Malformed bundles fail with one message naming the file and the item. Each case corrupts a
// copy of a real bundle in a temporary folder (the demo area always; shared area_3 when present).
#include <gtest/gtest.h>
#include <matio.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "server/area/bundle.h"
#include "server/area/errors.h"
#include "server/area/image_io.h"
#include "server/area/tasks.h"
#include "tests/support/test_support.h"

namespace gnbench {
namespace {
namespace fs = std::filesystem;

struct Bundle {
  fs::path yaml, png, mat, graph;
};

std::string Slurp(const fs::path& p) { return testing::ReadFile(p); }
void Spit(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

Bundle CopyBundle(const std::string& yaml, const fs::path& dir) {
  const Area a = LoadArea(yaml);  // to learn the file names
  const fs::path src = fs::path(yaml).parent_path();
  Bundle b{dir / fs::path(yaml).filename(), dir / a.meta.image, dir / a.meta.mat_file,
           dir / a.meta.graph_file};
  fs::copy_file(yaml, b.yaml);
  fs::copy_file(src / a.meta.image, b.png);
  fs::copy_file(src / a.meta.mat_file, b.mat);
  fs::copy_file(src / a.meta.graph_file, b.graph);
  return b;
}

// Loads and expects a BundleError whose message names `file` and contains every `parts`.
void ExpectError(const Bundle& b, const fs::path& file, std::vector<std::string> parts) {
  try {
    LoadArea(b.yaml.string());
    ADD_FAILURE() << "loaded a bundle broken in " << file;
  } catch (const BundleError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    std::printf("  %s\n", msg.c_str());
  }
}

void EditYaml(const Bundle& b, const std::string& pattern, const std::string& replacement) {
  const std::string s = Slurp(b.yaml);
  const std::string t = std::regex_replace(s, std::regex(pattern), replacement);
  ASSERT_NE(s, t) << pattern;
  Spit(b.yaml, t);
}

void EditGraph(const Bundle& b, const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(b.graph);
  nlohmann::json j = nlohmann::json::parse(in);
  edit(j);
  Spit(b.graph, j.dump());
}

// Removes the first text whose tags are `tags` (a node name or an edge label).
void EraseText(nlohmann::json& j, const std::string& tags) {
  auto& texts = j["text"];
  for (size_t i = 0; i < texts.size(); ++i) {
    if (texts[i][2]["tags"] == tags) {
      texts.erase(i);
      return;
    }
  }
}

// Rewrites the .mat with area_data's fields filtered (or under another variable name).
void RewriteMat(const Bundle& b, const std::string& drop_field, const std::string& var_name) {
  mat_t* in = Mat_Open(b.mat.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(in, nullptr);
  matvar_t* area = Mat_VarRead(in, "area_data");
  ASSERT_NE(area, nullptr);
  Mat_Close(in);
  std::vector<std::string> names;
  for (unsigned i = 0; i < Mat_VarGetNumberOfFields(area); ++i) {
    if (Mat_VarGetStructFieldnames(area)[i] != drop_field)
      names.push_back(Mat_VarGetStructFieldnames(area)[i]);
  }
  std::vector<const char*> cnames;
  for (auto& n : names) cnames.push_back(n.c_str());
  size_t one[2] = {1, 1};
  matvar_t* out_var = Mat_VarCreateStruct(var_name.c_str(), 2, one, cnames.data(),
                                          static_cast<unsigned>(cnames.size()));
  for (auto& n : names) {
    Mat_VarSetStructFieldByName(
        out_var, n.c_str(), 0,
        Mat_VarDuplicate(Mat_VarGetStructFieldByName(area, n.c_str(), 0), 1));
  }
  mat_t* out = Mat_CreateVer(b.mat.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(Mat_VarWrite(out, out_var, MAT_COMPRESSION_NONE), 0);
  Mat_Close(out);
  Mat_VarFree(out_var);
  Mat_VarFree(area);
}

class BadBundle : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "demo") {
      source_ = testing::DemoYaml();
    } else {
      GNBENCH_REQUIRE_SHARED_MAPS();
      source_ = testing::SharedYaml(GetParam());
    }
    b_ = CopyBundle(source_, tmp_.path());
    ASSERT_NO_THROW(LoadArea(b_.yaml.string()));  // the copy itself is fine
  }
  testing::TempDir tmp_;
  std::string source_;
  Bundle b_;
};

TEST_P(BadBundle, MissingYaml) {
  fs::remove(b_.yaml);
  ExpectError(b_, b_.yaml, {"not found"});
}

TEST_P(BadBundle, YamlThatDoesNotParse) {
  Spit(b_.yaml, "image: [unclosed\n");
  ExpectError(b_, b_.yaml, {"parse error"});
}

TEST_P(BadBundle, MissingYamlKeys) {
  for (const char* key :
       {"resolution", "origin", "image", "mat_filepath", "graph_filepath", "occupied_thresh"}) {
    fs::copy_file(source_, b_.yaml, fs::copy_options::overwrite_existing);
    EditYaml(b_, std::string("(^|\\n)") + key + ":[^\\n]*", "$1");
    ExpectError(b_, b_.yaml, {key, "missing key"});
  }
}

TEST_P(BadBundle, ResolutionNotPositive) {
  for (const char* v : {"0.0", "-0.05", ".nan"}) {
    fs::copy_file(source_, b_.yaml, fs::copy_options::overwrite_existing);
    EditYaml(b_, "resolution:[^\\n]*", std::string("resolution: ") + v);
    ExpectError(b_, b_.yaml, {"resolution", "must be positive"});
  }
}

TEST_P(BadBundle, MissingPng) {
  fs::remove(b_.png);
  ExpectError(b_, b_.png, {"not found"});
}

TEST_P(BadBundle, PngThatIsNoPng) {
  Spit(b_.png, "this is not a png");
  ExpectError(b_, b_.png, {"not a PNG"});
}

TEST_P(BadBundle, PngAndMatSizesDiffer) {
  const Grid<uint8_t> png = ReadPngGray(b_.png.string());
  Grid<uint8_t> smaller(png.rows - 3, png.cols, 254);
  WritePngGray(b_.png.string(), smaller);
  ExpectError(b_, b_.mat, {"area_data.occupancy_grid", "differs"});
}

TEST_P(BadBundle, MatWithoutAreaData) {
  RewriteMat(b_, "", "something_else");
  ExpectError(b_, b_.mat, {"area_data", "missing variable"});
}

TEST_P(BadBundle, MatWithoutAField) {
  for (const char* field : {"semantic_map", "rooms", "clutter_grid", "resolution"}) {
    fs::copy_file(fs::path(source_).parent_path() / b_.mat.filename(), b_.mat,
                  fs::copy_options::overwrite_existing);
    RewriteMat(b_, field, "area_data");
    ExpectError(b_, b_.mat, {std::string("area_data.") + field, "missing field"});
  }
}

TEST_P(BadBundle, MatThatIsNoMat) {
  Spit(b_.mat, std::string(200, 'x'));
  ExpectError(b_, b_.mat, {"not a readable MAT file"});
}

TEST_P(BadBundle, GraphThatDoesNotParse) {
  Spit(b_.graph, "{\"oval\": [");
  ExpectError(b_, b_.graph, {"JSON parse error"});
}

TEST_P(BadBundle, EdgeNamingNoNode) {
  std::string tag;
  EditGraph(b_, [&](nlohmann::json& j) {
    const std::string old = j["line"][0][4]["tags"];
    tag = old.substr(0, old.find(' ')) + " node_99999 " + old.substr(old.rfind(' ') + 1);
    j["line"][0][4]["tags"] = tag;
    for (auto& t : j["text"]) {
      if (t[2]["tags"] == old) t[2]["tags"] = tag;
    }
  });
  ExpectError(b_, b_.graph, {"names no node 'node_99999'"});
}

TEST_P(BadBundle, NodeWithoutName) {
  std::string node;
  EditGraph(b_, [&](nlohmann::json& j) {
    node = j["oval"][0][4]["tags"];
    EraseText(j, node);
  });
  ExpectError(b_, b_.graph, {node, "no name text"});
}

TEST_P(BadBundle, UnknownBehaviourLabel) {
  EditGraph(b_, [&](nlohmann::json& j) {
    const std::string tags = j["line"][0][4]["tags"];
    for (auto& t : j["text"]) {
      if (t[2]["tags"] == tags) t[2]["text"] = "zigzag";
    }
  });
  ExpectError(b_, b_.graph, {"unknown behaviour label 'zigzag'"});
}

TEST_P(BadBundle, EdgeWithoutLabel) {
  std::string edge;
  EditGraph(b_, [&](nlohmann::json& j) {
    const std::string tags = j["line"][0][4]["tags"];
    edge = tags.substr(0, tags.find(' '));
    EraseText(j, tags);
  });
  ExpectError(b_, b_.graph, {edge, "no behaviour label"});
}

TEST_P(BadBundle, NodeOutsideTheImage) {
  std::string node;
  EditGraph(b_, [&](nlohmann::json& j) {
    node = j["oval"][0][4]["tags"];
    for (int k = 0; k < 4; ++k) j["oval"][0][k] = -50.0 - k % 2;
  });
  ExpectError(b_, b_.graph, {node, "outside"});
}

TEST_P(BadBundle, DuplicateNodeNames) {
  std::string name;
  EditGraph(b_, [&](nlohmann::json& j) {
    const std::string n0 = j["oval"][0][4]["tags"], n1 = j["oval"][1][4]["tags"];
    for (auto& t : j["text"]) {
      if (t[2]["tags"] == n0) name = t[2]["text"];
    }
    for (auto& t : j["text"]) {
      if (t[2]["tags"] == n1) t[2]["text"] = name;
    }
  });
  ExpectError(b_, b_.graph, {"duplicate node name '" + name + "'"});
}

TEST_P(BadBundle, NodeWithUnknownCategory) {
  EditGraph(b_, [&](nlohmann::json& j) {
    const std::string n0 = j["oval"][0][4]["tags"];
    for (auto& t : j["text"]) {
      if (t[2]["tags"] == n0) t[2]["text"] = "garage_1";
    }
  });
  ExpectError(b_, b_.graph, {"garage_1", "unknown category"});
}

TEST_P(BadBundle, SourceFilesAreUntouched) {
  // Every case above worked on copies; the originals still load.
  EXPECT_NO_THROW(LoadArea(source_));
}

INSTANTIATE_TEST_SUITE_P(Bundles, BadBundle, ::testing::Values("demo", "area_3"));

TEST(BadTasks, FieldsAreNamed) {
  testing::TempDir tmp;
  const fs::path p = tmp.path() / "tasks.json";
  auto expect = [&](const std::string& json, const std::string& item) {
    Spit(p, json);
    try {
      LoadAuthorTasks(p.string());
      ADD_FAILURE() << json;
    } catch (const BundleError& e) {
      EXPECT_NE(std::string(e.what()).find(item), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  };
  const std::string ok =
      R"({"start_room": "office_1", "end_room": "office_2", "start_px": [1, 2], "end_px": [3, 4], "start_orientation": 0.5})";
  expect(
      R"({"tasks": [)" + ok +
          R"(, {"start_room": "a", "end_room": "b", "end_px": [3, 4], "start_orientation": 0}]})",
      "tasks[1].start_px");
  expect(
      R"({"tasks": [{"start_room": 3, "end_room": "b", "start_px": [1,2], "end_px": [3, 4], "start_orientation": 0}]})",
      "tasks[0].start_room");
  expect(
      R"({"tasks": [{"start_room": "a", "end_room": "b", "start_px": [1,2], "end_px": [3, 4]}]})",
      "tasks[0].start_orientation");
  expect(R"({"pixel_order": "col,row", "tasks": []})", "pixel_order");
  expect(R"({"tasks": )", "JSON parse error");
  expect(R"([1, 2])", "missing list");
  Spit(p, R"({"tasks": [)" + ok + "]}");
  EXPECT_EQ(LoadAuthorTasks(p.string()).size(), 1u);
}

TEST(BadTasks, PixelOutsideTheImageIsReportedNotFatal) {
  const Area area = LoadArea(testing::DemoYaml());
  AuthorTask t;
  t.start_room = "office_1";
  t.end_room = "office_2";
  t.start_px = {-5, 10};
  t.end_px = {10, 10};
  const ConvertedTask c = ConvertAuthorTask(area, t);
  EXPECT_NE(c.error.find("outside the image"), std::string::npos) << c.error;
  EXPECT_FALSE(c.plan.has_value());
}

}  // namespace
}  // namespace gnbench
