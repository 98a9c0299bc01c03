// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The store-and-forward spool of the plant link (mcvmqttsink): the records
// not yet acknowledged by the broker, in the order they were made, in an
// SQLite database that survives a restart of the process.
//
// A record is appended when it is made and removed only when the broker has
// acknowledged it, so that whatever happens between the two (an outage, a
// crash, a restart) it is still there and is sent again: delivery is
// at-least-once, a repeat carries the same bytes. Records are numbered by
// an increasing sequence number that is never reused (SQLite
// AUTOINCREMENT), so "in order" is "by sequence number", across restarts.
//
// The size is the sum of the records' bytes (not the database file's size,
// which adds SQLite's pages and indices). When a record does not fit under
// max_bytes it is refused: the newest record is the one dropped, the spool's
// content is never touched but by an acknowledgement. What reaches the
// broker after an outage longer than the spool holds is therefore the
// unbroken run of records from the outage's start, then a gap, then the
// records after the spool had room again.
//
// Not thread-safe: one owner, or the owner's lock around every call.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace mcv {
namespace plant {

class SpoolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SpoolRecord {
  std::int64_t seq = 0;  // > 0, increasing in the order of Append
  std::string payload;
};

class Spool {
 public:
  // Opens the spool database at path, creating it (and not its folder) when
  // it does not exist. max_bytes = 0: no limit. Throws SpoolError naming the
  // path and SQLite's reason when the file cannot be opened or created, or
  // is not a spool.
  Spool(const std::string& path, std::uint64_t max_bytes);
  ~Spool();
  Spool(const Spool&) = delete;
  Spool& operator=(const Spool&) = delete;

  // Appends payload; returns its sequence number, or 0 when it does not fit
  // under max_bytes and was dropped (nothing stored). Throws SpoolError when
  // SQLite cannot write (a full disk).
  std::int64_t Append(std::string_view payload);

  // Up to limit records with seq > after, oldest first.
  std::vector<SpoolRecord> Peek(std::int64_t after, std::size_t limit) const;

  // Removes record seq (acknowledged); false when it is not there (already
  // removed: a repeated acknowledgement).
  bool Remove(std::int64_t seq);

  std::uint64_t Count() const { return count_; }
  std::uint64_t Bytes() const { return bytes_; }
  std::uint64_t MaxBytes() const { return max_bytes_; }
  const std::string& Path() const { return path_; }

 private:
  void Exec(const char* sql);
  [[noreturn]] void Fail(const std::string& what) const;

  std::string path_;
  std::uint64_t max_bytes_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  sqlite3_stmt* select_ = nullptr;
  sqlite3_stmt* remove_ = nullptr;
  std::uint64_t count_ = 0;
  std::uint64_t bytes_ = 0;
};

// A short name for a record in messages: its "id" when it has one, else its
// "set", else its first bytes (a record is one JSON object).
std::string RecordLabel(std::string_view json);

}  // namespace plant
}  // namespace mcv
