#include "services/store/sqlite.h"

namespace arl::store {

Database::Database(const std::string& path, bool create, int busy_ms) : path_(path) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  db_.reset(db);
  if (rc != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    throw StoreError("cannot open the store " + path + ": " + msg, rc & 0xff);
  }
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, busy_ms);
}

void Database::check(int code, const std::string& what) const {
  if (code == SQLITE_OK || code == SQLITE_ROW || code == SQLITE_DONE) return;
  std::string msg = sqlite3_errmsg(db_.get());
  const int primary = code & 0xff;
  if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) {
    msg += " (the store is locked by another process or connection)";
  } else if (primary == SQLITE_FULL) {
    msg += " (the disk or the store's size limit is full)";
  } else if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) {
    msg += " (the file is corrupt or not an ARL store)";
  }
  throw StoreError("store " + path_ + ": " + what + ": " + msg, primary);
}

void Database::exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &err);
  if (err) sqlite3_free(err);
  check(rc, sql.substr(0, 60));
}

Statement::Statement(Database& db, const std::string& sql) : db_(&db), sql_(sql) {
  sqlite3_stmt* s = nullptr;
  const int rc = sqlite3_prepare_v2(db.raw(), sql.c_str(), -1, &s, nullptr);
  stmt_.reset(s);
  db.check(rc, "prepare " + sql.substr(0, 60));
}

Statement& Statement::bind(int index, std::int64_t value) {
  db_->check(sqlite3_bind_int64(stmt_.get(), index, value), "bind");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  db_->check(sqlite3_bind_double(stmt_.get(), index, value), "bind");
  return *this;
}
Statement& Statement::bind(int index, const std::string& value) {
  db_->check(sqlite3_bind_text(stmt_.get(), index, value.data(), static_cast<int>(value.size()),
                               SQLITE_TRANSIENT),
             "bind");
  return *this;
}
Statement& Statement::bindBlob(int index, const std::string& bytes) {
  db_->check(sqlite3_bind_blob(stmt_.get(), index, bytes.data(), static_cast<int>(bytes.size()),
                               SQLITE_TRANSIENT),
             "bind");
  return *this;
}
Statement& Statement::bindNull(int index) {
  db_->check(sqlite3_bind_null(stmt_.get(), index), "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const int primary = rc & 0xff;
  sqlite3_reset(stmt_.get());
  db_->check(primary == SQLITE_OK ? SQLITE_ERROR : rc, sql_.substr(0, 60));
  return false;
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
}

std::int64_t Statement::integer(int column) const {
  return sqlite3_column_int64(stmt_.get(), column);
}
double Statement::real(int column) const { return sqlite3_column_double(stmt_.get(), column); }
std::string Statement::text(int column) const {
  const void* p = sqlite3_column_blob(stmt_.get(), column);
  const int n = sqlite3_column_bytes(stmt_.get(), column);
  return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n)) : std::string();
}
bool Statement::isNull(int column) const {
  return sqlite3_column_type(stmt_.get(), column) == SQLITE_NULL;
}

Transaction::Transaction(Database& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.raw(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace arl::store
