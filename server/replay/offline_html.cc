#include "server/replay/offline_html.h"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <string_view>

#include "server/replay/replay_assets.h"

extern "C" {
#include <libavutil/base64.h>
}

namespace gnbench {

namespace {

std::string Asset(std::string_view path) {
  for (size_t i = 0; i < kReplayAssetsCount; ++i) {
    if (path == kReplayAssets[i].path)
      return std::string(reinterpret_cast<const char*>(kReplayAssets[i].data),
                         kReplayAssets[i].size);
  }
  return "";
}

std::string PngDataUrl(const RgbImage& image) {
  const std::string png = EncodePngRgb(image);
  std::string out(AV_BASE64_SIZE(png.size()), '\0');
  av_base64_encode(out.data(), static_cast<int>(out.size()),
                   reinterpret_cast<const uint8_t*>(png.data()), static_cast<int>(png.size()));
  out.resize(out.size() - 1);  // the terminating NUL
  return "data:image/png;base64," + out;
}

// The episode's previews on one sheet, kOfflineSheetColumns a row.
RgbImage Sheet(const std::vector<RgbImage>& previews) {
  const int n = static_cast<int>(previews.size()), cols = std::min(n, kOfflineSheetColumns);
  const int rows = (n + kOfflineSheetColumns - 1) / kOfflineSheetColumns;
  RgbImage sheet(std::max(1, rows) * kOfflinePreviewHeight,
                 std::max(1, cols) * kOfflinePreviewWidth);
  for (int k = 0; k < n; ++k) {
    const int r0 = (k / kOfflineSheetColumns) * kOfflinePreviewHeight;
    const int c0 = (k % kOfflineSheetColumns) * kOfflinePreviewWidth;
    for (int r = 0; r < previews[k].rows && r < kOfflinePreviewHeight; ++r)
      for (int c = 0; c < previews[k].cols && c < kOfflinePreviewWidth; ++c)
        sheet.at(r0 + r, c0 + c) = previews[k].at(r, c);
  }
  return sheet;
}

// JSON text safe inside <script>: no "</" can close it.
std::string ScriptSafe(std::string json) {
  for (size_t i = json.find("</"); i != std::string::npos; i = json.find("</", i + 2))
    json.replace(i, 2, "<\\/");
  return json;
}

std::string JsonString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

constexpr char kStyle[] =
    "body { font: 15px/1.45 system-ui, sans-serif; margin: 0; color: #1d232b; background: #f7f8fa; "
    "}\n"
    "main { padding: 16px 24px; } .muted { color: #68737f; }\n"
    "table { border-collapse: collapse; background: #fff; } td { padding: 3px 10px; }\n";

std::string Escaped(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

constexpr char kPage[] = R"(
<main><h1 id="title"></h1>
<p class="muted">Offline replays written by gnbench-eval --html: no server needed. The depth panel
shows 80x60 previews (the page of a server shows the full 320x240 depth).</p>
<table id="episodes"></table>
<section id="replay-view"></section></main>
<script>
"use strict";
const data = JSON.parse(document.getElementById("data").textContent);
document.getElementById("title").textContent = data.title;
const table = document.getElementById("episodes");
const cellOf = (t) => { const td = document.createElement("td"); td.textContent = t; return td; };
data.episodes.forEach((e, n) => {
  const ep = e.replay.episode, tr = document.createElement("tr"), a = document.createElement("a");
  a.href = `#/replay/${n}`; a.textContent = `episode ${n}`;
  const first = document.createElement("td"); first.append(a);
  tr.append(first, cellOf(`task ${ep.task_id}`), cellOf(ep.outcome), cellOf(`${ep.steps} steps`),
    cellOf(ep.reason || ""));
  tr.dataset.outcome = ep.outcome;
  table.append(tr);
});
const sheets = {};
function route() {
  const m = location.hash.match(/^#\/replay\/(\d+)(?:\?step=(\d+))?$/);
  const view = document.getElementById("replay-view");
  if (!m || !data.episodes[Number(m[1])]) { view.replaceChildren(); document.body.dataset.loaded = "list"; return; }
  const n = Number(m[1]), e = data.episodes[n];
  const sheet = sheets[n] || (sheets[n] = Object.assign(new Image(), { src: e.sheet }));
  const w = data.preview_width, h = data.preview_height, cols = data.sheet_columns;
  const source = {
    map: data.maps[e.replay.area],
    depthElement: () => Object.assign(document.createElement("canvas"), { width: w, height: h }),
    depth: (k, canvas) => {
      const draw = () => canvas.getContext("2d").drawImage(sheet, (k % cols) * w,
        Math.floor(k / cols) * h, w, h, 0, 0, w, h);
      if (sheet.complete) draw(); else sheet.addEventListener("load", draw, { once: true });
      canvas.dataset.step = k;
    },
  };
  const heading = document.createElement("h2");
  heading.textContent = `episode ${n}: task ${e.replay.episode.task_id}, ${e.replay.episode.outcome}`;
  const box = document.createElement("div");
  view.replaceChildren(heading, box);
  GnbenchReplay.mount(box, e.replay, source, Number(m[2] || 0));
  sheet.decode().then(() => { document.body.dataset.loaded = location.hash; });
}
window.addEventListener("hashchange", route);
route();
</script>
)";

}  // namespace

std::string OfflineHtml(const std::string& title,
                        const std::vector<std::pair<std::string, RgbImage>>& maps,
                        const std::vector<OfflineEpisode>& episodes) {
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  o.always_print_primitive_fields = true;
  std::string data = "{\"title\": " + JsonString(title) +
                     ", \"preview_width\": " + std::to_string(kOfflinePreviewWidth) +
                     ", \"preview_height\": " + std::to_string(kOfflinePreviewHeight) +
                     ", \"sheet_columns\": " + std::to_string(kOfflineSheetColumns) +
                     ", \"maps\": {";
  for (size_t i = 0; i < maps.size(); ++i)
    data +=
        (i ? ", " : "") + JsonString(maps[i].first) + ": \"" + PngDataUrl(maps[i].second) + "\"";
  data += "}, \"episodes\": [";
  for (size_t i = 0; i < episodes.size(); ++i) {
    std::string replay;
    (void)google::protobuf::util::MessageToJsonString(episodes[i].replay, &replay, o);
    data += (i ? ",\n" : "\n") + std::string("{\"replay\": ") + replay + ", \"sheet\": \"" +
            PngDataUrl(Sheet(episodes[i].previews)) + "\"}";
  }
  data += "]}";
  return "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         Escaped(title) + "</title>\n<style>\n" + kStyle + Asset("/replay.css") +
         std::string("</style>\n</head>\n<body>\n<script type=\"application/json\" id=\"data\">") +
         ScriptSafe(data) + "</script>\n<script>\n" + ScriptSafe(Asset("/replay.js")) +
         "</script>" + kPage + "</body>\n</html>\n";
}

}  // namespace gnbench
