// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "plant/spool.h"

#include <sqlite3.h>

namespace mcv {
namespace plant {

namespace {

// One table; the payload is a BLOB, the bytes exactly as given.
constexpr const char* kSchema =
    "CREATE TABLE IF NOT EXISTS spool ("
    " seq INTEGER PRIMARY KEY AUTOINCREMENT,"
    " payload BLOB NOT NULL)";

}  // namespace

Spool::Spool(const std::string& path, std::uint64_t max_bytes)
    : path_(path), max_bytes_(max_bytes) {
  if (path.empty()) throw SpoolError("the spool needs a file name");
  const int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                                 nullptr);
  if (rc != SQLITE_OK) {
    std::string reason = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw SpoolError("cannot open the spool '" + path + "': " + reason);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    // WAL: a record appended is in the file when Append returns, and a
    // crash of the process leaves the database whole; synchronous=NORMAL
    // skips the fsync of each commit (a power loss may cost the last ones).
    Exec("PRAGMA journal_mode=WAL");
    Exec("PRAGMA synchronous=NORMAL");
    Exec(kSchema);
    if (sqlite3_prepare_v2(db_, "INSERT INTO spool (payload) VALUES (?1)", -1, &insert_, nullptr) !=
            SQLITE_OK ||
        sqlite3_prepare_v2(db_,
                           "SELECT seq, payload FROM spool WHERE seq > ?1 ORDER BY seq LIMIT ?2",
                           -1, &select_, nullptr) != SQLITE_OK ||
        sqlite3_prepare_v2(db_, "DELETE FROM spool WHERE seq = ?1", -1, &remove_, nullptr) !=
            SQLITE_OK)
      Fail("not a spool");
    sqlite3_stmt* total = nullptr;
    if (sqlite3_prepare_v2(db_, "SELECT count(*), coalesce(sum(length(payload)), 0) FROM spool", -1,
                           &total, nullptr) != SQLITE_OK)
      Fail("not a spool");
    if (sqlite3_step(total) == SQLITE_ROW) {
      count_ = static_cast<std::uint64_t>(sqlite3_column_int64(total, 0));
      bytes_ = static_cast<std::uint64_t>(sqlite3_column_int64(total, 1));
    }
    sqlite3_finalize(total);
  } catch (...) {
    sqlite3_finalize(insert_);
    sqlite3_finalize(select_);
    sqlite3_finalize(remove_);
    sqlite3_close(db_);
    throw;
  }
}

Spool::~Spool() {
  sqlite3_finalize(insert_);
  sqlite3_finalize(select_);
  sqlite3_finalize(remove_);
  sqlite3_close(db_);
}

void Spool::Fail(const std::string& what) const {
  throw SpoolError("spool '" + path_ + "': " + what + ": " + sqlite3_errmsg(db_));
}

void Spool::Exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string reason = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw SpoolError("cannot use the spool '" + path_ + "': " + reason);
  }
}

std::int64_t Spool::Append(std::string_view payload) {
  if (max_bytes_ != 0 && (payload.size() > max_bytes_ || bytes_ > max_bytes_ - payload.size()))
    return 0;
  sqlite3_reset(insert_);
  sqlite3_bind_blob64(insert_, 1, payload.data(), payload.size(), SQLITE_TRANSIENT);
  if (sqlite3_step(insert_) != SQLITE_DONE) {
    sqlite3_reset(insert_);
    Fail("cannot append a record");
  }
  sqlite3_reset(insert_);
  ++count_;
  bytes_ += payload.size();
  return sqlite3_last_insert_rowid(db_);
}

std::vector<SpoolRecord> Spool::Peek(std::int64_t after, std::size_t limit) const {
  std::vector<SpoolRecord> out;
  if (limit == 0) return out;
  sqlite3_reset(select_);
  sqlite3_bind_int64(select_, 1, after);
  sqlite3_bind_int64(select_, 2, static_cast<sqlite3_int64>(limit));
  int rc;
  while ((rc = sqlite3_step(select_)) == SQLITE_ROW) {
    SpoolRecord r;
    r.seq = sqlite3_column_int64(select_, 0);
    const void* data = sqlite3_column_blob(select_, 1);
    const int n = sqlite3_column_bytes(select_, 1);
    if (data && n > 0)
      r.payload.assign(static_cast<const char*>(data), static_cast<std::size_t>(n));
    out.push_back(std::move(r));
  }
  sqlite3_reset(select_);
  if (rc != SQLITE_DONE) Fail("cannot read the records");
  return out;
}

bool Spool::Remove(std::int64_t seq) {
  // The size goes down by the record's bytes: read them with the row.
  sqlite3_stmt* size = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT length(payload) FROM spool WHERE seq = ?1", -1, &size,
                         nullptr) != SQLITE_OK)
    Fail("cannot read a record");
  sqlite3_bind_int64(size, 1, seq);
  const bool there = sqlite3_step(size) == SQLITE_ROW;
  const std::uint64_t n = there ? static_cast<std::uint64_t>(sqlite3_column_int64(size, 0)) : 0;
  sqlite3_finalize(size);
  if (!there) return false;
  sqlite3_reset(remove_);
  sqlite3_bind_int64(remove_, 1, seq);
  if (sqlite3_step(remove_) != SQLITE_DONE) {
    sqlite3_reset(remove_);
    Fail("cannot remove an acknowledged record");
  }
  sqlite3_reset(remove_);
  --count_;
  bytes_ -= n;
  return true;
}

std::string RecordLabel(std::string_view json) {
  for (const char* key : {"\"id\":", "\"set\":"}) {
    const std::size_t at = json.find(key);
    if (at == std::string_view::npos) continue;
    std::size_t b = at + std::char_traits<char>::length(key);
    while (b < json.size() && json[b] == ' ') ++b;
    std::size_t e = b;
    if (e < json.size() && json[e] == '"') {
      e = json.find('"', b + 1);
      if (e == std::string_view::npos) continue;
      ++e;
    } else {
      while (e < json.size() && json[e] != ',' && json[e] != '}' && json[e] != ' ') ++e;
    }
    if (e > b)
      return std::string(key + 1, std::char_traits<char>::length(key) - 3) + " " +
             std::string(json.substr(b, e - b));
  }
  std::string head(json.substr(0, 40));
  return "record '" + head + (json.size() > 40 ? "...'" : "'");
}

}  // namespace plant
}  // namespace mcv
