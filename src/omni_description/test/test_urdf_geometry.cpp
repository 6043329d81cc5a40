#include <map>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "omni_description/urdf_geometry.hpp"

using namespace omni_description;

namespace {
std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr double kL = 0.15;       // centre-to-wheel distance (m)
constexpr double kRadius = 0.05;  // wheel radius (m)

// The default robot (omni.urdf's): wheel i at p_i, driving counter-clockwise
// (d = ẑ × p̂), in the order and signs of the paper's eq. 1.
std::vector<WheelGeometry> paperWheels() {
  return {{"wheel_0_joint", {0.0, -kL}, {1.0, 0.0}, kRadius},
          {"wheel_1_joint", {0.0, kL}, {-1.0, 0.0}, kRadius},
          {"wheel_2_joint", {-kL, 0.0}, {0.0, -1.0}, kRadius},
          {"wheel_3_joint", {kL, 0.0}, {0.0, 1.0}, kRadius}};
}

// A minimal robot: one wheel joint whose type and collision the tests vary.
std::string tinyUrdf(const std::string& joint_type, const std::string& wheel_collision) {
  return R"(<robot name="t"><link name="base_link"/>
    <link name="wheel"><collision><geometry>)" + wheel_collision + R"(</geometry></collision></link>
    <joint name="wheel_joint" type=")" + joint_type + R"(">
      <parent link="base_link"/><child link="wheel"/>
      <origin xyz="0.1 0 0.05"/><axis xyz="1 0 0"/>
      )" + (joint_type == "revolute" ? R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)" : "") +
         R"(</joint></robot>)";
}
}  // namespace

TEST(UrdfGeometry, DefaultRobotHasThePaperWheels) {
  const std::string urdf = readFile(OMNI_URDF_PATH);
  ASSERT_FALSE(urdf.empty()) << OMNI_URDF_PATH;
  const auto wheels = wheelGeometryFromUrdf(urdf, defaultWheelJoints());
  ASSERT_EQ(wheels.size(), 4u);
  const auto expected = paperWheels();
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT((wheels[i].position - expected[i].position).norm(), 1e-9)
        << wheels[i].joint_name << " at " << wheels[i].position.transpose();
    EXPECT_LT((wheels[i].drive_direction - expected[i].drive_direction).norm(), 1e-6)
        << wheels[i].joint_name << " drives " << wheels[i].drive_direction.transpose();
    EXPECT_NEAR(wheels[i].radius, kRadius, 1e-12);
  }
}

TEST(UrdfGeometry, ErrorsNameWhatIsWrong) {
  const std::string good = tinyUrdf("continuous", R"(<cylinder radius="0.04" length="0.02"/>)");
  const auto w = wheelGeometryFromUrdf(good, {"wheel_joint"});
  EXPECT_NEAR(w[0].radius, 0.04, 1e-12);
  // Axle along +x at +x: the hub rolls along −y for a positive joint speed.
  EXPECT_LT((w[0].drive_direction - Eigen::Vector2d(0, -1)).norm(), 1e-9);
  EXPECT_NO_THROW(wheelGeometryFromUrdf(
      tinyUrdf("revolute", R"(<cylinder radius="0.04" length="0.02"/>)"), {"wheel_joint"}));

  auto message = [](const std::string& urdf, const std::vector<std::string>& joints) {
    try {
      wheelGeometryFromUrdf(urdf, joints);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(good, {"missing_joint"}).find("missing_joint"), std::string::npos);
  EXPECT_NE(message(tinyUrdf("fixed", R"(<cylinder radius="0.04" length="0.02"/>)"), {"wheel_joint"})
                .find("continuous"),
            std::string::npos);
  EXPECT_NE(message(tinyUrdf("continuous", R"(<sphere radius="0.04"/>)"), {"wheel_joint"})
                .find("collision cylinder"),
            std::string::npos);
  EXPECT_NE(message("<robot", {"wheel_joint"}).find("not a valid URDF"), std::string::npos);
  EXPECT_THROW(wheelGeometryFromUrdf(good, {"wheel_joint"}, "chassis"), std::runtime_error);
}

TEST(UrdfGeometry, SimModelComposesMassAndWheelsFromTheUrdf) {
  const std::string urdf = readFile(OMNI_URDF_PATH);
  const omni_description::SimRobotModel m = simModelFromUrdf(urdf, defaultWheelJoints());
  // Chassis 3.0 kg and four 0.25 kg wheels (the marker links carry no mass).
  EXPECT_NEAR(m.mass, 4.0, 0.05);
  EXPECT_NEAR(m.com.x(), 0.0, 0.005);
  EXPECT_NEAR(m.com.y(), 0.0, 1e-9);
  EXPECT_GT(m.com.z(), 0.04);
  EXPECT_LT(m.com.z(), 0.10);
  // A symmetric, positive-definite inertia with yaw the largest principal moment.
  EXPECT_LT((m.inertia - m.inertia.transpose()).norm(), 1e-12);
  EXPECT_GT(m.inertia(2, 2), m.inertia(0, 0));
  EXPECT_GT(m.inertia.determinant(), 0.0);
  ASSERT_EQ(m.wheels.size(), 4u);
  const auto expected = paperWheels();
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT((m.wheels[i].hub.head<2>() - expected[i].position).norm(), 1e-9);
    EXPECT_NEAR(m.wheels[i].hub.z(), kRadius, 1e-9);
    // The hub moves along axle × z for a positive joint speed: the drive direction.
    const Eigen::Vector3d drive = m.wheels[i].axle.cross(Eigen::Vector3d::UnitZ());
    EXPECT_LT((drive.head<2>() - expected[i].drive_direction).norm(), 1e-6);
    EXPECT_GT(m.wheels[i].axle_inertia, 0.0);
  }
  EXPECT_NEAR(m.body_radius, 0.13, 1e-9);
}

