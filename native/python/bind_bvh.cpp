// BVH files: walktune::bvh::RawClip and the reader/writer, as walktune._native.RawClip,
// read_bvh, parse_bvh, write_bvh and format_bvh.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "walktune/bvh/bvh_reader.h"
#include "walktune/bvh/bvh_writer.h"
#include "walktune/bvh/raw_clip.h"
#include "walktune/bvh/raw_clip_validate.h"
#include "walktune/skeleton/clip_import.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

using bvh::Channel;
using bvh::RawClip;

const char* ChannelName(Channel c) {
  switch (c) {
    case Channel::kXposition:
      return "Xposition";
    case Channel::kYposition:
      return "Yposition";
    case Channel::kZposition:
      return "Zposition";
    case Channel::kXrotation:
      return "Xrotation";
    case Channel::kYrotation:
      return "Yrotation";
    case Channel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

// Accepts str and os.PathLike, as Python's own file functions do.
std::string FsPath(const py::object& path) {
  py::object text = py::module_::import("os").attr("fspath")(path);
  if (!py::isinstance<py::str>(text)) throw py::type_error("path must be a str or os.PathLike of str");
  return text.cast<std::string>();
}

// A (J,3) array of one Vector3d member of every joint; joints are not contiguous, so this copies.
template <typename Get>
py::array_t<double> JointVectors(const RawClip& clip, Get get) {
  py::array_t<double> out({py::ssize_t(clip.joints.size()), py::ssize_t(3)});
  auto view = out.mutable_unchecked<2>();
  for (size_t j = 0; j < clip.joints.size(); ++j) {
    const Eigen::Vector3d& v = get(clip.joints[j]);
    for (int k = 0; k < 3; ++k) view(py::ssize_t(j), k) = v[k];
  }
  return out;
}

// The motion values as a read-only (F,C) view that keeps the clip alive; large clips are not copied.
py::array_t<double> ValuesView(const py::object& self) {
  const RawClip& clip = self.cast<const RawClip&>();
  const py::ssize_t rows = clip.frame_count;
  const py::ssize_t cols = clip.channel_count;
  if (clip.values.size() != size_t(rows) * size_t(cols)) {
    throw walktune::Error(clip.source, 0,
                          "RawClip holds " + std::to_string(clip.values.size()) +
                              " motion values but frame_count * channel_count is " +
                              std::to_string(size_t(rows) * size_t(cols)));
  }
  py::array_t<double> out({rows, cols}, {cols * py::ssize_t(sizeof(double)), py::ssize_t(sizeof(double))},
                          clip.values.data(), self);
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

void CheckShape(const Array& a, py::ssize_t rows, py::ssize_t cols, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    throw py::value_error(std::string("RawClip.replaced: ") + what + " must be a (" + std::to_string(rows) +
                          ", " + std::to_string(cols) + ") array");
}

// A copy of the clip with new offsets, end sites, motion values (any number of frames) or frame time,
// with the same joints and channels, checked as a clip the BVH writer can write: tools and tests
// re-express a file's units, axes or rest pose with it.
std::shared_ptr<RawClip> Replaced(const RawClip& clip, const std::optional<Array>& offsets,
                                  const std::optional<Array>& end_sites, const std::optional<Array>& values,
                                  std::optional<double> frame_time) {
  auto out = std::make_shared<RawClip>(clip);
  const py::ssize_t n = py::ssize_t(clip.joints.size());
  if (offsets) {
    CheckShape(*offsets, n, 3, "offsets");
    auto v = offsets->unchecked<2>();
    for (py::ssize_t j = 0; j < n; ++j) out->joints[size_t(j)].offset = {v(j, 0), v(j, 1), v(j, 2)};
  }
  if (end_sites) {
    CheckShape(*end_sites, n, 3, "end_sites");
    auto v = end_sites->unchecked<2>();
    for (py::ssize_t j = 0; j < n; ++j) out->joints[size_t(j)].end_site = {v(j, 0), v(j, 1), v(j, 2)};
  }
  if (values) {
    CheckShape(*values, values->ndim() == 2 ? values->shape(0) : 0, clip.channel_count, "values");
    out->frame_count = int(values->shape(0));
    out->values.assign(values->data(), values->data() + values->size());
  }
  if (frame_time) out->frame_time = *frame_time;
  bvh::ValidateRawClip(*out);
  return out;
}

}  // namespace

void BindBvh(py::module_& m) {
  py::class_<RawClip, std::shared_ptr<RawClip>>(
      m, "RawClip",
      "A BVH clip exactly as written in the file: hierarchy, offsets and channels in file units and "
      "axes, and the motion values. Read-only; import_clip() turns it into a Clip in metres, Z up.")
      .def_property_readonly("source", [](const RawClip& c) { return c.source; })
      .def_property_readonly("joint_count", [](const RawClip& c) { return int(c.joints.size()); })
      .def_property_readonly("joint_names",
                             [](const RawClip& c) {
                               std::vector<std::string> out;
                               out.reserve(c.joints.size());
                               for (const auto& j : c.joints) out.push_back(j.name);
                               return out;
                             })
      .def_property_readonly("parents",
                             [](const RawClip& c) {
                               std::vector<int> out;
                               out.reserve(c.joints.size());
                               for (const auto& j : c.joints) out.push_back(j.parent);
                               return out;
                             })
      .def_property_readonly(
          "offsets",
          [](const RawClip& c) {
            return JointVectors(c, [](const bvh::RawJoint& j) -> const Eigen::Vector3d& { return j.offset; });
          },
          "(J,3) rest offsets in file units and axes.")
      .def_property_readonly("channels",
                             [](const RawClip& c) {
                               std::vector<std::vector<std::string>> out(c.joints.size());
                               for (size_t j = 0; j < c.joints.size(); ++j)
                                 for (Channel ch : c.joints[j].channels) out[j].push_back(ChannelName(ch));
                               return out;
                             })
      .def_property_readonly("first_channels",
                             [](const RawClip& c) {
                               std::vector<int> out;
                               out.reserve(c.joints.size());
                               for (const auto& j : c.joints) out.push_back(j.first_channel);
                               return out;
                             })
      .def_property_readonly("has_end_site",
                             [](const RawClip& c) {
                               std::vector<bool> out;
                               out.reserve(c.joints.size());
                               for (const auto& j : c.joints) out.push_back(j.has_end_site);
                               return out;
                             })
      .def_property_readonly(
          "end_sites",
          [](const RawClip& c) {
            return JointVectors(c,
                                [](const bvh::RawJoint& j) -> const Eigen::Vector3d& { return j.end_site; });
          },
          "(J,3) end-site offsets in file units (zero where a joint has none).")
      .def_property_readonly("frame_count", [](const RawClip& c) { return c.frame_count; })
      .def_property_readonly("frame_time", [](const RawClip& c) { return c.frame_time; })
      .def_property_readonly("fps", [](const RawClip& c) { return c.fps(); })
      .def_property_readonly("channel_count", [](const RawClip& c) { return c.channel_count; })
      .def_property_readonly("values", &ValuesView,
                             "(F,C) float64 motion values, a read-only view that keeps the clip alive.")
      .def("find_joint", &RawClip::FindJoint, py::arg("name"), "Index of the named joint, -1 if absent.")
      .def("replaced", &Replaced, py::arg("offsets") = py::none(), py::arg("end_sites") = py::none(),
           py::arg("values") = py::none(), py::arg("frame_time") = py::none(),
           "A copy with new (J,3) offsets, (J,3) end sites, (F,C) values (any F) in file units, or frame "
           "time; same joints and channels. Raises Error when the result is not a valid clip.")
      .def("__repr__", [](const RawClip& c) {
        return "<walktune RawClip '" + c.source + "': " + std::to_string(c.joints.size()) + " joints, " +
               std::to_string(c.frame_count) + " frames>";
      });

  m.def(
      "read_bvh",
      [](const py::object& path) {
        std::string p = FsPath(path);
        py::gil_scoped_release release;
        return std::make_shared<RawClip>(bvh::ReadBvhFile(p));
      },
      py::arg("path"), "Reads and parses a BVH file. Raises Error naming the file and line on bad input.");

  m.def(
      "parse_bvh",
      [](const std::string& text, const std::string& source) {
        py::gil_scoped_release release;
        return std::make_shared<RawClip>(bvh::ParseBvh(text, source));
      },
      py::arg("text"), py::arg("source") = "", "Parses BVH text; `source` names it in error messages.");

  m.def(
      "write_bvh",
      [](const RawClip& clip, const py::object& path) {
        std::string p = FsPath(path);
        py::gil_scoped_release release;
        bvh::WriteBvhFile(clip, p);
      },
      py::arg("raw"), py::arg("path"), "Writes a clip as BVH atomically (temporary file, then rename).");

  m.def(
      "format_bvh",
      [](const RawClip& clip) {
        std::string text;
        {
          py::gil_scoped_release release;
          text = bvh::FormatBvh(clip);
        }
        return text;
      },
      py::arg("raw"), "The BVH text of a clip (what write_bvh writes).");
}

}  // namespace walktune::python
