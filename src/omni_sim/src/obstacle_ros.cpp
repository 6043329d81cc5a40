#include "omni_sim/obstacle_ros.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omni_description/ros_params.hpp"

namespace omni_sim {

using omni_description::ParameterError;

namespace {

const Eigen::Vector3d kGrey(0.5, 0.5, 0.5);

std::string shown(const XmlRpc::XmlRpcValue& v) {
  XmlRpc::XmlRpcValue copy = v;
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(copy));
    case XmlRpc::XmlRpcValue::TypeDouble: return omni_description::formatNumber(static_cast<double>(copy));
    case XmlRpc::XmlRpcValue::TypeString: return "'" + static_cast<std::string>(copy) + "'";
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(copy) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list of " + std::to_string(copy.size());
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "empty";
  }
}

double number(const XmlRpc::XmlRpcValue& v, const std::string& where) {
  XmlRpc::XmlRpcValue copy = v;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(copy);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(copy);
  throw ParameterError(where + " is " + shown(v) + "; allowed: a number");
}

}  // namespace

Obstacle obstacleFromRequest(const omni_msgs::SpawnObstacle::Request& req) {
  Obstacle o;
  o.name = req.name;
  o.shape = obstacleShapeByName(req.shape);
  o.x = req.x;
  o.y = req.y;
  o.yaw = req.yaw;
  o.size_x = req.size_x;
  o.size_y = o.shape == Obstacle::Shape::Cylinder ? req.size_x : req.size_y;
  o.height = req.height;
  if (req.rgb.empty()) o.rgb = kGrey;
  else if (req.rgb.size() == 3) o.rgb = Eigen::Vector3d(req.rgb[0], req.rgb[1], req.rgb[2]);
  else throw std::invalid_argument("rgb has " + std::to_string(req.rgb.size()) + " values; allowed: 3, or none for grey");
  o.vx = req.vx;
  o.vy = req.vy;
  return o;
}

std::vector<Obstacle> obstaclesFromParam(const ros::NodeHandle& nh, const std::string& name) {
  std::vector<Obstacle> out;
  if (!nh.hasParam(name)) return out;
  const std::string param = "parameter '" + nh.resolveName(name) + "'";
  XmlRpc::XmlRpcValue list;
  nh.getParam(name, list);
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
    throw ParameterError(param + " is " + shown(list) + "; allowed: a list of obstacles");
  for (int i = 0; i < list.size(); ++i) {
    XmlRpc::XmlRpcValue& entry = list[i];
    const std::string at = param + "[" + std::to_string(i) + "]";
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw ParameterError(at + " is " + shown(entry) + "; allowed: a dictionary (name, shape, x, y, ...)");
    for (const auto& field : entry) {
      static const std::vector<std::string> known{"name", "shape", "x", "y", "yaw", "size_x", "size_y",
                                                  "height", "rgb", "vx", "vy"};
      if (std::find(known.begin(), known.end(), field.first) == known.end())
        throw ParameterError(at + " has the field '" + field.first +
                             "'; allowed: name, shape, x, y, yaw, size_x, size_y, height, rgb, vx, vy");
    }
    auto get = [&](const char* key, double fallback, bool required) {
      if (!entry.hasMember(key)) {
        if (required) throw ParameterError(at + " has no '" + key + "'; it is required");
        return fallback;
      }
      return number(entry[key], at + "." + key);
    };
    Obstacle o;
    if (!entry.hasMember("name") || entry["name"].getType() != XmlRpc::XmlRpcValue::TypeString)
      throw ParameterError(at + ".name is " + (entry.hasMember("name") ? shown(entry["name"]) : "missing") +
                           "; allowed: a string");
    o.name = static_cast<std::string>(entry["name"]);
    const std::string shape =
        entry.hasMember("shape") && entry["shape"].getType() == XmlRpc::XmlRpcValue::TypeString
            ? static_cast<std::string>(entry["shape"])
            : "box";
    try {
      o.shape = obstacleShapeByName(shape);
    } catch (const std::invalid_argument& e) {
      throw ParameterError(at + ".shape: " + e.what());
    }
    o.x = get("x", 0.0, true);
    o.y = get("y", 0.0, true);
    o.yaw = get("yaw", 0.0, false);
    o.size_x = get("size_x", 0.0, true);
    o.size_y = o.shape == Obstacle::Shape::Cylinder ? o.size_x : get("size_y", o.size_x, false);
    o.height = get("height", 0.0, true);
    o.rgb = kGrey;
    if (entry.hasMember("rgb")) {
      XmlRpc::XmlRpcValue& rgb = entry["rgb"];
      if (rgb.getType() != XmlRpc::XmlRpcValue::TypeArray || rgb.size() != 3)
        throw ParameterError(at + ".rgb is " + shown(rgb) + "; allowed: three numbers in [0, 1]");
      for (int k = 0; k < 3; ++k) o.rgb[k] = number(rgb[k], at + ".rgb[" + std::to_string(k) + "]");
    }
    o.vx = get("vx", 0.0, false);
    o.vy = get("vy", 0.0, false);
    if (const std::string e = validate(o); !e.empty()) throw ParameterError(at + ": " + e);
    for (const Obstacle& earlier : out)
      if (earlier.name == o.name) throw ParameterError(at + ".name '" + o.name + "' is used twice; names are unique");
    out.push_back(o);
  }
  return out;
}

