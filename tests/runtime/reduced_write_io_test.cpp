// `tables train` rewrites its table through the output layer (runtime/reduced/reduced_transient_io.cpp,
// common/atomic_file.h): a fresh temporary renamed onto the table, never through a symlink (issue 27 item 2).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/errors.h"
#include "common/h5.h"
#include "runtime/reduced/reduced_transient_data.h"

using namespace vasotone;
namespace fs = std::filesystem;

TEST_CASE("tables train output: the table is replaced whole, a symlink to it is refused", "[runtime][io]") {
  const auto dir = fs::temp_directory_path() / ("vasotone_reduced_write_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path table = dir / "t.h5";
  fs::copy_file(std::string(VASOTONE_SOURCE_DIR) + "/tables/default.h5", table);
  fs::create_symlink(table, dir / "link.h5");
  const auto size_before = fs::file_size(table);
  CHECK_THROWS_AS(write_reduced((dir / "link.h5").string(), {}), IoError);
  CHECK(fs::is_symlink(dir / "link.h5"));
  CHECK(fs::file_size(table) == size_before);  // the target untouched
  write_reduced(table.string(), {});
  {
    const h5::QuietErrors quiet;
    const h5::File f = h5::File::open(table.string(), h5::File::Mode::read, {});
    CHECK(f.exists("/reduced"));
  }
  int left = 0;
  for (const auto& e : fs::directory_iterator(dir))
    left += e.path().filename().string().find(".partial") != std::string::npos;
  CHECK(left == 0);
  fs::remove_all(dir);
}
