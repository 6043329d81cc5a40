// Text files and YAML text for the calibration tools (ROS-free): the files they read and write
// whole, and OpenCV's YAML reader on text that may lack its header.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace omni_vision {

// The whole file; throws std::runtime_error naming it when it cannot be read or written.
std::string readTextFile(const std::string& path);
void writeTextFile(const std::string& path, const std::string& text);

// `text` opened as YAML (the %YAML header added when missing); throws std::runtime_error
// naming `where` for text that is not YAML.
cv::FileStorage openYamlText(const std::string& text, const std::string& where);

}  // namespace omni_vision
