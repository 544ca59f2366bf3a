#ifndef SEMAP_TESTS_SUPPORT_TEMP_DIR_H_
#define SEMAP_TESTS_SUPPORT_TEMP_DIR_H_

#include <string>

namespace semap::testing {

// A fresh directory under $TMPDIR, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

std::string ReadFileBytes(const std::string& path);
void WriteFileBytes(const std::string& path, const std::string& bytes);

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_TEMP_DIR_H_
