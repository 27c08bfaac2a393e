#include "walktune/bvh/bvh_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include "bvh_lexer.h"
#include "walktune/bvh/bvh_limits.h"

namespace walktune::bvh {
namespace {

using detail::EqualsNoCase;
using detail::Lexer;
using detail::Quote;

bool IsKeyword(std::string_view t) {
  return t == "{" || t == "}" || EqualsNoCase(t, "OFFSET") || EqualsNoCase(t, "CHANNELS") ||
         EqualsNoCase(t, "JOINT") || EqualsNoCase(t, "End") || EqualsNoCase(t, "ROOT") ||
         EqualsNoCase(t, "MOTION");
}

// Channel names are matched without regard to case, as Blender's own importer does, because
// exporters disagree on it ("Xrotation", "XRotation").
bool ParseChannel(std::string_view t, Channel* out) {
  static constexpr struct {
    const char* name;
    Channel channel;
  } kChannels[] = {{"Xposition", Channel::kXposition}, {"Yposition", Channel::kYposition},
                   {"Zposition", Channel::kZposition}, {"Xrotation", Channel::kXrotation},
                   {"Yrotation", Channel::kYrotation}, {"Zrotation", Channel::kZrotation}};
  for (const auto& c : kChannels) {
    if (EqualsNoCase(t, c.name)) {
      *out = c.channel;
      return true;
    }
  }
  return false;
}

// One open '{' of the hierarchy: a joint body or an End Site body.
struct OpenBlock {
  int joint;
  bool end_site;
  int line;  // Of the ROOT, JOINT or End keyword, where a missing OFFSET or CHANNELS is reported.
  bool has_offset = false;
  bool has_channels = false;
  bool has_children = false;
};

class HierarchyParser {
 public:
  HierarchyParser(Lexer& lex, RawClip& clip) : lex_(lex), clip_(clip) {}

  void Run() {
    const std::string_view first = lex_.Next();
    if (first.empty()) lex_.Fail(1, "file is empty");
    if (!EqualsNoCase(first, "HIERARCHY"))
      lex_.Fail(lex_.line(), "expected HIERARCHY at the start of a BVH file, found " + Quote(first));
    const std::string_view root = lex_.Next();
    if (root.empty()) lex_.Fail(lex_.line(), "file ends early: nothing after HIERARCHY");
    if (EqualsNoCase(root, "MOTION"))
      lex_.Fail(lex_.line(), "empty hierarchy: no ROOT joint before MOTION");
    if (!EqualsNoCase(root, "ROOT"))
      lex_.Fail(lex_.line(), "expected ROOT after HIERARCHY, found " + Quote(root));
    BeginJoint(-1, "ROOT", lex_.line());

    while (!stack_.empty()) {
      const std::string_view t = lex_.Next();
      OpenBlock& top = stack_.back();
      // Built only when needed: most tokens need no message.
      const auto where = [this, end_site = top.end_site, index = top.joint] {
        const std::string& name = clip_.joints[size_t(index)].name;
        return end_site ? "End Site of joint '" + name + "'" : "joint '" + name + "'";
      };
      if (t.empty()) {
        lex_.Fail(lex_.line(), "file ends early inside " + where() + " (" +
                                   std::to_string(stack_.size()) + " '{' not closed)");
      } else if (EqualsNoCase(t, "OFFSET")) {
        if (top.has_offset) lex_.Fail(lex_.line(), "second OFFSET in " + where());
        top.has_offset = true;
        Eigen::Vector3d& offset = top.end_site ? clip_.joints[size_t(top.joint)].end_site
                                               : clip_.joints[size_t(top.joint)].offset;
        for (int i = 0; i < 3; ++i) offset[i] = ReadOffsetNumber(where, i);
      } else if (EqualsNoCase(t, "CHANNELS")) {
        if (top.end_site) lex_.Fail(lex_.line(), "CHANNELS in " + where() + "; an End Site has none");
        if (top.has_channels) lex_.Fail(lex_.line(), "second CHANNELS line in " + where());
        // Columns of a motion row are laid out in joint order; channels listed after a child would
        // put the child's columns first.
        if (top.has_children)
          lex_.Fail(lex_.line(), "CHANNELS of " + where() + " come after its child joints; list them before");
        top.has_channels = true;
        ReadChannels(top.joint);
      } else if (EqualsNoCase(t, "JOINT")) {
        if (top.end_site) lex_.Fail(lex_.line(), "JOINT inside " + where());
        top.has_children = true;
        BeginJoint(top.joint, "JOINT", lex_.line());
      } else if (EqualsNoCase(t, "End")) {
        if (top.end_site) lex_.Fail(lex_.line(), "End Site inside " + where());
        BeginEndSite(top.joint, lex_.line());
      } else if (t == "}") {
        if (!top.has_offset) lex_.Fail(top.line, where() + " has no OFFSET");
        if (!top.end_site && !top.has_channels)
          lex_.Fail(top.line, where() + " has no CHANNELS line (write CHANNELS 0 for a fixed joint)");
        stack_.pop_back();
      } else if (EqualsNoCase(t, "MOTION")) {
        lex_.Fail(lex_.line(), "unbalanced braces: MOTION reached with " +
                                   std::to_string(stack_.size()) + " '{' not closed (innermost " +
                                   where() + ")");
      } else if (EqualsNoCase(t, "ROOT")) {
        lex_.Fail(lex_.line(), "ROOT inside " + where() + " (missing '}' before a second root?)");
      } else {
        lex_.Fail(lex_.line(), "unexpected " + Quote(t) + " in " + where() +
                                   " (expected OFFSET, CHANNELS, JOINT, End Site or '}')");
      }
    }

    const std::string_view after = lex_.Next();
    if (after.empty())
      lex_.Fail(lex_.line(), "missing MOTION section: the file ends after the hierarchy");
    if (EqualsNoCase(after, "ROOT")) {
      const std::string_view name = lex_.Next();
      lex_.Fail(lex_.line(), "BVH has more than one root (second ROOT " + Quote(name) +
                                 "); walktune reads single-skeleton files");
    }
    if (after == "}")
      lex_.Fail(lex_.line(), "unbalanced braces: '}' without a matching '{'");
    if (!EqualsNoCase(after, "MOTION"))
      lex_.Fail(lex_.line(), "expected MOTION after the hierarchy, found " + Quote(after));
  }