TEST(UrdfGeometry, MarkersAreTheTwoBallsOfInterfaces) {
  const auto markers = markersFromUrdf(readFile(OMNI_URDF_PATH));
  ASSERT_EQ(markers.size(), 2u);
  // Blue at the centre, green 0.12 m ahead, both 0.20 m up, 40 mm in diameter.
  EXPECT_LT((markers[0].position - Eigen::Vector3d(0, 0, 0.20)).norm(), 1e-9);
  EXPECT_LT((markers[1].position - Eigen::Vector3d(0.12, 0, 0.20)).norm(), 1e-9);
  EXPECT_NEAR(markers[0].radius, 0.02, 1e-12);
  EXPECT_NEAR(markers[1].radius, 0.02, 1e-12);
  EXPECT_GT(markers[0].rgba(2), markers[0].rgba(1));  // blue
  EXPECT_GT(markers[1].rgba(1), markers[1].rgba(2));  // green
  EXPECT_THROW(markersFromUrdf(readFile(OMNI_URDF_PATH), {"chassis_link"}), std::runtime_error);
}

TEST(UrdfGeometry, HullHoldsWheelsAndMarkers) {
  const RobotHull hull = hullFromUrdf(readFile(OMNI_URDF_PATH));
  // The wheels' outer faces at 0.15 + 0.015 m; the balls' tops at 0.20 + 0.02 m.
  EXPECT_GE(hull.radius, 0.165);
  EXPECT_LT(hull.radius, 0.175);
  EXPECT_NEAR(hull.height, 0.22, 1e-9);
  // Link by link: the chassis drum up to 0.11 m, each wheel's tyre, each ball on its mast.
  std::map<std::string, HullPart> parts;
  for (const HullPart& part : hull.parts) parts[part.link] = part;
  ASSERT_EQ(parts.count("chassis_link"), 1u);
  const auto support = [&](const std::string& link, double deg) {
    return parts[link].support[static_cast<std::size_t>(std::lround(deg / 5.0)) % 72];
  };
  EXPECT_NEAR(support("chassis_link", 0), 0.13, 1e-9);
  EXPECT_NEAR(support("chassis_link", 135), 0.13, 1e-9);
  EXPECT_NEAR(parts["chassis_link"].height, 0.11, 1e-9);
  // wheel_0 at (0, -0.15), its axle along y: the tyre 0.1 m long in x, 0.03 m wide in y.
  ASSERT_EQ(parts.count("wheel_0_link"), 1u);
  EXPECT_NEAR(support("wheel_0_link", 270), 0.165, 1e-8);
  EXPECT_NEAR(support("wheel_0_link", 90), -0.135, 1e-8);
  EXPECT_NEAR(support("wheel_0_link", 0), 0.05, 1e-9);
  EXPECT_NEAR(parts["wheel_0_link"].height, 0.10, 1e-3);  // a roller's top at angle zero
  ASSERT_EQ(parts.count("marker_heading_link"), 1u);
  EXPECT_NEAR(support("marker_heading_link", 0), 0.14, 1e-9);
  EXPECT_NEAR(support("marker_heading_link", 180), -0.10, 1e-9);
  EXPECT_NEAR(parts["marker_heading_link"].height, 0.22, 1e-9);
  for (const HullPart& part : hull.parts) {
    EXPECT_LE(part.height, hull.height + 1e-9) << part.link;
    for (const Eigen::Vector2d& v : outline(part)) EXPECT_LE(v.norm(), hull.radius + 1e-9) << part.link;
    // Grown, every vertex moves out by at least the growth.
    const std::vector<Eigen::Vector2d> a = outline(part), b = outline(part, 0.02);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_GE((b[i] - a[i]).norm(), 0.02 - 1e-12) << part.link;
  }
  EXPECT_THROW(hullFromUrdf("<robot name='r'><link name='base_link'/></robot>"), std::runtime_error);
  const RobotHull box = hullFromUrdf(
      "<robot name='r'><link name='base_link'><visual><origin xyz='0.1 0 0.5' rpy='0 0 0'/>"
      "<geometry><box size='0.2 0.4 1.0'/></geometry></visual></link></robot>");
  EXPECT_NEAR(box.height, 1.0, 1e-9);
  EXPECT_GE(box.radius, std::hypot(0.2, 0.2) - 1e-9);
  EXPECT_LT(box.radius, std::hypot(0.2, 0.2) * 1.01);
}
