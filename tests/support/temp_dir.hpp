#pragma once
// A fresh folder under /tmp per test, removed afterwards (short paths: UNIX
// socket addresses are limited to 107 bytes).
#include <cstdlib>
#include <filesystem>
#include <string>

namespace ovicut::test {

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/ovsvc-XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    path_ = d ? d : "/tmp";
  }
  ~TempDir() {
    std::error_code ec;
    if (path_ != "/tmp") std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return path_ + "/" + name; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ovicut::test
