// The walk for ParaView (sim/io/vtk_export.h, `vwc run --vtk`): VTK reads back what was written.
#include "sim/io/vtk_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/frames.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

TEST(VtkExport, CloudReadsBackWithItsPointsAndLabels) {
  const fs::path dir = TempDir("vtk_cloud");
  // three points, one of each label, and a true surface for each (scenes::SemanticClass)
  const VtkCloud cloud{{{0.5f, -1.25f, 2.0f}, {1e-3f, 0, -7.5f}, {3, 4, 5}}, {0, 1, 2}, {4, 1, 2}};
  WriteCloudVtp(dir / "c.vtp", cloud);
  const VtkCloud back = ReadCloudVtp(dir / "c.vtp");
  EXPECT_EQ(back.points_world, cloud.points_world);  // float points stored as float: exact
  EXPECT_EQ(back.labels, cloud.labels);
  EXPECT_EQ(back.truth, cloud.truth);
}

TEST(VtkExport, ReadingAFileThatIsNotVtpNamesIt) {
  const fs::path dir = TempDir("vtk_bad");
  std::ofstream(dir / "bad.vtp") << "not xml";
  try {
    ReadCloudVtp(dir / "bad.vtp");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.vtp"), std::string::npos) << e.what();
  }
}

// The device at (1, 2, 1.2) facing +y (the identity device rotation, core/frames.h): a camera
// point 2 m along the optical axis (z_C = -z_D) lies 2 m below the device in the world.
TEST(VtkExport, WorldPointsFollowThePose) {
  core::SensorFrame f;
  f.T_world_device.topRightCorner<3, 1>() = Eigen::Vector3d(1, 2, 1.2);
  f.points = {{0, 0, 2, 1}, {1, 0, 0, 1}};
  const std::vector<Eigen::Vector3f> w = WorldPoints(f);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_TRUE(w[0].isApprox(Eigen::Vector3f(1, 2, -0.8f)));  // z: 1.2 - 2
  EXPECT_TRUE(w[1].isApprox(Eigen::Vector3f(1, 1, 1.2f)));   // x_C = -y_D: y 2 - 1
}

// `vwc run --vtk` on a scene: one cloud per frame with the frame's labels, the scene, the .pvd.
TEST(VtkExport, RunWritesTheWalkForParaView) {
  const fs::path dir = TempDir("vtk_run");
  const Result r = RunVwc("run corridor --frames 2 --vtk --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string pvd = ReadAll(dir / "out" / "walk.pvd");
  for (const char* file : {"vtk/cloud_0000.vtp", "vtk/cloud_0001.vtp", "vtk/scene.vtp"})
    EXPECT_NE(pvd.find(file), std::string::npos) << file;
  EXPECT_NE(pvd.find("part=\"1\" file=\"vtk/scene.vtp\""), std::string::npos);
  for (int i = 0; i < 2; ++i) {
    const auto frame =
        nlohmann::json::parse(ReadAll(dir / "out" / ("frame_000" + std::to_string(i) + ".json")));
    const VtkCloud cloud =
        ReadCloudVtp(dir / "out" / "vtk" / ("cloud_000" + std::to_string(i) + ".vtp"));
    EXPECT_EQ(cloud.labels, frame["labels"].get<std::vector<std::uint8_t>>()) << i;
    EXPECT_EQ(cloud.points_world.size(), frame["points"].get<std::size_t>()) << i;
    EXPECT_EQ(cloud.truth.size(), cloud.labels.size()) << i;  // a scene knows its surfaces
  }
  EXPECT_GT(fs::file_size(dir / "out" / "vtk" / "scene.vtp"), 1000u);  // walls and floor
}

}  // namespace
}  // namespace vwc::sim
