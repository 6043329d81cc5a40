#include "omni_sim/omni_physics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <btBulletDynamicsCommon.h>

// The float64 build of Bullet is linked through its pkg-config file, which also defines
// BT_USE_DOUBLE_PRECISION: a mismatch would break the ABI silently.
static_assert(sizeof(btScalar) == sizeof(double), "build against bullet-float64");

namespace omni_sim {
namespace {

btVector3 toBt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d toEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform toBt(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), toBt(t.translation()));
}

Eigen::Isometry3d toEigen(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = toEigen(t.getOrigin());
  return out;
}

// Ray test that sees only static geometry (the floor), never the chassis itself.
struct StaticOnlyRay : btCollisionWorld::ClosestRayResultCallback {
  StaticOnlyRay(const btVector3& from, const btVector3& to) : ClosestRayResultCallback(from, to) {
    m_collisionFilterGroup = btBroadphaseProxy::DefaultFilter;
    m_collisionFilterMask = btBroadphaseProxy::StaticFilter;
  }
};

}  // namespace

FloorParams floorByName(const std::string& name) {
  if (name == "carpet") return FloorParams{"carpet", 0.9, 0.002, 0.5};
  // Plastic rollers on a hard, smooth floor: a sixth of the grip and four times the creep.
  // 0.15 × 9.8 N = 1.5 N per wheel, below the 1.9 N (speeding up at 0.8 m/s²) and 2.8 N
  // (braking at 1.2 m/s²) that the two wheels driving an axis need at the default limits.
  if (name == "hard") return FloorParams{"hard", 0.15, 0.008, 0.2};
  throw std::invalid_argument("parameter 'floor' is '" + name + "'; allowed: carpet, hard");
}

std::string validate(const PhysicsParams& p) {
  auto bad = [](const std::string& name, double v, const char* allowed) {
    std::ostringstream s;
    s << "parameter '" << name << "' is " << v << "; allowed: " << allowed;
    return s.str();
  };
  if (!(p.step > 0.0 && p.step <= 0.01)) return bad("physics/step", p.step, "(0, 0.01] s");
  if (!(p.gravity > 0.0 && std::isfinite(p.gravity))) return bad("physics/gravity", p.gravity, "> 0");
  if (!(p.suspension_stiffness > 0.0 && std::isfinite(p.suspension_stiffness)))
    return bad("physics/suspension_stiffness", p.suspension_stiffness, "> 0");
  if (!(p.suspension_damping >= 0.0 && std::isfinite(p.suspension_damping)))
    return bad("physics/suspension_damping", p.suspension_damping, ">= 0");
  if (!(p.suspension_travel > 0.0 && p.suspension_travel < 0.1))
    return bad("physics/suspension_travel", p.suspension_travel, "(0, 0.1) m");
  if (p.contact_iterations < 1 || p.contact_iterations > 100)
    return bad("physics/contact_iterations", p.contact_iterations, "1 ... 100");
  return {};
}

double GroundTruth::yaw() const {
  const Eigen::Matrix3d& r = pose.linear();
  return std::atan2(r(1, 0), r(0, 0));
}

namespace {

// Obstacles are a collision group of their own that meets only the robot: not the floor
// (they stand on it by construction) and not the wheels' floor rays.
constexpr int kObstacleGroup = 64;
// The wheels' collision boxes stop this far above the floor: they never touch it, so the
// floor contact stays the wheel model's alone, yet they meet any obstacle taller than this.
constexpr double kWheelClearance = 0.02;
// A contact starts at a penetration (or gap) below kTouch and ends once every point of the
// pair has stayed clear by more than kClear for kRelease: a push that chatters or bounces at
// the surface counts once.
constexpr double kTouch = 0.0005;
constexpr double kClear = 0.005;
constexpr double kRelease = 0.25;  // s

struct ObstacleBody {
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
  bool touching = false;
  double clear_since = -1.0;  // s; while touching, since when it has been clear
};

btTransform obstacleTransform(const Obstacle& o, double t) {
  const Eigen::Vector2d c = o.centreAt(t);
  return btTransform(btQuaternion(btVector3(0, 0, 1), o.yaw), btVector3(c.x(), c.y(), 0.5 * o.height));
}

// Any contact closer than kTouch between two bodies.
struct OverlapTest : btCollisionWorld::ContactResultCallback {
  bool overlap = false;
  btScalar addSingleResult(btManifoldPoint& p, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (p.getDistance() < kTouch) overlap = true;
    return 0;
  }
};

}  // namespace

