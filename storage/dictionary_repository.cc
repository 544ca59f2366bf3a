#include "storage/dictionary_repository.h"

#include <bit>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace semap::storage {

static_assert(std::endian::native == std::endian::little, "word blobs are little-endian float32");

absl::Status DictionaryRepository::Save(absl::string_view site_id, const OnlineDictionary& dictionary) {
  const std::string type = DescriptorTypeName(dictionary.options().type);
  return db_.WriteTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> find =
        db_.Prepare("SELECT dictionary_id, threshold FROM dictionaries WHERE site_id = ? AND descriptor_type = ?");
    if (!find.ok()) return find.status();
    find->Bind(1, site_id).Bind(2, type);
    absl::StatusOr<bool> found = find->Step();
    if (!found.ok()) return found.status();
    int64_t id = 0;
    if (*found) {
      id = find->ColumnInt(0);
      if (find->ColumnDouble(1) != dictionary.options().threshold) {
        return absl::FailedPreconditionError(absl::StrCat("site '", site_id, "' stores its ", type,
                                                          " dictionary with threshold ", find->ColumnDouble(1), ", not ",
                                                          dictionary.options().threshold));
      }
    } else {
      absl::StatusOr<Statement> insert =
          db_.Prepare("INSERT INTO dictionaries (site_id, descriptor_type, threshold) VALUES (?, ?, ?)");
      if (!insert.ok()) return insert.status();
      if (absl::Status s = insert->Bind(1, site_id).Bind(2, type).Bind(3, dictionary.options().threshold).Run(); !s.ok()) {
        return s;
      }
      id = db_.LastInsertRowId();
    }
    absl::StatusOr<Statement> word =
        db_.Prepare("INSERT OR IGNORE INTO words (dictionary_id, word_id, descriptor) VALUES (?, ?, ?)");
    if (!word.ok()) return word.status();
    for (auto w = static_cast<std::size_t>(dictionary.first_unstored()); w < dictionary.size(); ++w) {
      const std::vector<float>& values = dictionary.word(static_cast<int32_t>(w));
      const auto* bytes = reinterpret_cast<const uint8_t*>(values.data());
      absl::Status s = word->Reset()
                           .Bind(1, id)
                           .Bind(2, static_cast<int64_t>(w))
                           .BindBlob(3, {bytes, values.size() * sizeof(float)})
                           .Run();
      if (!s.ok()) return s;
    }
    return absl::OkStatus();
  });
}

absl::StatusOr<std::vector<OnlineDictionary>> DictionaryRepository::Load(absl::string_view site_id) {
  std::vector<OnlineDictionary> dictionaries;
  absl::Status status = db_.ReadTransaction([&]() -> absl::Status {
    absl::StatusOr<Statement> list = db_.Prepare(
        "SELECT dictionary_id, descriptor_type, threshold FROM dictionaries WHERE site_id = ? ORDER BY descriptor_type");
    if (!list.ok()) return list.status();
    list->Bind(1, site_id);
    std::vector<std::pair<int64_t, OnlineDictionary>> found;
    for (;;) {
      absl::StatusOr<bool> row = list->Step();
      if (!row.ok()) return row.status();
      if (!*row) break;
      const std::string type_name = list->ColumnText(1);
      std::optional<DescriptorType> type = ParseDescriptorType(type_name);
      if (!type) return absl::DataLossError(absl::StrCat("site '", site_id, "' stores a dictionary of unknown type '", type_name, "'"));
      found.emplace_back(list->ColumnInt(0), OnlineDictionary({*type, list->ColumnDouble(2)}));
    }
    absl::StatusOr<Statement> words =
        db_.Prepare("SELECT word_id, descriptor FROM words WHERE dictionary_id = ? ORDER BY word_id");
    if (!words.ok()) return words.status();
    for (auto& [id, dictionary] : found) {
      words->Reset().Bind(1, id);
      for (;;) {
        absl::StatusOr<bool> row = words->Step();
        if (!row.ok()) return row.status();
        if (!*row) break;
        std::span<const uint8_t> blob = words->ColumnBlob(1);
        const std::string name = DescriptorTypeName(dictionary.options().type);
        if (blob.empty() || blob.size() % sizeof(float) != 0) {
          return absl::DataLossError(absl::StrCat("word ", words->ColumnInt(0), " of site '", site_id, "''s ", name,
                                                  " dictionary has ", blob.size(), " bytes, not a whole number of floats"));
        }
        std::vector<float> values(blob.size() / sizeof(float));
        std::memcpy(values.data(), blob.data(), blob.size());
        absl::Status restored = dictionary.Restore(static_cast<int32_t>(words->ColumnInt(0)), std::move(values));
        if (!restored.ok()) return absl::DataLossError(absl::StrCat("site '", site_id, "': ", restored.message()));
      }
      dictionaries.push_back(std::move(dictionary));
    }
    return absl::OkStatus();
  });
  if (!status.ok()) return status;
  return dictionaries;
}

}  // namespace semap::storage
