#pragma once

// Reads the joint lists in tests/data/skeletons/*.txt: one joint a line, "name parent_name", '-' for a
// root, '#' starts a comment. Parents must be listed before their children.

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_paths.h"

namespace walktune::testing {

struct JointList {
  std::vector<std::string> names;
  std::vector<int> parents;
  int Find(const std::string& name) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return int(i);
    return -1;
  }
};

inline JointList ReadJointList(const std::string& file_name) {
  const std::string path = TestDataDir() + "/skeletons/" + file_name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  JointList list;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name, parent, extra;
    if (!(fields >> name >> parent) || (fields >> extra))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected \"name parent_name\"");
    int parent_index = -1;
    if (parent != "-") {
      parent_index = list.Find(parent);
      if (parent_index < 0)
        throw std::runtime_error(path + ":" + std::to_string(number) + ": parent '" + parent +
                                 "' is not listed before '" + name + "'");
    }
    list.names.push_back(name);
    list.parents.push_back(parent_index);
  }
  return list;
}

}  // namespace walktune::testing
