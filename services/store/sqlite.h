// A thin RAII layer over SQLite's C API (Debian's libsqlite3): a connection, prepared statements
// with typed binds and columns, and a transaction guard that rolls back unless committed. Every
// failure throws StoreError with SQLite's own message and the statement that failed.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace arl::store {

class StoreError : public std::runtime_error {
 public:
  StoreError(const std::string& what, int code) : std::runtime_error(what), code_(code) {}
  // SQLite's primary result code (SQLITE_FULL, SQLITE_BUSY, SQLITE_CORRUPT, ...), 0 if none.
  int code() const { return code_; }

 private:
  int code_;
};

class Database;

class Statement {
 public:
  Statement(Database& db, const std::string& sql);
  Statement(Statement&&) = default;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, const std::string& value);  // TEXT
  Statement& bindBlob(int index, const std::string& bytes);
  Statement& bindNull(int index);

  // Steps once: true while a row is available.
  bool step();
  // Steps until done (for statements that return no rows).
  void run();
  void reset();

  std::int64_t integer(int column) const;
  double real(int column) const;
  std::string text(int column) const;  // TEXT or BLOB bytes
  bool isNull(int column) const;

 private:
  struct Finalizer {
    void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
  };
  Database* db_;
  std::string sql_;
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
};

class Database {
 public:
  // Opens (creating if asked) the file at `path`; `busy_ms` is how long a write waits for
  // another connection's lock before failing with SQLITE_BUSY.
  Database(const std::string& path, bool create, int busy_ms);

  void exec(const std::string& sql);
  sqlite3* raw() const { return db_.get(); }
  const std::string& path() const { return path_; }
  // Throws StoreError for `code` unless it is SQLITE_OK / ROW / DONE.
  void check(int code, const std::string& what) const;

 private:
  struct Closer {
    void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
  };
  std::string path_;
  std::unique_ptr<sqlite3, Closer> db_;
};

// BEGIN IMMEDIATE (the write lock is taken at once, so a busy store fails here and not at
// commit); rolls back in the destructor unless commit() succeeded.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace arl::store
