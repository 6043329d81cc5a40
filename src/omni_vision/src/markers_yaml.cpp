#include "omni_vision/markers_yaml.hpp"

#include <cstdio>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "omni_vision/yaml_file.hpp"

namespace omni_vision {
namespace {

// The colour keys and their values in `c`, in markers.yaml's order; hues with one decimal,
// so that they stay doubles for dynamic_reconfigure.
std::vector<std::pair<std::string, std::string>> colourValues(const TrackerConfig& c) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, r] : {std::pair<std::string, const HsvRange*>{"blue", &c.blue}, {"green", &c.green}}) {
    char hue_min[32], hue_max[32];
    std::snprintf(hue_min, sizeof hue_min, "%.1f", r->hue_min);
    std::snprintf(hue_max, sizeof hue_max, "%.1f", r->hue_max);
    out.emplace_back(name + "_hue_min", hue_min);
    out.emplace_back(name + "_hue_max", hue_max);
    out.emplace_back(name + "_sat_min", std::to_string(r->sat_min));
    out.emplace_back(name + "_sat_max", std::to_string(r->sat_max));
    out.emplace_back(name + "_val_min", std::to_string(r->val_min));
    out.emplace_back(name + "_val_max", std::to_string(r->val_max));
  }
  return out;
}

template <typename T>
void readKey(const cv::FileNode& root, const std::string& key, const std::string& where, T& out) {
  const cv::FileNode n = root[key];
  if (n.empty()) return;
  if (!n.isInt() && !n.isReal())
    throw std::runtime_error("'" + where + "': key '" + key + "' is not a number");
  if constexpr (std::is_same_v<T, bool>) out = static_cast<int>(n) != 0;
  else if constexpr (std::is_same_v<T, int>) out = static_cast<int>(n);
  else out = static_cast<double>(n);
}

}  // namespace

TrackerConfig trackerConfigFromYaml(const std::string& text, const std::string& where, const TrackerConfig& defaults) {
  // OpenCV's YAML reader wants its header, and reads true/false as strings.
  std::string content = std::regex_replace(text, std::regex(R"(:\s*true\b)"), ": 1");
  content = std::regex_replace(content, std::regex(R"(:\s*false\b)"), ": 0");
  const cv::FileStorage fs = openYamlText(content, where);
  const cv::FileNode root = fs.root();
  TrackerConfig c = defaults;
  for (const auto& [name, r] : {std::pair<std::string, HsvRange*>{"blue", &c.blue}, {"green", &c.green}}) {
    readKey(root, name + "_hue_min", where, r->hue_min);
    readKey(root, name + "_hue_max", where, r->hue_max);
    readKey(root, name + "_sat_min", where, r->sat_min);
    readKey(root, name + "_sat_max", where, r->sat_max);
    readKey(root, name + "_val_min", where, r->val_min);
    readKey(root, name + "_val_max", where, r->val_max);
  }
  readKey(root, "min_area", where, c.min_area);
  readKey(root, "size_tolerance", where, c.size_tolerance);
  readKey(root, "min_fill", where, c.min_fill);
  readKey(root, "pair_tolerance", where, c.pair_tolerance);
  readKey(root, "centroid_sigma", where, c.centroid_sigma);
  readKey(root, "neighbour_hue_margin", where, c.neighbour_hue_margin);
  readKey(root, "use_roi", where, c.use_roi);
  return c;
}

std::string withColourRanges(const std::string& base, const TrackerConfig& config, const std::string& comment) {
  auto values = colourValues(config);
  std::vector<bool> done(values.size(), false);
  std::ostringstream out;
  std::istringstream comment_lines(comment);
  const std::string mark = "# calibrate_colours: ";
  for (std::string line; std::getline(comment_lines, line);) out << mark << line << "\n";
  std::istringstream in(base);
  const std::regex key_line(R"(^([A-Za-z_]+)(\s*:\s*)([^#]*?)(\s*#.*)?$)");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(mark, 0) == 0) continue;  // an earlier calibration's note

    std::smatch m;
    if (std::regex_match(line, m, key_line)) {
      for (std::size_t i = 0; i < values.size(); ++i)
        if (m[1] == values[i].first) {
          line = m[1].str() + ": " + values[i].second + (m[4].matched ? "  " + m[4].str().substr(m[4].str().find('#')) : "");
          done[i] = true;
        }
    }
    out << line << "\n";
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!done[i]) out << values[i].first << ": " << values[i].second << "\n";
  return out.str();
}

}  // namespace omni_vision
