// The simulated base as hardware the control loop loads by name ("bullet",
// hardware_plugins.xml): the Bullet world with the robot in it, and the simulator's clock.
#include <pluginlib/class_list_macros.hpp>
#include <ros/console.h>

#include "omni_description/ros_params.hpp"
#include "omni_hw/hardware_plugin.hpp"
#include "omni_hw/motor_params_ros.hpp"
#include "omni_sim/driver_params_ros.hpp"
#include "omni_sim/ground_truth_robot_hw.hpp"
#include "omni_sim/lockstep_clock.hpp"
#include "omni_sim/obstacle_ros.hpp"
#include "omni_sim/true_geometry.hpp"

using omni_description::ParameterError;
using omni_description::readParam;
using omni_description::readRange;

namespace omni_sim {

class BulletHardware : public omni_hw::HardwarePlugin {
 public:
  omni_hw::Hardware create(const omni_hw::HardwareSetup& setup) override {
    const ros::NodeHandle& pnh = setup.pnh;
    FloorParams floor;
    try {
      floor = floorByName(readParam<std::string>(pnh, "floor", "carpet"));
    } catch (const std::invalid_argument& e) {
      throw ParameterError(e.what());
    }
    PhysicsParams physics;
    physics.step = readRange(pnh, "physics/step", physics.step, 0.0, 0.01);
    physics.suspension_stiffness =
        readRange(pnh, "physics/suspension_stiffness", physics.suspension_stiffness, 0.0, 1e7);
    physics.suspension_damping =
        readRange(pnh, "physics/suspension_damping", physics.suspension_damping, 0.0, 1e5, false);
    physics.contact_iterations = readParam(pnh, "physics/contact_iterations", physics.contact_iterations);
    if (const std::string e = validate(physics); !e.empty()) throw ParameterError(e);
    const double start_x = readRange(pnh, "start_x", 0.0, -100.0, 100.0, false);
    const double start_y = readRange(pnh, "start_y", 0.0, -100.0, 100.0, false);
    const double start_yaw = readRange(pnh, "start_yaw", 0.0, -10.0, 10.0, false);
    const double gt_rate = readRange(pnh, "ground_truth_rate", 100.0, 0.0, 1000.0);
    // The launch's obstacles, placed once simulated time reaches obstacles_at: after the
    // obstacle sensing has learned the empty floor, when it learns at start.
    std::vector<Obstacle> obstacles = obstaclesFromParam(pnh, "obstacles");
    const double obstacles_at = readRange(pnh, "obstacles_at", 0.0, 0.0, 3600.0, false);
    // The wheels the world really has; the controller keeps the URDF's (or its calibration's).
    TrueGeometry truth;
    truth.radius_scale = readParam(pnh, "true_wheel_radius_scale", truth.radius_scale);
    truth.wheel_distance = readParam(pnh, "true_wheel_distance", truth.wheel_distance);
    if (const std::string e = validate(truth, setup.model, pnh.getNamespace() + "/"); !e.empty())
      throw ParameterError("parameter " + e);

    auto world = std::make_unique<OmniPhysics>(withTrueGeometry(setup.model, truth), floor, physics, omni_hw::readMotorParams(pnh),
                                               readDriverParams(pnh));
    world->reset(start_x, start_y, start_yaw);
    // On blocks: the chassis held in the air, for the wheel check.
    if (readParam(pnh, "on_blocks", false)) {
      const double lift = readRange(pnh, "lift_height", 0.05, physics.suspension_travel, 1.0);
      world->holdLifted(lift);
      ROS_INFO("Bullet fake hardware: on blocks, the chassis held %.3f m above the floor", lift);
    }
    ros::NodeHandle nh = setup.nh;
    const std::size_t n_obstacles = obstacles.size();
    auto robot = std::make_unique<GroundTruthRobotHW>(setup.joints, std::move(world), nh, gt_rate,
                                                      std::move(obstacles), obstacles_at);
    GroundTruthRobotHW* state = robot.get();
    auto clock = std::make_unique<LockstepClock>(nh, pnh, setup.loop_rate,
                                                 [state](double time) { state->publishState(time); });
    ROS_INFO("Bullet fake hardware: floor '%s' (mu %.2f), start (%.3f, %.3f, %.3f rad), %.0f Hz physics, "
             "%zu obstacles at %.2f s",
             floor.name.c_str(), floor.friction, start_x, start_y, start_yaw, 1.0 / physics.step, n_obstacles,
             obstacles_at);
    return {std::move(robot), std::move(clock)};
  }
};

}  // namespace omni_sim

PLUGINLIB_EXPORT_CLASS(omni_sim::BulletHardware, omni_hw::HardwarePlugin)
