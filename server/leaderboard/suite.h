#pragma once
// A benchmark suite: a versioned file (maps/suites/NAME.yaml) that fixes, for each split, the
// areas, the tasks of each area, the protocol and the step limit. Scores are compared only within
// one digest of a split (sha256 of the suite's text, the areas' bundle files and the expanded
// tasks), so a changed suite is a new version. Format: docs/leaderboard.md.
#include <optional>
#include <string>
#include <vector>

#include "proto/gnbench.pb.h"

namespace gnbench {

struct SuiteSplit {
  std::string name;
  std::string description;
  // On the operator's --hidden-maps areas (all of them; `areas` is then empty).
  bool hidden = false;
  std::vector<std::string> areas;
  proto::TaskSpec tasks;                     // for each area
  std::optional<proto::TaskSpec> otherwise;  // for an area without the authors' task file
  uint32_t seed = 0;                         // of public random tasks (hidden ones: the secret's)
  proto::Protocol protocol = proto::PROTOCOL_AUTHORS;
  int max_steps = 0;
};

struct Suite {
  std::string name;
  int version = 0;
  std::string description;
  std::vector<SuiteSplit> splits;
  std::string file;  // where it was read
  std::string text;  // its bytes, part of each split's digest

  const SuiteSplit* FindSplit(const std::string& name) const;
};

// Reads one suite file. Throws std::invalid_argument naming the file and field.
Suite LoadSuite(const std::string& path);
// Every *.yaml of a folder, by name; throws for a malformed one or a name given twice.
std::vector<Suite> LoadSuites(const std::string& folder);

// "authors", "random:N" (with difficulty and starts when set) or "list:N".
std::string DescribeTasks(const proto::TaskSpec& spec);

// The hex sha256 of the parts, each prefixed with its length (so that no two lists of parts
// give the same bytes).
std::string Sha256Hex(const std::vector<std::string>& parts);
// Sha256Hex of the files' contents, in the order given; throws std::invalid_argument naming an
// unreadable file.
std::string FilesDigest(const std::vector<std::string>& paths);
// Sha256Hex of (name, contents) of each regular file of `dir` (not its subfolders), by name: a
// weight set's or a models folder's digest. Throws std::invalid_argument for an unreadable folder.
std::string FolderDigest(const std::string& dir);

}  // namespace gnbench
