#include "rigcal/io/observation_io.h"

#include <gtest/gtest.h>

#include "testing/test_util.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

CameraObservations Sample() {
  CameraObservations cam;
  cam.camera_name = "left";
  cam.width = 752;
  cam.height = 480;
  for (int f = 0; f < 2; ++f) {
    FrameObservations fo;
    fo.frame_id = std::to_string(1403709385487836928LL + f);
    BoardObservation b;
    b.board_id = 1;
    for (int i = 0; i < 3; ++i) {
      CornerObservation c;
      c.corner_id = 4 * i + f;
      c.pixel = Eigen::Vector2d(100.123456789012 + i, 0.1 + 1.0 / 3.0 * f);
      c.point_in_board = Eigen::Vector3d(0.088 * i, 0.1144, 0.0);
      c.sigma_px = 0.0213 + i;
      b.corners.push_back(c);
    }
    fo.result.boards.push_back(b);
    fo.result.status = DetectionStatus::kOk;
    cam.frames.push_back(fo);
  }
  return cam;
}

TEST(ObservationIo, RoundTripIsExact) {
  const CameraObservations cam = Sample();
  const std::string dir = testing::MakeTempDir("observation_io_roundtrip");
  WriteObservationsCsv(dir + "/cam0.csv", cam);
  const auto read = ReadObservationsFolder(dir);
  ASSERT_EQ(read.size(), 1u);
  const CameraObservations& r = read[0];
  EXPECT_EQ(r.camera_name, "left");
  EXPECT_EQ(r.width, 752);
  EXPECT_EQ(r.height, 480);
  ASSERT_EQ(r.frames.size(), 2u);
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(r.frames[f].frame_id, cam.frames[f].frame_id);
    ASSERT_EQ(r.frames[f].result.boards.size(), 1u);
    const auto& a = cam.frames[f].result.boards[0];
    const auto& b = r.frames[f].result.boards[0];
    EXPECT_EQ(b.board_id, 1);
    ASSERT_EQ(a.corners.size(), b.corners.size());
    for (size_t i = 0; i < a.corners.size(); ++i) {
      EXPECT_EQ(a.corners[i].corner_id, b.corners[i].corner_id);
      EXPECT_EQ(a.corners[i].pixel, b.corners[i].pixel);  // bit-exact
      EXPECT_EQ(a.corners[i].point_in_board, b.corners[i].point_in_board);
      EXPECT_EQ(a.corners[i].sigma_px, b.corners[i].sigma_px);
    }
  }
}

TEST(ObservationIo, AcceptsFilesWithoutSigmaOrComments) {
  const auto cam = ParseObservationsCsv(
      "frame,board,corner_id,u,v,x,y,z\n7,0,3,1.5,2.5,0.1,0.2,0\n", "x.csv", "cam3");
  EXPECT_EQ(cam.camera_name, "cam3");
  ASSERT_EQ(cam.frames.size(), 1u);
  EXPECT_EQ(cam.frames[0].result.boards[0].corners[0].sigma_px, kDefaultCornerSigmaPx);
}

TEST(ObservationIo, RejectsBadFilesNamingTheLine) {
  const char* bad[] = {
      "u,v\n",                                                             // header
      "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,3,1.5,2.5,0.1,0.2\n",  // columns
      "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,3,abc,2.5,0.1,0.2,0,0.1\n",
      "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,3,nan,2.5,0.1,0.2,0,0.1\n",
      "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,3,1,2.5,0.1,0.2,0,0\n",  // sigma
      "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,-3,1,2.5,0.1,0.2,0,0.1\n",
      "frame,board,corner_id,u,v,x,y,z,sigma_px\n1,0,3,1,2,0,0,0,0.1\n1,0,3,1,2,0,0,0,0.1\n",  // duplicate
      "",  // empty
  };
  for (const char* text : bad) {
    try {
      ParseObservationsCsv(text, "bad.csv", "cam0");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.csv");
    }
  }
}

TEST(ObservationIo, MissingFolderOrFiles) {
  EXPECT_THROW(ReadObservationsFolder("/nonexistent/rigcal/obs"), InputError);
  EXPECT_THROW(ReadObservationsFolder(testing::MakeTempDir("observation_io_empty")), InputError);
}

}  // namespace
}  // namespace rigcal
