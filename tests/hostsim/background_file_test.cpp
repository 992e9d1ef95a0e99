// The file a thread writes for the run (can.log): every byte in order, through
// buffers far smaller than what is written, and failures named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>

#include "hostsim/sim/background_file.hpp"

namespace sim = ugv::hostsim::sim;

namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path temp_file(const char* name) {
  return std::filesystem::temp_directory_path() / (std::string("ugv_background_file_") + name);
}

}  // namespace

TEST(BackgroundFile, EveryByteInOrderThroughSmallBuffers) {
  const auto path = temp_file("order");
  std::string expected;
  {
    sim::BackgroundFile file(path.string(), 7);
    std::ostream out(&file);
    for (int i = 0; i < 5000; ++i) {
      const std::string line = "(" + std::to_string(i) + ") can0 123#" + std::string(static_cast<size_t>(i % 17), 'A');
      out << line << '\n';
      out.put('x');
      expected += line + "\nx";
    }
    out.flush();
    ASSERT_TRUE(out);
    file.close();
    file.close();  // idempotent
  }
  EXPECT_EQ(read_all(path), expected);
  std::filesystem::remove(path);
}

TEST(BackgroundFile, TheDestructorWritesWhatIsLeft) {
  const auto path = temp_file("destructor");
  {
    sim::BackgroundFile file(path.string());
    std::ostream out(&file);
    out << "short";
  }
  EXPECT_EQ(read_all(path), "short");
  std::filesystem::remove(path);
}

TEST(BackgroundFile, AFileThatCannotBeCreatedIsNamed) {
  const std::string missing = (temp_file("no_such_dir") / "can.log").string();
  try {
    sim::BackgroundFile file(missing);
    ADD_FAILURE() << "opened " << missing;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(BackgroundFile, AFailedWriteIsReportedByClose) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  sim::BackgroundFile file("/dev/full", 16);
  std::ostream out(&file);
  out << std::string(100, 'x');
  EXPECT_THROW(file.close(), std::runtime_error);
}
