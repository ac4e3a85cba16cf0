#pragma once
// A file a test writes, in a directory of its own: <tmp>/slung-<pid>-<Suite>.<Test>-<n>/<name>.
// The process id keeps two runs apart (ctest -j2 runs tests as separate processes; two
// checkouts share /tmp), the test's name and n keep two tests (or two files of one test)
// apart, and the file keeps its plain name, so an error message quoting it reads as in the
// docs. The directory is removed when the object goes out of scope.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace slung::test {

class TempFile {
 public:
  /// Writes `contents` to <this test's temp directory>/<name>.
  TempFile(std::string_view name, std::string_view contents) : dir_(uniqueDirectory()) {
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / std::string(name)).string();
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << contents;
    if (!out) ADD_FAILURE() << "cannot write " << path_;
  }
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  const std::string& path() const { return path_; }

  /// <tmp>/slung-<pid>-<Suite>.<Test>-<n>, n counting the files made in this process
  /// (parameterised names with '/' flattened to '_').
  static std::filesystem::path uniqueDirectory() {
    static std::atomic<int> made{0};
    std::string test = "no-test";
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
      test = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : test)
      if (c == '/') c = '_';
    return std::filesystem::temp_directory_path() /
           ("slung-" + std::to_string(::getpid()) + "-" + test + "-" + std::to_string(made++));
  }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

}  // namespace slung::test
