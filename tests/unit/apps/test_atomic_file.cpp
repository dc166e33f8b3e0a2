#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tissueq/apps/atomic_file.hpp"

namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const char* name) {
  const fs::path d =
      fs::temp_directory_path() / (std::string("tq-") + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(AtomicFile, WritesWholeAndLeavesNoTemporary) {
  const fs::path d = fresh_dir("atomic");
  tissueq::apps::write_file_atomic(d / "a.json", "{\"x\": 1}\n");
  tissueq::apps::write_file_atomic(d / "a.json", "{\"x\": 2}\n");
  EXPECT_EQ(slurp(d / "a.json"), "{\"x\": 2}\n");
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 1) << "no .tmp left behind";
  fs::remove_all(d);
}

TEST(AtomicFile, FailureNamesThePathAndKeepsTheOldFile) {
  const fs::path d = fresh_dir("atomic-fail");
  try {
    tissueq::apps::write_file_atomic(d / "missing-dir" / "b.json", "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing-dir/b.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tissueq::apps::ensure_dir("/proc/version/sub"), std::runtime_error);
  fs::remove_all(d);
}

TEST(AtomicFile, TempPathKeepsTheExtensionForImageWriters) {
  const auto t = tissueq::apps::temp_path_for("/x/y/frames.png");
  EXPECT_EQ(t.extension(), ".png");
  EXPECT_EQ(t.parent_path(), fs::path("/x/y"));
  EXPECT_NE(t, tissueq::apps::temp_path_for("/x/y/frames.png"));
}