struct OmniPhysics::Bullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btStaticPlaneShape floor_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> floor;
  btCylinderShapeZ body_cylinder;
  btCompoundShape body_shape;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
  std::vector<std::unique_ptr<btBoxShape>> wheel_boxes;
  std::vector<ObstacleBody> obstacles;  // in step with OmniPhysics::obstacle_specs_
  explicit Bullet(const btVector3& half) : body_cylinder(half) {}
};

OmniPhysics::OmniPhysics(const SimRobotModel& model, const FloorParams& floor,
                         const PhysicsParams& physics, const MotorParams& motor,
                         const DriverParams& driver)
    : model_(model), floor_(floor), physics_(physics) {
  if (const std::string e = validate(physics_); !e.empty()) throw std::invalid_argument(e);
  if (!(model_.mass > 0.0)) throw std::invalid_argument("robot mass must be > 0 (URDF inertials)");
  if (model_.wheels.size() < 3) throw std::invalid_argument("the simulation needs at least 3 wheels");
  if (!(floor_.friction > 0.0) || !(floor_.creep >= 0.0) || !(floor_.roller_drag >= 0.0))
    throw std::invalid_argument("floor parameters must be positive");

  for (const SimWheel& w : model_.wheels) {
    if (!(w.radius > 0.0)) throw std::invalid_argument("wheel '" + w.joint_name + "' has no radius");
    const double inertia = w.axle_inertia + reflectedInertia(motor);
    if (!(inertia > 0.0)) throw std::invalid_argument("wheel '" + w.joint_name + "' has no inertia");
    wheels_.push_back(Wheel{w, inertia, MotorDriver(motor, driver), {}});
    wheels_.back().geometry.axle.normalize();
  }

  // The Bullet body frame is the COM with principal axes.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(model_.inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) *= -1.0;
  Eigen::Isometry3d base_from_body = Eigen::Isometry3d::Identity();
  base_from_body.linear() = axes;
  base_from_body.translation() = model_.com;
  body_from_base_ = base_from_body.inverse();
  const Eigen::Vector3d moments = eig.eigenvalues().cwiseMax(1e-6);

  bullet_ = std::make_unique<Bullet>(
      btVector3(model_.body_radius, model_.body_radius, 0.5 * model_.body_height));
  bullet_->world.setGravity(btVector3(0, 0, -physics_.gravity));

  btRigidBody::btRigidBodyConstructionInfo floor_info(0.0, nullptr, &bullet_->floor_shape);
  floor_info.m_friction = floor_.friction;
  bullet_->floor = std::make_unique<btRigidBody>(floor_info);
  bullet_->world.addRigidBody(bullet_->floor.get(), btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);

  Eigen::Isometry3d cylinder_in_base = Eigen::Isometry3d::Identity();
  cylinder_in_base.translation() << 0.0, 0.0, model_.body_z;
  bullet_->body_shape.addChildShape(toBt(body_from_base_ * cylinder_in_base), &bullet_->body_cylinder);
  // The wheels stand out of the chassis: each is a box round its tyre, for obstacles to meet.
  for (const Wheel& w : wheels_) {
    const SimWheel& g = w.geometry;
    const double top = g.hub.z() + g.radius;
    if (top <= kWheelClearance) continue;
    bullet_->wheel_boxes.push_back(
        std::make_unique<btBoxShape>(btVector3(0.5 * g.width, g.radius, 0.5 * (top - kWheelClearance))));
    Eigen::Isometry3d box_in_base = Eigen::Isometry3d::Identity();
    box_in_base.linear() =
        Eigen::AngleAxisd(std::atan2(g.axle.y(), g.axle.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    box_in_base.translation() << g.hub.x(), g.hub.y(), 0.5 * (top + kWheelClearance);
    bullet_->body_shape.addChildShape(toBt(body_from_base_ * box_in_base), bullet_->wheel_boxes.back().get());
  }
  bullet_->motion = std::make_unique<btDefaultMotionState>();
  btRigidBody::btRigidBodyConstructionInfo info(model_.mass, bullet_->motion.get(),
                                                &bullet_->body_shape, toBt(moments));
  info.m_friction = 0.3;  // chassis rubbing the floor, should it ever touch
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  bullet_->body = std::make_unique<btRigidBody>(info);
  bullet_->body->setActivationState(DISABLE_DEACTIVATION);
  bullet_->world.addRigidBody(bullet_->body.get());
  reset(0.0, 0.0, 0.0);
}

OmniPhysics::~OmniPhysics() {
  if (bullet_) {
    for (ObstacleBody& o : bullet_->obstacles) bullet_->world.removeRigidBody(o.body.get());
    bullet_->world.removeRigidBody(bullet_->body.get());
    bullet_->world.removeRigidBody(bullet_->floor.get());
  }
}

void OmniPhysics::reset(double x, double y, double yaw) {
  // Start on the settled suspension: each wheel carries its share of the weight.
  const double sag = model_.mass * physics_.gravity /
                     (static_cast<double>(wheels_.size()) * physics_.suspension_stiffness);
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  world_from_base.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_base.translation() << x, y, -sag;
  const btTransform t = toBt(world_from_base * body_from_base_.inverse());
  btRigidBody& body = *bullet_->body;
  body.setWorldTransform(t);
  bullet_->motion->setWorldTransform(t);
  body.setLinearVelocity(btVector3(0, 0, 0));
  body.setAngularVelocity(btVector3(0, 0, 0));
  body.clearForces();
  for (Wheel& w : wheels_) {
    w.state = WheelState{};
    w.driver.setTarget(0.0);
  }
}

void OmniPhysics::holdLifted(double height) {
  if (!(std::isfinite(height) && height > physics_.suspension_travel && height <= 1.0))
    throw std::invalid_argument("lift height is " + std::to_string(height) + " m; allowed: (" +
                                std::to_string(physics_.suspension_travel) + ", 1] m (above the suspension travel)");
  const GroundTruth g = groundTruth();
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  world_from_base.linear() = Eigen::AngleAxisd(g.yaw(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_base.translation() << g.pose.translation().x(), g.pose.translation().y(), height;
  const btTransform t = toBt(world_from_base * body_from_base_.inverse());
  btRigidBody& body = *bullet_->body;
  // Held as blocks hold it: no weight on it, nothing moves it.
  body.setGravity(btVector3(0, 0, 0));
  body.setMassProps(0.0, btVector3(0, 0, 0));
  body.setWorldTransform(t);
  bullet_->motion->setWorldTransform(t);
  body.setLinearVelocity(btVector3(0, 0, 0));
  body.setAngularVelocity(btVector3(0, 0, 0));
  body.clearForces();
  lifted_ = true;
}

void OmniPhysics::setWheelTargets(const std::vector<double>& targets) {
  if (targets.size() != wheels_.size())
    throw std::invalid_argument("expected " + std::to_string(wheels_.size()) + " wheel targets");
  for (std::size_t i = 0; i < wheels_.size(); ++i) wheels_[i].driver.setTarget(targets[i]);
}

void OmniPhysics::step() {
  const double dt = physics_.step;
  // Motors: the driver's PI loop sets the bridge voltage; the motor torque spins the wheel.
  for (Wheel& w : wheels_) {
    const double voltage = w.driver.update(dt, w.state.angle);
    if (w.driver.stalled()) {
      w.state.torque = 0.0;
      w.state.speed = 0.0;
      continue;
    }
    w.state.torque = w.driver.wheelTorque(voltage, w.state.speed);
    w.state.speed += dt * w.state.torque / w.inertia;
  }
  applyContacts(dt);
  moveKinematicObstacles(time_ + dt);
  bullet_->world.stepSimulation(dt, 0);
  for (Wheel& w : wheels_) w.state.angle += w.state.speed * dt;
  time_ += dt;
  countCollisions();
}

void OmniPhysics::moveKinematicObstacles(double t) {
  // Bullet takes a kinematic body's velocity from its motion state's pose at the step's end.
  for (std::size_t i = 0; i < obstacle_specs_.size(); ++i)
    if (obstacle_specs_[i].moving()) bullet_->obstacles[i].motion->setWorldTransform(obstacleTransform(obstacle_specs_[i], t));
}

void OmniPhysics::countCollisions() {
  if (obstacle_specs_.empty()) return;
  std::vector<double> nearest(obstacle_specs_.size(), std::numeric_limits<double>::infinity());
  btDispatcher& dispatcher = bullet_->dispatcher;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const btCollisionObject* other = a == bullet_->body.get() ? b : b == bullet_->body.get() ? a : nullptr;
    if (!other) continue;
    for (std::size_t i = 0; i < bullet_->obstacles.size(); ++i) {
      if (bullet_->obstacles[i].body.get() != other) continue;
      for (int k = 0; k < manifold->getNumContacts(); ++k)
        nearest[i] = std::min(nearest[i], static_cast<double>(manifold->getContactPoint(k).getDistance()));
    }
  }
  for (std::size_t i = 0; i < nearest.size(); ++i) {
    ObstacleBody& o = bullet_->obstacles[i];
    if (!o.touching) {
      if (nearest[i] < kTouch) {
        o.touching = true;
        o.clear_since = -1.0;
        ++collisions_;
      }
    } else if (nearest[i] <= kClear) {
      o.clear_since = -1.0;
    } else if (o.clear_since < 0.0) {
      o.clear_since = time_;
    } else if (time_ - o.clear_since >= kRelease) {
      o.touching = false;
    }
  }
}

std::string OmniPhysics::placeObstacle(Obstacle o) {
  o.since = time_;
  if (const std::string e = validate(o); !e.empty()) return e;
  ObstacleBody made;
  const double hx = 0.5 * o.size_x, hy = o.shape == Obstacle::Shape::Cylinder ? hx : 0.5 * o.size_y;
  if (o.shape == Obstacle::Shape::Cylinder)
    made.shape = std::make_unique<btCylinderShapeZ>(btVector3(hx, hx, 0.5 * o.height));
  else
    made.shape = std::make_unique<btBoxShape>(btVector3(hx, hy, 0.5 * o.height));
  made.motion = std::make_unique<btDefaultMotionState>(obstacleTransform(o, time_));
  btRigidBody::btRigidBodyConstructionInfo info(0.0, made.motion.get(), made.shape.get());
  info.m_friction = 0.5;
  made.body = std::make_unique<btRigidBody>(info);
  if (o.moving()) {
    made.body->setCollisionFlags(made.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    made.body->setActivationState(DISABLE_DEACTIVATION);
  }
  OverlapTest overlap;
  bullet_->world.contactPairTest(bullet_->body.get(), made.body.get(), overlap);
  if (overlap.overlap) {
    const GroundTruth gt = groundTruth();
    std::ostringstream s;
    s << "obstacle '" << o.name << "' at (" << o.x << ", " << o.y << ") would overlap the robot at ("
      << gt.pose.translation().x() << ", " << gt.pose.translation().y() << ")";
    return s.str();
  }
  std::size_t i = 0;
  while (i < obstacle_specs_.size() && obstacle_specs_[i].name != o.name) ++i;
  if (i < obstacle_specs_.size()) {
    made.touching = bullet_->obstacles[i].touching;
    bullet_->world.removeRigidBody(bullet_->obstacles[i].body.get());
    obstacle_specs_[i] = o;
    bullet_->obstacles[i] = std::move(made);
  } else {
    obstacle_specs_.push_back(o);
    bullet_->obstacles.push_back(std::move(made));
  }
  bullet_->world.addRigidBody(bullet_->obstacles[i].body.get(), kObstacleGroup, btBroadphaseProxy::DefaultFilter);
  return {};
}

bool OmniPhysics::removeObstacle(const std::string& name) {
  for (std::size_t i = 0; i < obstacle_specs_.size(); ++i) {
    if (obstacle_specs_[i].name != name) continue;
    bullet_->world.removeRigidBody(bullet_->obstacles[i].body.get());
    bullet_->obstacles.erase(bullet_->obstacles.begin() + static_cast<std::ptrdiff_t>(i));
    obstacle_specs_.erase(obstacle_specs_.begin() + static_cast<std::ptrdiff_t>(i));
    return true;
  }
  return false;
}

void OmniPhysics::applyContacts(double dt) {
  btRigidBody& body = *bullet_->body;
  const btTransform& world_from_body = body.getCenterOfMassTransform();
  const Eigen::Isometry3d world_from_base = toEigen(world_from_body) * body_from_base_;
  const Eigen::Vector3d com = toEigen(world_from_body.getOrigin());
  const Eigen::Vector3d down = -world_from_base.linear().col(2);
  const btMatrix3x3& inv_inertia = body.getInvInertiaTensorWorld();
  const double inv_mass = body.getInvMass();

  struct Contact {
    Wheel* wheel;
    btVector3 rel;    // contact point relative to the COM
    btVector3 drive;  // unit, along the floor
    btVector3 side;   // unit, along the free rollers
    double inv_mass_drive, inv_mass_side;
    double limit;     // Coulomb bound on the impulse
    double drive_impulse = 0.0, side_impulse = 0.0;
  };
  Contact contacts[8];
  std::size_t n = 0;

  auto effectiveInverseMass = [&](const btVector3& rel, const btVector3& dir) {
    const btVector3 arm = rel.cross(dir);
    return inv_mass + arm.dot(inv_inertia * arm);
  };

  for (Wheel& w : wheels_) {
    WheelState& s = w.state;
    s.in_contact = false;
    s.normal_load = 0.0;
    s.slip = 0.0;
    const Eigen::Vector3d hub = world_from_base * w.geometry.hub;
    const double reach = w.geometry.radius + physics_.suspension_travel;
    StaticOnlyRay ray(toBt(hub), toBt(hub + reach * down));
    bullet_->world.rayTest(ray.m_rayFromWorld, ray.m_rayToWorld, ray);
    if (!ray.hasHit()) continue;
    const double compression = w.geometry.radius - ray.m_closestHitFraction * reach;
    if (compression <= 0.0) continue;
    const btVector3 normal = ray.m_hitNormalWorld.normalized();
    const btVector3 rel = ray.m_hitPointWorld - toBt(com);
    const double closing = -body.getVelocityInLocalPoint(rel).dot(normal);
    const double load = std::max(0.0, physics_.suspension_stiffness * compression +
                                          physics_.suspension_damping * closing);
    body.applyForce(load * normal, rel);
    s.in_contact = load > 0.0;
    s.normal_load = load;
    if (!s.in_contact || n == 8) continue;

    const btVector3 axle = toBt(world_from_base.linear() * w.geometry.axle);
    btVector3 drive = axle.cross(normal);
    if (drive.length2() < 1e-12) continue;
    drive.normalize();
    Contact c{&w, rel, drive, normal.cross(drive), 0, 0, floor_.friction * load * dt};
    c.inv_mass_drive = effectiveInverseMass(rel, c.drive);
    c.inv_mass_side = effectiveInverseMass(rel, c.side);
    contacts[n++] = c;
  }

  // Sequential impulses: the rim speed and the floor speed under it are made to agree up to
  // the creep compliance, within the Coulomb bound; the rollers take a little drag.
  for (int iter = 0; iter < physics_.contact_iterations; ++iter) {
    for (std::size_t k = 0; k < n; ++k) {
      Contact& c = contacts[k];
      Wheel& w = *c.wheel;
      const double r = w.geometry.radius;
      const btVector3 v = body.getVelocityInLocalPoint(c.rel);
      const double rim = w.driver.stalled() ? 0.0 : r * w.state.speed;
      const double wheel_term = w.driver.stalled() ? 0.0 : r * r / w.inertia;
      const double denom = c.inv_mass_drive + wheel_term + floor_.creep / dt;
      double total = std::clamp(c.drive_impulse + (rim - v.dot(c.drive)) / denom, -c.limit, c.limit);
      const double delta = total - c.drive_impulse;
      c.drive_impulse = total;
      body.applyImpulse(delta * c.drive, c.rel);
      if (!w.driver.stalled()) w.state.speed -= r * delta / w.inertia;

      // Roller drag, implicit so that any drag coefficient is stable.
      const double side_speed = body.getVelocityInLocalPoint(c.rel).dot(c.side);
      const double side_denom = c.inv_mass_side + 1.0 / std::max(floor_.roller_drag * dt, 1e-12);
      total = std::clamp(c.side_impulse - side_speed / side_denom, -c.limit, c.limit);
      body.applyImpulse((total - c.side_impulse) * c.side, c.rel);
      c.side_impulse = total;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    Contact& c = contacts[k];
    const double rim = c.wheel->driver.stalled() ? 0.0 : c.wheel->geometry.radius * c.wheel->state.speed;
    c.wheel->state.slip = body.getVelocityInLocalPoint(c.rel).dot(c.drive) - rim;
  }
}

GroundTruth OmniPhysics::groundTruth() const {
  const btRigidBody& body = *bullet_->body;
  GroundTruth gt;
  gt.pose = toEigen(body.getCenterOfMassTransform()) * body_from_base_;
  const btVector3 rel = toBt(gt.pose.translation()) - body.getCenterOfMassPosition();
  gt.linear = toEigen(body.getVelocityInLocalPoint(rel));
  gt.angular = toEigen(body.getAngularVelocity());
  return gt;
}

}  // namespace omni_sim