omni_msgs::SimObstacle toMsg(const Obstacle& o) {
  omni_msgs::SimObstacle m;
  m.name = o.name;
  m.shape = obstacleShapeName(o.shape);
  m.x = o.x;
  m.y = o.y;
  m.yaw = o.yaw;
  m.size_x = o.size_x;
  m.size_y = o.size_y;
  m.height = o.height;
  for (int k = 0; k < 3; ++k) m.rgb[k] = o.rgb[k];
  m.vx = o.vx;
  m.vy = o.vy;
  m.since = ros::Time(o.since);
  return m;
}

Obstacle fromMsg(const omni_msgs::SimObstacle& m) {
  Obstacle o;
  o.name = m.name;
  o.shape = obstacleShapeByName(m.shape);
  o.x = m.x;
  o.y = m.y;
  o.yaw = m.yaw;
  o.size_x = m.size_x;
  o.size_y = m.size_y;
  o.height = m.height;
  o.rgb = Eigen::Vector3d(m.rgb[0], m.rgb[1], m.rgb[2]);
  o.vx = m.vx;
  o.vy = m.vy;
  o.since = m.since.toSec();
  return o;
}

visualization_msgs::MarkerArray toMarkers(const std::vector<Obstacle>& obstacles, double t, const std::string& frame) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = ros::Time(t);
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  int id = 0;
  for (const Obstacle& o : obstacles) {
    visualization_msgs::Marker m;
    m.header = clear.header;
    m.ns = "obstacles";
    m.id = id++;
    m.type = o.shape == Obstacle::Shape::Box ? visualization_msgs::Marker::CUBE : visualization_msgs::Marker::CYLINDER;
    m.action = visualization_msgs::Marker::ADD;
    const Eigen::Vector2d c = o.centreAt(t);
    m.pose.position.x = c.x();
    m.pose.position.y = c.y();
    m.pose.position.z = 0.5 * o.height;
    m.pose.orientation.z = std::sin(0.5 * o.yaw);
    m.pose.orientation.w = std::cos(0.5 * o.yaw);
    m.scale.x = o.size_x;
    m.scale.y = o.shape == Obstacle::Shape::Box ? o.size_y : o.size_x;
    m.scale.z = o.height;
    m.color.r = static_cast<float>(o.rgb[0]);
    m.color.g = static_cast<float>(o.rgb[1]);
    m.color.b = static_cast<float>(o.rgb[2]);
    m.color.a = 0.6f;
    out.markers.push_back(m);
    visualization_msgs::Marker label = m;
    label.ns = "obstacle_names";
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.text = o.name;
    label.pose.position.z = o.height + 0.05;
    label.pose.orientation.z = 0.0;
    label.pose.orientation.w = 1.0;
    label.scale.x = label.scale.y = 0.0;
    label.scale.z = 0.06;
    label.color.r = label.color.g = label.color.b = label.color.a = 1.0f;
    out.markers.push_back(label);
  }
  return out;
}

}  // namespace omni_sim
