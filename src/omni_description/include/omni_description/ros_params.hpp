// Small helpers for reading and validating ROS parameters at start-up.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <ros/node_handle.h>

#include "omni_description/validation.hpp"

namespace omni_description {

// Thrown for a bad parameter; the message names the parameter, its value and what is allowed.
struct ParameterError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename T>
const char* typeName() {
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_same_v<T, int>) return "an integer";
  else if constexpr (std::is_same_v<T, double>) return "a number";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) return "a list of strings";
  else if constexpr (std::is_same_v<T, std::vector<double>>) return "a list of numbers";
  else return "another type";
}

template <typename T>
T readParam(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value = fallback;
  if (nh.hasParam(name) && !nh.getParam(name, value))
    throw ParameterError("parameter '" + nh.resolveName(name) + "' has the wrong type; allowed: " +
                         typeName<T>());
  return value;
}

// A list of numbers; integers are accepted where YAML wrote no decimal point.
template <>
inline std::vector<double> readParam(const ros::NodeHandle& nh, const std::string& name,
                                     const std::vector<double>& fallback) {
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw)) return fallback;
  const std::string error = "parameter '" + nh.resolveName(name) + "' has the wrong type; allowed: a list of numbers";
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeArray) throw ParameterError(error);
  std::vector<double> values;
  for (int i = 0; i < raw.size(); ++i) {
    if (raw[i].getType() == XmlRpc::XmlRpcValue::TypeDouble)
      values.push_back(static_cast<double>(raw[i]));
    else if (raw[i].getType() == XmlRpc::XmlRpcValue::TypeInt)
      values.push_back(static_cast<int>(raw[i]));
    else
      throw ParameterError(error);
  }
  return values;
}

// A number: integers are accepted too.
template <>
inline double readParam(const ros::NodeHandle& nh, const std::string& name, const double& fallback) {
  XmlRpc::XmlRpcValue raw;
  if (!nh.getParam(name, raw)) return fallback;
  if (raw.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(raw);
  if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(raw);
  throw ParameterError("parameter '" + nh.resolveName(name) + "' has the wrong type; allowed: a number");
}

// A double in [lo, hi] (open at lo when lo_open).
inline double readRange(const ros::NodeHandle& nh, const std::string& name, double fallback,
                        double lo, double hi, bool lo_open = true) {
  const double value = readParam(nh, name, fallback);
  const std::string error = checkRange("parameter '" + nh.resolveName(name) + "'", value, lo, hi, lo_open);
  if (!error.empty()) throw ParameterError(error);
  return value;
}

}  // namespace omni_description
