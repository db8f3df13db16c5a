// Reference cameras shared by the camera tests.
#pragma once

#include "rigcal/camera/camera.h"

namespace rigcal::testing {

// EuRoC MAV cam0 (Kalibr camchain of the dataset): 752x480 pinhole-radtan.
inline Camera EurocRadtanCamera() {
  return Camera{
      CameraModelId::kPinholeRadtan,
      752,
      480,
      {458.654, 457.296, 367.215, 248.375, -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}};
}

// A wide-angle equidistant camera whose whole 752x480 image lies inside the
// front hemisphere (corner ray about 78 degrees off axis).
inline Camera WideEquidistantCamera() {
  return Camera{CameraModelId::kPinholeEquidistant,
                752,
                480,
                {330.0, 329.5, 376.2, 240.7, -0.01, 0.003, -0.0005, 0.00003}};
}

// TUM VI cam0 (512x512 pinhole-equi, about 190 degrees field of view): the
// image corners lie outside the image of the front hemisphere.
inline Camera TumViEquidistantCamera() {
  return Camera{CameraModelId::kPinholeEquidistant,
                512,
                512,
                {190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504,
                 0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202,
                 0.00020293673591811182}};
}

}  // namespace rigcal::testing
