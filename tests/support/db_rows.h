#pragma once
// Reads a study or batch database as an analyst would (a second, read-only connection),
// or changes it behind the writer's back (a test faking what a crash leaves).
#include <sqlite3.h>

#include <string>
#include <vector>

namespace scs::test {

// Every row of `sql` on the database at `path` opened with `flags`, columns joined by '|'
// (NULL as "NULL"); empty when the database cannot be opened or the query fails.
inline std::vector<std::string> db_query(const std::string& path, const std::string& sql,
                                         int flags) {
  sqlite3* raw = nullptr;
  std::vector<std::string> out;
  if (sqlite3_open_v2(path.c_str(), &raw, flags, nullptr) != SQLITE_OK) {
    sqlite3_close(raw);
    return out;
  }
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(raw, sql.c_str(), -1, &s, nullptr) == SQLITE_OK) {
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::string row;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        const unsigned char* t = sqlite3_column_text(s, i);
        row += (i > 0 ? "|" : "") +
               std::string(t != nullptr ? reinterpret_cast<const char*>(t) : "NULL");
      }
      out.push_back(row);
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(raw);
  return out;
}

inline std::vector<std::string> db_rows(const std::string& path, const std::string& sql) {
  return db_query(path, sql, SQLITE_OPEN_READONLY);
}

// Runs a statement that writes (DELETE, UPDATE) and returns its rows, if any.
inline std::vector<std::string> db_exec(const std::string& path, const std::string& sql) {
  return db_query(path, sql, SQLITE_OPEN_READWRITE);
}

}  // namespace scs::test
