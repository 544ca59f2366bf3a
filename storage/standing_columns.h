#ifndef SEMAP_STORAGE_STANDING_COLUMNS_H_
#define SEMAP_STORAGE_STANDING_COLUMNS_H_

#include <cstdint>

#include "core/geometry/standing.h"
#include "storage/statement.h"

namespace semap::storage {

// A Standing in four columns (schema version 12), in this order: support (-1: not known,
// else the Support's number), support_m, bottom_m and top_m.
inline Statement& BindStanding(Statement& statement, int first, const Standing& standing) {
  return statement.Bind(first, standing.known ? static_cast<int64_t>(standing.support) : int64_t{-1})
      .Bind(first + 1, static_cast<double>(standing.support_height_m))
      .Bind(first + 2, static_cast<double>(standing.bottom_m))
      .Bind(first + 3, static_cast<double>(standing.top_m));
}

inline Standing StandingFromRow(const Statement& row, int first) {
  Standing standing;
  const int64_t support = row.ColumnInt(first);
  if (support < 0 || support > static_cast<int64_t>(Support::kSurface)) return standing;
  standing.known = true;
  standing.support = static_cast<Support>(support);
  standing.support_height_m = static_cast<float>(row.ColumnDouble(first + 1));
  standing.bottom_m = static_cast<float>(row.ColumnDouble(first + 2));
  standing.top_m = static_cast<float>(row.ColumnDouble(first + 3));
  return standing;
}

}  // namespace semap::storage

#endif  // SEMAP_STORAGE_STANDING_COLUMNS_H_