 private:
  void BeginJoint(int parent, const char* keyword, int keyword_line) {
    const std::string_view name = lex_.Next();
    const int line = lex_.line();
    if (name.empty()) lex_.Fail(line, std::string("file ends early: ") + keyword + " has no name");
    // Only braces are refused: "Root" or "End" are real joint names, so keyword lookalikes are
    // taken as names, and a missing name then shows up as a missing '{'.
    if (name == "{" || name == "}")
      lex_.Fail(line, std::string(keyword) + " needs a name, found " + Quote(name));
    if (!names_.insert(name).second)
      lex_.Fail(line, "duplicate joint name " + Quote(name) + "; joint names must be unique");
    if (clip_.joints.size() >= size_t(kMaxBvhJoints))
      lex_.Fail(line, "more than " + std::to_string(kMaxBvhJoints) + " joints");
    ExpectOpenBrace(std::string(keyword) + " " + Quote(name));
    RawJoint joint;
    joint.name = std::string(name);
    joint.parent = parent;
    clip_.joints.push_back(std::move(joint));
    stack_.push_back({int(clip_.joints.size()) - 1, false, keyword_line});
  }

  void BeginEndSite(int joint, int keyword_line) {
    const std::string_view site = lex_.Next();
    if (!EqualsNoCase(site, "Site"))
      lex_.Fail(lex_.line(), "expected 'Site' after 'End', found " + Quote(site));
    RawJoint& j = clip_.joints[size_t(joint)];
    if (j.has_end_site) lex_.Fail(lex_.line(), "joint '" + j.name + "' has more than one End Site");
    ExpectOpenBrace("End Site of joint '" + j.name + "'");
    j.has_end_site = true;
    stack_.push_back({joint, true, keyword_line});
  }

  void ExpectOpenBrace(const std::string& what) {
    const std::string_view t = lex_.Next();
    if (t.empty()) lex_.Fail(lex_.line(), "file ends early: " + what + " has no '{'");
    if (t != "{") lex_.Fail(lex_.line(), "expected '{' after " + what + ", found " + Quote(t));
  }

  // `where` names the block for messages; it is called only on failure.
  template <typename Where>
  double ReadOffsetNumber(const Where& where, int index) {
    const auto what = [&] { return "OFFSET of " + where(); };
    const std::string_view t = lex_.Next();
    if (t.empty()) lex_.Fail(lex_.line(), "file ends early in the " + what());
    double v = 0.0;
    if (!detail::ParseDoubleToken(t, &v)) {
      if (IsKeyword(t))
        lex_.Fail(lex_.line(), what() + " needs 3 numbers, found " + std::to_string(index) +
                                   " before " + Quote(t));
      lex_.Fail(lex_.line(), "unparsable number " + Quote(t) + " in the " + what());
    }
    if (!std::isfinite(v)) lex_.Fail(lex_.line(), "non-finite value " + Quote(t) + " in the " + what());
    return v;
  }

