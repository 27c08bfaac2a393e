#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "walktune/anim/bone_basis.h"
#include "walktune/error.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

BasisMode ParseMode(const std::string& name, size_t joint) {
  static const char* kNames[] = {"QUATERNION", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  for (int i = 0; i < 7; ++i)
    if (name == kNames[i]) return BasisMode(i);
  throw Error("bone_basis: rotation mode '" + name + "' of joint " + std::to_string(joint) +
              " is not QUATERNION or a Blender Euler mode (XYZ, XZY, YXZ, YZX, ZXY, ZYX)");
}

py::array_t<float> BoneBasis(py::array_t<double, py::array::c_style | py::array::forcecast> rotations,
                              py::array_t<double, py::array::c_style | py::array::forcecast> to_bone,
                              const std::vector<std::string>& modes) {
  if (rotations.ndim() != 3 || rotations.shape(2) != 4)
    throw Error("bone_basis: rotations must be (frames, joints, 4) quaternions w, x, y, z");
  const int frames = int(rotations.shape(0)), joints = int(rotations.shape(1));
  if (to_bone.ndim() != 3 || to_bone.shape(0) != joints || to_bone.shape(1) != 3 || to_bone.shape(2) != 3)
    throw Error("bone_basis: to_bone must be (joints, 3, 3) with one matrix per joint");
  if (int(modes.size()) != joints) throw Error("bone_basis: need one rotation mode per joint");

  std::vector<Eigen::Matrix3d> matrices(static_cast<size_t>(joints));
  const double* t = to_bone.data();
  for (int j = 0; j < joints; ++j)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) matrices[size_t(j)](a, b) = t[j * 9 + a * 3 + b];
  std::vector<BasisMode> parsed(static_cast<size_t>(joints));
  for (size_t j = 0; j < modes.size(); ++j) parsed[j] = ParseMode(modes[j], j);

  py::array_t<float> out({frames, joints, 4});
  BoneBasisJob job;
  job.rotations_wxyz = rotations.data();
  job.frame_count = frames;
  job.joint_count = joints;
  job.to_bone = matrices.data();
  job.modes = parsed.data();
  job.out = out.mutable_data();
  {
    py::gil_scoped_release release;
    job.Run();
  }
  return out;
}

}  // namespace

void BindBoneBasis(py::module_& m) {
  m.def("bone_basis", &BoneBasis, py::arg("rotations"), py::arg("to_bone"), py::arg("modes"),
        "Pose-bone basis rotations (frames, joints, 4) float32 from local pose rotations: quaternions w, x, y, z "
        "made continuous over frames, or Euler x, y, z radians (4th value 0) unwrapped over frames; "
        "to_bone[j] = bone rest orientation^T * joint world rest rotation; modes per joint: QUATERNION "
        "or a Blender Euler mode.");
}

}  // namespace walktune::python
