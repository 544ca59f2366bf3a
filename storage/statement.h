#ifndef SEMAP_STORAGE_STATEMENT_H_
#define SEMAP_STORAGE_STATEMENT_H_

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/status/statusor.h"

struct sqlite3;
struct sqlite3_stmt;

namespace semap::storage {

class WriteFaults;

// A prepared SQLite statement, finalised on destruction. Bind indices start at 1, column
// indices at 0, as in SQLite itself.
class Statement {
 public:
  // `faults`, if given, is asked before each step of a statement that writes.
  Statement(sqlite3* db, sqlite3_stmt* stmt, WriteFaults* faults = nullptr) : db_(db), stmt_(stmt), faults_(faults) {}
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Makes the statement ready to run again with new bindings.
  Statement& Reset();

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, absl::string_view text);
  Statement& BindBlob(int index, std::span<const uint8_t> bytes);

  // Advances: true if a row is ready, false when done.
  absl::StatusOr<bool> Step();
  // Runs to completion, for statements that return no rows.
  absl::Status Run();

  int64_t ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  std::string ColumnText(int column) const;
  std::span<const uint8_t> ColumnBlob(int column) const;

 private:
  absl::Status bind_status_;
  sqlite3* db_;
  sqlite3_stmt* stmt_;
  WriteFaults* faults_;
};

// Steps a prepared, bound statement to its end, handing each row to `row`.
absl::Status EachRow(Statement& statement, const std::function<absl::Status()>& row);

// Maps an SQLite result code to the status a caller should see.
absl::Status SqliteError(sqlite3* db, int code, absl::string_view context);

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_STATEMENT_H_
