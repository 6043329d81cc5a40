#include "omni_vision/yaml_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace omni_vision {

std::string readTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "' for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

cv::FileStorage openYamlText(const std::string& text, const std::string& where) {
  const std::string content = text.rfind("%YAML", 0) == 0 ? text : "%YAML:1.0\n" + text;
  cv::FileStorage fs;
  try {
    fs.open(content, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("'" + where + "' is not valid YAML: " + e.err);
  }
  if (!fs.isOpened()) throw std::runtime_error("'" + where + "' is not valid YAML");
  return fs;
}

}  // namespace omni_vision
