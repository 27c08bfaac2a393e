#include "walktune/bvh/bvh_writer.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <system_error>
#include <vector>

#include "walktune/bvh/raw_clip_validate.h"
#include "walktune/error.h"

namespace walktune::bvh {
namespace {

const char* ChannelName(Channel c) {
  switch (c) {
    case Channel::kXposition: return "Xposition";
    case Channel::kYposition: return "Yposition";
    case Channel::kZposition: return "Zposition";
    case Channel::kXrotation: return "Xrotation";
    case Channel::kYrotation: return "Yrotation";
    case Channel::kZrotation: return "Zrotation";
  }
  return "?";
}

// Shortest text that reads back to the identical double, so a round trip is exact rather than merely
// within a tolerance, and rows stay as short as the values allow.
void AppendNumber(std::string& out, double v) {
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void AppendVector(std::string& out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    out += ' ';
    AppendNumber(out, v[i]);
  }
}

void Indent(std::string& out, size_t depth) { out.append(depth, '\t'); }

void CloseJoint(std::string& out, const RawJoint& joint, size_t depth) {
  if (joint.has_end_site) {
    Indent(out, depth + 1);
    out += "End Site\n";
    Indent(out, depth + 1);
    out += "{\n";
    Indent(out, depth + 2);
    out += "OFFSET";
    AppendVector(out, joint.end_site);
    out += '\n';
    Indent(out, depth + 1);
    out += "}\n";
  }
  Indent(out, depth);
  out += "}\n";
}

}  // namespace

std::string FormatBvh(const RawClip& clip) {
  ValidateRawClip(clip);
  std::string out;
  // Rows dominate: about ten characters a value is typical of captured data.
  out.reserve(clip.joints.size() * 96 + clip.values.size() * 10 + 64);
  out += "HIERARCHY\n";
  std::vector<int> open;  // Joints whose '{' is written and '}' is not, root first.
  for (size_t i = 0; i < clip.joints.size(); ++i) {
    const RawJoint& j = clip.joints[i];
    while (!open.empty() && open.back() != j.parent) {
      CloseJoint(out, clip.joints[size_t(open.back())], open.size() - 1);
      open.pop_back();
    }
    const size_t depth = open.size();
    Indent(out, depth);
    out += (j.parent < 0 ? "ROOT " : "JOINT ");
    out += j.name;
    out += '\n';
    Indent(out, depth);
    out += "{\n";
    Indent(out, depth + 1);
    out += "OFFSET";
    AppendVector(out, j.offset);
    out += '\n';
    Indent(out, depth + 1);
    out += "CHANNELS ";
    out += std::to_string(j.channels.size());
    for (const Channel c : j.channels) {
      out += ' ';
      out += ChannelName(c);
    }
    out += '\n';
    open.push_back(int(i));
  }
  while (!open.empty()) {
    CloseJoint(out, clip.joints[size_t(open.back())], open.size() - 1);
    open.pop_back();
  }

  out += "MOTION\nFrames: ";
  out += std::to_string(clip.frame_count);
  out += "\nFrame Time: ";
  AppendNumber(out, clip.frame_time);
  out += '\n';
  const size_t columns = size_t(clip.channel_count);
  const double* v = clip.values.data();
  for (int f = 0; f < clip.frame_count; ++f) {
    for (size_t c = 0; c < columns; ++c, ++v) {
      if (c) out += ' ';
      AppendNumber(out, *v);
    }
    out += '\n';
  }
  return out;
}

void WriteBvhFile(const RawClip& clip, const std::string& path) {
  // Format first: an invalid clip must not leave even a temporary file behind.
  const std::string text = FormatBvh(clip);

  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw Error(path, 0, "is a folder; cannot write a BVH file there");
  // The temporary sits in the target's folder so that the rename stays on one file system and is
  // atomic; a random suffix keeps two writers of the same file from sharing one.
  std::random_device rd;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".tmp-%08x", static_cast<unsigned>(rd()));
  const fs::path temp = target.string() + suffix;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path, 0, "cannot create a temporary file beside it (does the folder exist and is it writable?)");
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) {
      fs::remove(temp, ec);
      throw Error(path, 0, "cannot write the temporary file (disk full?)");
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw Error(path, 0, "cannot replace the file: " + ec.message());
  }
}

}  // namespace walktune::bvh