  void ReadChannels(int joint_index) {
    RawJoint& joint = clip_.joints[size_t(joint_index)];
    const std::string_view count_token = lex_.Next();
    const int line = lex_.line();
    if (count_token.empty()) lex_.Fail(line, "file ends early in the CHANNELS of joint '" + joint.name + "'");
    int count = -1;
    const std::from_chars_result r =
        std::from_chars(count_token.data(), count_token.data() + count_token.size(), count);
    if (r.ec != std::errc() || r.ptr != count_token.data() + count_token.size())
      lex_.Fail(line, "CHANNELS of joint '" + joint.name + "' needs a channel count, found " +
                          Quote(count_token));
    if (count < 0 || count > 6)
      lex_.Fail(line, "CHANNELS count " + std::to_string(count) + " of joint '" + joint.name +
                          "' is out of range (a joint has 0 to 6 channels)");
    joint.first_channel = clip_.channel_count;
    joint.channels.reserve(size_t(count));
    for (int i = 0; i < count; ++i) {
      const std::string_view t = lex_.Next();
      if (t.empty()) lex_.Fail(lex_.line(), "file ends early in the CHANNELS of joint '" + joint.name + "'");
      Channel c;
      if (!ParseChannel(t, &c)) {
        if (IsKeyword(t))
          lex_.Fail(line, "channel count mismatch: CHANNELS of joint '" + joint.name + "' says " + std::to_string(count) + " but lists " +
                                     std::to_string(i));
        lex_.Fail(lex_.line(), "unknown channel name " + Quote(t) + " in joint '" + joint.name +
                                   "' (expected Xposition, Yposition, Zposition, Xrotation, "
                                   "Yrotation or Zrotation)");
      }
      for (Channel seen : joint.channels)
        if (seen == c)
          lex_.Fail(lex_.line(), "channel " + Quote(t) + " listed twice in joint '" + joint.name + "'");
      joint.channels.push_back(c);
    }
    Channel extra;
    const std::string_view next = lex_.Peek();
    if (ParseChannel(next, &extra)) {
      lex_.Next();
      lex_.Fail(line, "channel count mismatch: CHANNELS of joint '" + joint.name + "' says " +
                                 std::to_string(count) + " but lists more (" + Quote(next) +
                                 " is extra)");
    }
    clip_.channel_count += count;
  }

