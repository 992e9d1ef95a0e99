// can.log written by its own thread: the same lines as bus::CandumpWriter, in
// order, across many chunks, and failures named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hostsim/bus/candump.hpp"
#include "hostsim/sim/can_log_file.hpp"

namespace sim = ugv::hostsim::sim;
namespace can = ugv::can;

namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path temp_file(const char* name) {
  return std::filesystem::temp_directory_path() / (std::string("ugv_can_log_file_") + name);
}

can::CanFrame frame_no(int i) {
  can::CanFrame f;
  f.id = static_cast<uint16_t>((i * 37) & 0x7FF);
  f.dlc = static_cast<uint8_t>(i % 9);
  for (int k = 0; k < f.dlc; ++k) f.data[k] = static_cast<uint8_t>(i + 31 * k);
  return f;
}

}  // namespace

TEST(CanLogFile, TheLinesOfCandumpWriterInOrderAcrossChunks) {
  const auto path = temp_file("order");
  std::ostringstream expected;
  {
    ugv::hostsim::bus::CandumpWriter w(expected, "can0");
    sim::CanLogFile file(path.string(), "can0", 7);
    for (int i = 0; i < 5000; ++i) {
      file.add(int64_t{i} * 123'457, frame_no(i));
      w.write(int64_t{i} * 123'457, frame_no(i));
    }
    file.close();
    file.close();  // idempotent
  }
  EXPECT_EQ(read_all(path), expected.str());
  std::filesystem::remove(path);
}

TEST(CanLogFile, TheDestructorWritesWhatIsLeft) {
  const auto path = temp_file("destructor");
  {
    sim::CanLogFile file(path.string());
    file.add(1'500'000'000, frame_no(4));
  }
  EXPECT_EQ(read_all(path), ugv::hostsim::bus::format_candump_line(1'500'000'000, "can0", frame_no(4)) + "\n");
  std::filesystem::remove(path);
}

// The file an earlier run left is truncated (by the writer thread): nothing of
// it survives past the new lines, with no frame at all or with one.
TEST(CanLogFile, TheLogOfAnEarlierRunIsReplaced) {
  const auto path = temp_file("replaced.log");
  for (int frames = 0; frames <= 1; ++frames) {
    {
      std::ofstream old(path, std::ios::binary);
      old << std::string(100'000, 'x');
    }
    {
      sim::CanLogFile file(path.string());
      if (frames == 1) file.add(2'000'000'000, frame_no(7));
      file.close();
    }
    const std::string expected =
        frames == 0 ? "" : ugv::hostsim::bus::format_candump_line(2'000'000'000, "can0", frame_no(7)) + "\n";
    EXPECT_EQ(read_all(path), expected) << frames << " frames";
  }
  std::filesystem::remove(path);
}

TEST(CanLogFile, AFileThatCannotBeCreatedIsNamed) {
  const std::string missing = (temp_file("no_such_dir") / "can.log").string();
  try {
    sim::CanLogFile file(missing);
    ADD_FAILURE() << "opened " << missing;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(CanLogFile, AFailedWriteIsReported) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  sim::CanLogFile file("/dev/full", "can0", 16);
  // Once the thread has met the failure, the next chunk handed over or close() says so.
  EXPECT_THROW(
      {
        for (int i = 0; i < 100'000; ++i) file.add(i, frame_no(i));
        file.close();
      },
      std::runtime_error);
}
