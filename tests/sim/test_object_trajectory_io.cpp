// ObjectTrajectory::saveCsv: the CSV on disk, and a clear error where it cannot be written.
#include <deltaarray/sim/object_trajectory.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace object_trajectory_io_test {

deltaarray::ObjectTrajectory twoSamples() {
  deltaarray::ObjectTrajectory traj;
  for (int k = 0; k < 2; ++k) {
    deltaarray::ObjectSample s;
    s.t = 0.05 * k;
    s.position = deltaarray::Vec3(0.1 + 0.01 * k, 0.2, 0.015);
    traj.push_back(s);
  }
  return traj;
}

}  // namespace object_trajectory_io_test

TEST(ObjectTrajectoryIo, SaveCsvWritesWhatWriteCsvWrites) {
  const auto traj = object_trajectory_io_test::twoSamples();
  const std::string path = ::testing::TempDir() + "deltaarray_trajectory.csv";
  traj.saveCsv(path);
  std::ifstream in(path);
  std::stringstream file, expected;
  file << in.rdbuf();
  traj.writeCsv(expected);
  EXPECT_EQ(file.str(), expected.str());
  EXPECT_EQ(file.str().substr(0, 6), "t,x,y,");
  std::remove(path.c_str());
}

TEST(ObjectTrajectoryIo, SaveCsvNamesThePathItCannotWrite) {
  const auto traj = object_trajectory_io_test::twoSamples();
  try {
    traj.saveCsv("/nonexistent-dir/trajectory.csv");
    FAIL() << "expected deltaarray::io_error";
  } catch (const deltaarray::io_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(
        what.rfind("ObjectTrajectory::saveCsv: cannot write /nonexistent-dir/trajectory.csv: ", 0),
        0u)
        << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

#ifdef __linux__
// /dev/full fails every write with ENOSPC, as a full disk does: the error says so.
TEST(ObjectTrajectoryIo, SaveCsvOnAFullDeviceThrows) {
  const auto traj = object_trajectory_io_test::twoSamples();
  try {
    traj.saveCsv("/dev/full");
    FAIL() << "expected deltaarray::io_error";
  } catch (const deltaarray::io_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}
#endif
