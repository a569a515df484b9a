#include "server/service/job_store.h"

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace gnbench {
namespace {

struct Statement {
  sqlite3_stmt* s = nullptr;
  ~Statement() { sqlite3_finalize(s); }
};

}  // namespace

JobStore::JobStore(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    Fail("cannot open");
  }
  sqlite3_busy_timeout(db_, 5000);
  Exec("PRAGMA journal_mode=WAL");
  Exec("PRAGMA synchronous=FULL");
  Exec(
      "CREATE TABLE IF NOT EXISTS jobs(seq INTEGER PRIMARY KEY AUTOINCREMENT, id TEXT UNIQUE, info "
      "BLOB NOT NULL)");
  Exec(
      "CREATE TABLE IF NOT EXISTS episodes(job TEXT NOT NULL, idx INTEGER NOT NULL, result BLOB "
      "NOT NULL, "
      "PRIMARY KEY(job, idx))");
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::Fail(const std::string& what) {
  const std::string msg =
      "--db " + path_ + ": " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "out of memory");
  throw std::runtime_error(msg);
}

void JobStore::Exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string e = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error("--db " + path_ + ": " + e + " (" + sql + ")");
  }
}

std::string JobStore::CreateJob(const proto::JobInfo& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  Exec("BEGIN IMMEDIATE");
  try {
    Statement st;
    if (sqlite3_prepare_v2(db_, "INSERT INTO jobs(info) VALUES(?)", -1, &st.s, nullptr) !=
        SQLITE_OK)
      Fail("insert job");
    sqlite3_bind_blob(st.s, 1, "", 0, SQLITE_STATIC);
    if (sqlite3_step(st.s) != SQLITE_DONE) Fail("insert job");
    const long long seq = sqlite3_last_insert_rowid(db_);
    char id[32];
    std::snprintf(id, sizeof id, "job-%06lld", seq);
    proto::JobInfo stored = info;
    stored.set_id(id);
    const std::string blob = stored.SerializeAsString();
    Statement up;
    if (sqlite3_prepare_v2(db_, "UPDATE jobs SET id = ?, info = ? WHERE seq = ?", -1, &up.s,
                           nullptr) != SQLITE_OK) {
      Fail("insert job");
    }
    sqlite3_bind_text(up.s, 1, id, -1, SQLITE_TRANSIENT);
    sqlite3_bind_blob(up.s, 2, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(up.s, 3, seq);
    if (sqlite3_step(up.s) != SQLITE_DONE) Fail("insert job");
    Exec("COMMIT");
    return id;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void JobStore::SetState(const std::string& id, proto::JobState state, const std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st;
  if (sqlite3_prepare_v2(db_, "SELECT info FROM jobs WHERE id = ?", -1, &st.s, nullptr) !=
      SQLITE_OK)
    Fail("read job");
  sqlite3_bind_text(st.s, 1, id.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(st.s) != SQLITE_ROW)
    throw std::runtime_error("--db " + path_ + ": no job " + id);
  proto::JobInfo info;
  if (!info.ParseFromArray(sqlite3_column_blob(st.s, 0), sqlite3_column_bytes(st.s, 0))) {
    throw std::runtime_error("--db " + path_ + ": job " + id + ": unreadable record");
  }
  info.set_state(state);
  info.set_error(error);
  const std::string blob = info.SerializeAsString();
  Statement up;
  if (sqlite3_prepare_v2(db_, "UPDATE jobs SET info = ? WHERE id = ?", -1, &up.s, nullptr) !=
      SQLITE_OK)
    Fail("update job");
  sqlite3_bind_blob(up.s, 1, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(up.s, 2, id.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(up.s) != SQLITE_DONE) Fail("update job");
}

bool JobStore::SaveEpisode(const std::string& id, const proto::EpisodeResult& episode) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string blob = episode.SerializeAsString();
  Statement st;
  if (sqlite3_prepare_v2(db_, "INSERT OR IGNORE INTO episodes(job, idx, result) VALUES(?, ?, ?)",
                         -1, &st.s, nullptr) != SQLITE_OK) {
    Fail("insert episode");
  }
  sqlite3_bind_text(st.s, 1, id.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(st.s, 2, episode.index());
  sqlite3_bind_blob(st.s, 3, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
  if (sqlite3_step(st.s) != SQLITE_DONE) Fail("insert episode");
  return sqlite3_changes(db_) == 1;
}

std::vector<StoredJob> JobStore::LoadAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<StoredJob> jobs;
  Statement st;
  if (sqlite3_prepare_v2(db_, "SELECT id, info FROM jobs WHERE id IS NOT NULL ORDER BY seq", -1,
                         &st.s, nullptr) != SQLITE_OK) {
    Fail("read jobs");
  }
  while (sqlite3_step(st.s) == SQLITE_ROW) {
    StoredJob j;
    const std::string id = reinterpret_cast<const char*>(sqlite3_column_text(st.s, 0));
    if (!j.info.ParseFromArray(sqlite3_column_blob(st.s, 1), sqlite3_column_bytes(st.s, 1))) {
      throw std::runtime_error("--db " + path_ + ": job " + id + ": unreadable record");
    }
    jobs.push_back(std::move(j));
  }
  for (StoredJob& j : jobs) {
    if (j.info.state() == proto::JOB_QUEUED || j.info.state() == proto::JOB_RUNNING)
      j.episodes = LoadEpisodesLocked(j.info.id());
  }
  return jobs;
}

std::vector<proto::EpisodeResult> JobStore::LoadEpisodes(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  return LoadEpisodesLocked(id);
}

std::vector<proto::EpisodeResult> JobStore::LoadEpisodesLocked(const std::string& id) {
  std::vector<proto::EpisodeResult> out;
  Statement ep;
  if (sqlite3_prepare_v2(db_, "SELECT idx, result FROM episodes WHERE job = ? ORDER BY idx", -1,
                         &ep.s, nullptr) != SQLITE_OK) {
    Fail("read episodes");
  }
  sqlite3_bind_text(ep.s, 1, id.c_str(), -1, SQLITE_TRANSIENT);
  while (sqlite3_step(ep.s) == SQLITE_ROW) {
    proto::EpisodeResult r;
    if (!r.ParseFromArray(sqlite3_column_blob(ep.s, 1), sqlite3_column_bytes(ep.s, 1)) ||
        r.index() != sqlite3_column_int(ep.s, 0)) {
      throw std::runtime_error("--db " + path_ + ": job " + id + ": episode " +
                               std::to_string(sqlite3_column_int(ep.s, 0)) + ": unreadable record");
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace gnbench
