// Bullet physics of the four-omniwheel base (ROS-free).
//
// Contact model: the chassis is one Bullet rigid body (mass and inertia of the whole robot
// from the URDF) over a static floor plane. Each omniwheel is a spinning inertia attached to
// it, not a Bullet body: a ray from the hub finds the floor, a stiff spring-damper gives the
// normal load, and a velocity-level contact impulse couples the rim to the floor along the
// drive direction only, with a Coulomb limit mu·N and a small creep compliance. Across the
// drive direction the free rollers only add a little viscous drag.
// Why not the alternatives: anisotropic friction on a cylinder contact and six roller
// bodies per wheel both rely on cylinder contacts that chatter and jitter at rest, and the
// roller bodies (24 small bodies, changing contacts as rollers hand over) cost far more
// than the 100x real-time target allows at a 1 kHz step. The impulse model solves the
// rolling constraint implicitly (stable at 1 ms), reproduces slip past the friction
// limit, and costs four ray tests and a few scalar updates per step.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omni_description/sim_model.hpp"
#include "omni_sim/motor_driver.hpp"
#include "omni_sim/obstacle.hpp"

class btDiscreteDynamicsWorld;
class btRigidBody;

namespace omni_sim {

// The robot as the URDF describes it (omni_description reads it).
using omni_description::SimRobotModel;
using omni_description::SimWheel;

struct FloorParams {
  std::string name = "carpet";
  double friction = 0.9;     // Coulomb mu between rollers and floor
  double creep = 0.002;      // (m/s) of slip per N of traction: carpet pile gives a little
  double roller_drag = 0.5;  // N per m/s across the drive direction (roller bearings)
};
// "carpet": plastic rollers grip the pile, little slip. "hard": a smooth hard floor, where
// the rollers slip when the base accelerates or changes direction quickly (the paper's problem).
FloorParams floorByName(const std::string& name);

struct PhysicsParams {
  double step = 0.001;                  // s (1 kHz)
  double gravity = 9.81;                // m/s²
  double suspension_stiffness = 2.0e4;  // N/m per wheel: 0.5 mm static sag
  double suspension_damping = 180.0;    // N·s/m per wheel: about 0.7 of critical
  double suspension_travel = 0.01;      // m the ray reaches below the rim
  int contact_iterations = 8;           // Gauss-Seidel passes over the wheel contacts
};
std::string validate(const PhysicsParams& p);

struct GroundTruth {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // base_link in world
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();        // base_link origin velocity, world
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();       // world
  double yaw() const;
};

struct WheelState {
  double angle = 0.0;        // rad, joint convention
  double speed = 0.0;        // rad/s
  double torque = 0.0;       // N·m at the wheel, from the motor
  double normal_load = 0.0;  // N
  double slip = 0.0;         // m/s, floor speed under the rim minus rim speed, along drive
  bool in_contact = false;
};

class OmniPhysics {
 public:
  OmniPhysics(const SimRobotModel& model, const FloorParams& floor, const PhysicsParams& physics,
              const MotorParams& motor, const DriverParams& driver);
  ~OmniPhysics();
  OmniPhysics(const OmniPhysics&) = delete;
  OmniPhysics& operator=(const OmniPhysics&) = delete;

  // Puts base_link at (x, y, yaw) on the floor, at rest, with the suspension settled.
  void reset(double x, double y, double yaw);
  // On blocks: the chassis held still `height` metres above the floor (> the suspension
  // travel, so no wheel touches it) at its current x, y and yaw, for turning the wheels in the
  // air. Throws std::invalid_argument for a height the wheels would still reach.
  void holdLifted(double height);
  bool lifted() const { return lifted_; }
  // Wheel-speed targets (rad/s) for the motor drivers; non-finite values become zero.
  void setWheelTargets(const std::vector<double>& targets);
  // One physics step: drivers, motors, wheel contacts, rigid-body integration.
  void step();

  double time() const { return time_; }
  double stepSize() const { return physics_.step; }
  std::size_t wheelCount() const { return wheels_.size(); }
  const WheelState& wheel(std::size_t i) const { return wheels_.at(i).state; }
  MotorDriver& driver(std::size_t i) { return wheels_.at(i).driver; }
  GroundTruth groundTruth() const;
  const FloorParams& floor() const { return floor_; }

  // Obstacles: immovable rigid bodies, or kinematic ones moving at their velocity, that the
  // robot's chassis and wheels collide with (the wheels' floor rays pass through them).
  // Places `o` from now on (its `since` becomes time()), or moves and resizes the obstacle of
  // that name. Returns why not ("" when placed): a bad value, or an overlap with the robot.
  std::string placeObstacle(Obstacle o);
  // False when there is no obstacle of that name.
  bool removeObstacle(const std::string& name);
  const std::vector<Obstacle>& obstacles() const { return obstacle_specs_; }
  // Robot-obstacle contact onsets so far: one per obstacle each time it starts touching
  // the robot after having been clear of it.
  unsigned collisionCount() const { return collisions_; }

 private:
  struct Wheel {
    SimWheel geometry;
    double inertia;  // wheel plus reflected motor inertia about the axle
    MotorDriver driver;
    WheelState state;
  };
  void applyContacts(double dt);

  SimRobotModel model_;
  FloorParams floor_;
  PhysicsParams physics_;
  std::vector<Wheel> wheels_;
  Eigen::Isometry3d body_from_base_;  // base_link pose in the Bullet body (COM, principal) frame
  void moveKinematicObstacles(double t);
  void countCollisions();

  double time_ = 0.0;
  bool lifted_ = false;
  std::vector<Obstacle> obstacle_specs_;  // in step with the Bullet bodies
  unsigned collisions_ = 0;

  struct Bullet;
  std::unique_ptr<Bullet> bullet_;
};

}  // namespace omni_sim
