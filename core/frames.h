// The coordinate frames of the Virtual White Cane, written down once (§4.2.3, Fig. 4.6-4.8).
//
//   C  depth camera   x right, y down, z forward along the optical axis, metres, in the sensor's
//                     native image (224 columns x 172 rows on the Phab 2 Pro). Points arrive here.
//   D  device         Tango's "Right Hand Android": x right, y up (towards the top edge of the
//                     phone), z out of the screen towards the user, with the phone in its natural
//                     portrait orientation. The depth camera sits on the back and looks along -z_D.
//   W  start of service (the simulator's world): gravity aligned, x and y horizontal, z up,
//                     metres. The walkable floor of a scene is z = 0. Device poses are T_world_device.
//   G  OpenGL world (§3.3.1, Fig. 4.8): x right, y up, z towards the viewer; G = (x_W, z_W, -y_W).
//                     The Conservative Polar Histogram works in G translated to the device.
//
// Transforms (column vectors, p_A = T_A_B * p_B):
//   T_device_camera   fixed by the mounting: x_C = -y_D, y_C = -x_D, z_C = -z_D. Held in portrait
//                     the native image is on its side (x_C points down, y_C points left), which is
//                     why the display rotation turns it 90 degrees clockwise (§4.4.1).
//   T_world_device    the device pose from motion tracking.
//   R_gl_world        the constant axis swap above.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vwc::core {

// R_device_camera: columns are the camera axes expressed in the device frame.
inline Eigen::Matrix3d RotationDeviceCamera() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // x_C = -y_D
  R.col(1) = Eigen::Vector3d(-1, 0, 0);  // y_C = -x_D
  R.col(2) = Eigen::Vector3d(0, 0, -1);  // z_C = -z_D
  return R;
}

// R_gl_world: OpenGL world axes from the z-up start-of-service world.
inline Eigen::Matrix3d RotationGlWorld() {
  Eigen::Matrix3d R;
  R << 1, 0, 0,  //
      0, 0, 1,   //
      0, -1, 0;
  return R;
}

// How the native sensor image is turned for display (Tango's display rotation, §4.3.4 RotateMat):
// the clockwise rotation that makes image rows horizontal for a device held upright.
enum class DisplayRotation { kRot0 = 0, kRot90 = 90, kRot180 = 180, kRot270 = 270 };

}  // namespace vwc::core
