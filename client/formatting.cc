#include "client/formatting.h"

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "proto/status_name.h"
#include "server/common/format.h"

namespace gnbench::client {
namespace {

std::string Xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string Pct(double f) { return PercentOf(f) + "%"; }

}  // namespace

std::string StatusLine(const grpc::Status& s) {
  return std::string(StatusCodeName(s.error_code())) + ": " + s.error_message();
}

std::string StateName(proto::JobState s) {
  switch (s) {
    case proto::JOB_QUEUED:
      return "queued";
    case proto::JOB_RUNNING:
      return "running";
    case proto::JOB_DONE:
      return "done";
    case proto::JOB_CANCELLED:
      return "cancelled";
    case proto::JOB_FAILED:
      return "failed";
    default:
      return "?";
  }
}

std::string RunningLine(const proto::JobInfo& j) {
  if (j.running().empty()) return "";
  std::string o = "  running:";
  for (int i = 0; i < j.running_size(); ++i) {
    o += std::string(i ? "," : "") + " episode " + std::to_string(j.running(i).index()) + " on " +
         j.running(i).where();
  }
  return o + "\n";
}

std::string JobsTable(const proto::ListJobsResponse& r) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "%-17s %-10s %-10s %-14s %-20s %9s %8s\n", "job", "owner",
                "state", "agent", "areas", "episodes", "success");
  o << line;
  for (const auto& j : r.jobs()) {
    std::string areas;
    for (const auto& a : j.spec().areas()) areas += (areas.empty() ? "" : ",") + a;
    const std::string done = std::to_string(j.done()) + "/" + std::to_string(j.total());
    std::snprintf(line, sizeof line, "%-17s %-10s %-10s %-14s %-20s %9s %8s\n", j.id().c_str(),
                  j.owner().c_str(), StateName(j.state()).c_str(),
                  (j.spec().agent() + (j.remote() ? "*" : "")).c_str(), areas.c_str(), done.c_str(),
                  j.done() ? Pct(static_cast<double>(j.successes()) / j.done()).c_str() : "-");
    o << line << RunningLine(j);
  }
  if (r.jobs().empty()) o << "(no jobs)\n";
  return o.str();
}

std::string JUnitXml(const proto::JobReport& r) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<testsuites name=\"gnbench " << Xml(r.job().id()) << "\" tests=\"" << r.success().attempts()
    << "\" failures=\"" << r.success().attempts() - r.success().successes() << "\">\n";
  for (const auto& a : r.areas()) {
    const nlohmann::json j = nlohmann::json::parse(a.json());
    std::ostringstream cases;
    int tests = 0, failures = 0;
    for (const auto& e : j.at("episodes")) {
      const std::string outcome = e.at("outcome");
      ++tests;
      cases << "    <testcase classname=\"gnbench." << Xml(a.agent()) << "." << Xml(a.area())
            << "\" name=\"task_" << e.at("task_id").get<int>() << "\" time=\""
            << e.at("sim_time_s").get<double>() << "\"";
      if (outcome == "success") {
        cases << "/>\n";
      } else {
        ++failures;
        cases << ">\n      <failure message=\"" << Xml(outcome) << "\">"
              << Xml(e.at("reason").get<std::string>()) << "</failure>\n    </testcase>\n";
      }
    }
    o << "  <testsuite name=\"" << Xml(a.area()) << "\" tests=\"" << tests << "\" failures=\""
      << failures << "\">\n"
      << cases.str() << "  </testsuite>\n";
  }
  o << "</testsuites>\n";
  return o.str();
}

proto::TaskList ParseTaskList(const std::string& json, const std::string& what) {
  if (json.find("\"start_px\"") != std::string::npos) {
    throw std::invalid_argument("--tasks " + what +
                                ": this is an authors' task file; use --tasks authors");
  }
  proto::TaskList list;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &list, options);
  if (!status.ok())
    throw std::invalid_argument("--tasks " + what + ": " + std::string(status.message()));
  if (list.tasks().empty()) throw std::invalid_argument("--tasks " + what + ": no tasks");
  return list;
}

void Progress::Bar(const proto::JobEvent& e) {
  const auto& j = e.job();
  const int width = 30, filled = j.total() ? width * j.done() / j.total() : 0;
  const double eta = j.done() ? e.elapsed_s() / j.done() * (j.total() - j.done()) : 0.0;
  std::fprintf(stderr, "\r%s [%s%s] %d/%d  success %s  ETA %.0fs   ", j.id().c_str(),
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), j.done(),
               j.total(), j.done() ? Pct(e.running_success_rate()).c_str() : "-", eta);
  std::fflush(stderr);
  drew_ = true;
}

void Progress::Status(const proto::JobEvent& e) {
  if (terminal_) return Bar(e);
  std::fprintf(stderr, "%s %s: %d/%d episodes\n", e.job().id().c_str(),
               StateName(e.job().state()).c_str(), e.job().done(), e.job().total());
}

void Progress::Episode(const proto::JobEvent& e) {
  if (terminal_) return Bar(e);
  const auto& ep = e.episode();
  std::fprintf(stderr, "%s episode %d/%d: %s task %d %s (running success %s)\n",
               e.job().id().c_str(), e.job().done(), e.job().total(), ep.area().c_str(),
               ep.task_id(), ep.outcome().c_str(), Pct(e.running_success_rate()).c_str());
}

void Progress::End(const proto::JobInfo&) {
  if (terminal_ && drew_) std::fprintf(stderr, "\n");
}

}  // namespace gnbench::client