  Lexer& lex_;
  RawClip& clip_;
  std::vector<OpenBlock> stack_;
  std::unordered_set<std::string_view> names_;
};

// Reads "Frames: N" and "Frame Time: T" after MOTION; leaves the lexer at the first motion row.
// Returns the line of the "Frames:" token, which is where a count mismatch is reported.
int ParseMotionHeader(Lexer& lex, RawClip& clip) {
  std::string_view t = lex.Next();
  if (t.empty()) lex.Fail(lex.line(), "file ends early: MOTION has no 'Frames:' line");
  if (!EqualsNoCase(t, "Frames:"))
    lex.Fail(lex.line(), "expected 'Frames:' after MOTION, found " + Quote(t));
  const int frames_line = lex.line();
  t = lex.Next();
  if (t.empty()) lex.Fail(lex.line(), "file ends early: 'Frames:' has no count");
  long long frames = 0;
  const std::from_chars_result r = std::from_chars(t.data(), t.data() + t.size(), frames);
  const bool whole = r.ptr == t.data() + t.size();
  if (r.ec == std::errc::result_out_of_range && whole)
    lex.Fail(lex.line(), "absurd frame count " + Quote(t) + " (at most " +
                             std::to_string(kMaxBvhFrames) + " frames)");
  if (r.ec != std::errc() || !whole)
    lex.Fail(lex.line(), "'Frames:' needs a whole number, found " + Quote(t));
  if (frames < 0) lex.Fail(lex.line(), "negative frame count " + std::to_string(frames));
  if (frames > kMaxBvhFrames)
    lex.Fail(lex.line(), "absurd frame count " + std::to_string(frames) + " (at most " +
                             std::to_string(kMaxBvhFrames) + " frames)");
  clip.frame_count = int(frames);

  t = lex.Next();
  if (t.empty()) lex.Fail(lex.line(), "file ends early: no 'Frame Time:' line after 'Frames:'");
  const std::string_view time_word = lex.Next();
  if (!EqualsNoCase(t, "Frame") || !EqualsNoCase(time_word, "Time:"))
    lex.Fail(lex.line(), "expected 'Frame Time:' after the frame count, found " + Quote(t));
  t = lex.Next();
  if (t.empty()) lex.Fail(lex.line(), "file ends early: 'Frame Time:' has no value");
  double frame_time = 0.0;
  if (!detail::ParseDoubleToken(t, &frame_time))
    lex.Fail(lex.line(), "unparsable number " + Quote(t) + " for Frame Time");
  if (!std::isfinite(frame_time))
    lex.Fail(lex.line(), "non-finite Frame Time " + Quote(t) + "; it must be a positive number of seconds");
  if (frame_time <= 0.0)
    lex.Fail(lex.line(), "Frame Time must be positive, found " + Quote(t));
  clip.frame_time = frame_time;
  if (!lex.SkipRestOfLine())
    lex.Fail(lex.line(), "unexpected text after the Frame Time value (motion rows start on the next line)");
  return frames_line;
}

// The hot loop: one pass over the rows, numbers parsed in place, values written straight into the
// clip. Storage is sized once from the header, but only when the rest of the file could hold that
// many values (each takes at least two bytes); a header that lies about a huge count then costs a
// scratch row, not gigabytes, and still gets its mismatch reported with both numbers.
void ParseMotionRows(Lexer& lex, RawClip& clip, int frames_line) {
  const char* p = lex.position();
  const char* const end = lex.end();
  int line = lex.current_line();
  const size_t columns = size_t(clip.channel_count);
  const size_t remaining = size_t(end - p);
  const size_t claimed = size_t(clip.frame_count) * columns;
  const bool store = claimed <= remaining / 2 + 1;
  if (store) clip.values.resize(claimed);
  std::vector<double> scratch(columns + 1);

  long long rows = 0;
  while (p < end) {
    // Skip leading blanks; a line with nothing on it is not a row.
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    if (p == end) break;
    if (*p == '\n') {
      ++p;
      ++line;
      continue;
    }
    double* out = (store && rows < clip.frame_count) ? clip.values.data() + size_t(rows) * columns
                                                      : scratch.data();
    size_t found = 0;
    while (p < end && *p != '\n') {
      double v;
      const char* next = detail::ParseDoubleAt(p, end, &v);
      if (next == nullptr) {
        const char* q = p;
        while (q < end && *q != ' ' && *q != '\t' && *q != '\r' && *q != '\n') ++q;
        const std::string_view bad(p, size_t(q - p));
        if (!bad.empty() && static_cast<unsigned char>(bad[0]) < 0x20)
          lex.Fail(line, "binary data in the motion rows: this is not a BVH text file");
        lex.Fail(line, "unparsable number " + Quote(bad) + " in frame " + std::to_string(rows) +
                           " (0-based), value " + std::to_string(found + 1));
      }
      if (!std::isfinite(v))
        lex.Fail(line, "non-finite value " + Quote(std::string_view(p, size_t(next - p))) +
                           " in frame " + std::to_string(rows) + " (0-based), value " +
                           std::to_string(found + 1));
      if (found < columns) out[found] = v;
      ++found;
      p = next;
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    }
    if (found != columns)
      lex.Fail(line, std::string(found > columns ? "too many" : "too few") + " values in frame " +
                         std::to_string(rows) + " (0-based): expected " + std::to_string(columns) +
                         ", found " + std::to_string(found));
    ++rows;
    if (p < end) {
      ++p;
      ++line;
    }
  }
  if (rows != clip.frame_count)
    lex.Fail(frames_line, "frame count mismatch: 'Frames:' says " + std::to_string(clip.frame_count) +
                              " but the file has " + std::to_string(rows) + " motion rows");
}

}  // namespace

RawClip ParseBvh(std::string_view text, const std::string& source) {
  RawClip clip;
  clip.source = source;
  Lexer lex(text, clip.source);
  HierarchyParser(lex, clip).Run();
  const int frames_line = ParseMotionHeader(lex, clip);
  ParseMotionRows(lex, clip, frames_line);
  return clip;
}

RawClip ReadBvhFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path, 0, "is a folder, not a BVH file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path, 0, "cannot determine the file size");
  if (size > kMaxBvhFileBytes)
    throw Error(path, 0, "file is " + std::to_string(size) + " bytes; BVH files above " +
                             std::to_string(kMaxBvhFileBytes) + " bytes are refused");
  // An uninitialised buffer: zero-filling it first would touch every page twice for nothing.
  std::unique_ptr<char[]> text(new char[size_t(size) + 1]);
  in.seekg(0);
  if (size > 0 && !in.read(text.get(), size))
    throw Error(path, 0, std::string("cannot read file: ") + std::strerror(errno));
  return ParseBvh(std::string_view(text.get(), size_t(size)), path);
}

}  // namespace walktune::bvh
