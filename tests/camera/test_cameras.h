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

// A 1920x1080 machine-vision lens with OpenCV's default 5 coefficients.
inline Camera Radtan5Camera() {
  return Camera{CameraModelId::kPinholeRadtan5,
                1920,
                1080,
                {1410.0, 1408.5, 962.3, 541.7, -0.31, 0.14, 2e-4, -3e-4, -0.035}};
}

// A strongly distorted 1920x1080 lens in OpenCV's rational model (the image
// corner sees a ray 54 degrees off axis, at 0.70 of its pinhole radius).
inline Camera RationalCamera() {
  return Camera{CameraModelId::kPinholeRational,
                1920,
                1080,
                {1150.0, 1149.0, 958.4, 543.1, 0.9, 0.25, 1.5e-4, -2.5e-4, 0.004, 1.25, 0.45,
                 0.03}};
}

// Mei's omni model with radtan distortion (xi > 1 exercises the 1/xi cone).
inline Camera OmniRadtanCamera() {
  return Camera{CameraModelId::kOmniRadtan,
                752,
                480,
                {720.0, 719.0, 371.5, 243.2, 1.15, -0.22, 0.06, 3e-4, -2e-4}};
}

inline Camera OmniCamera() {
  return Camera{CameraModelId::kOmni, 640, 480, {560.0, 561.0, 322.0, 238.5, 0.8}};
}

// Double sphere, a 200-degree lens of the kind of the TUM VI dataset's
// (1024x1024 here): 100 degrees off axis lands 490 px from the centre, inside
// the image; the image corners lie outside the image circle.
inline Camera DoubleSphereFisheyeCamera() {
  return Camera{CameraModelId::kDoubleSphere,
                1024,
                1024,
                {235.0, 235.2, 511.2, 513.6, -0.18, 0.59}};
}

// Extended unified, the same kind of 200-degree lens (100 degrees at 455 px).
inline Camera EucmFisheyeCamera() {
  return Camera{CameraModelId::kExtendedUnified,
                1024,
                1024,
                {270.0, 270.2, 510.8, 512.9, 0.635, 1.04}};
}

}  // namespace rigcal::testing
