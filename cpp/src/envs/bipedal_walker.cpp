#include "treevo/envs/bipedal_walker.hpp"

#include <Box2D/Box2D.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "treevo/rng.hpp"

namespace treevo {

namespace {

// Gymnasium's constants (bipedal_walker.py), in its units.
constexpr double kFps = 50;
constexpr double kScale = 30.0;
constexpr double kMotorsTorque = 80;
constexpr double kSpeedHip = 4;
constexpr double kSpeedKnee = 6;
constexpr double kLidarRange = 160 / kScale;
constexpr double kInitialRandom = 5;
constexpr double kLegDown = -8 / kScale;
constexpr double kLegW = 8 / kScale;
constexpr double kLegH = 34 / kScale;
constexpr double kViewportW = 600;
constexpr double kViewportH = 400;
constexpr double kTerrainStep = 14 / kScale;
constexpr int kTerrainLength = 200;
constexpr double kTerrainHeight = kViewportH / kScale / 4;
constexpr int kTerrainGrass = 10;
constexpr int kTerrainStartpad = 20;
constexpr double kFriction = 2.5;

constexpr std::uint16_t kGroundCategory = 0x0001;
constexpr std::uint16_t kWalkerCategory = 0x0020;

b2Vec2 vec(double x, double y) { return {static_cast<float>(x), static_cast<float>(y)}; }

// np.sign: -1, 0 or 1.
double sign(double x) { return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0; }

// The 10 lidar rays, from straight down (i = 0) forward in steps of 0.15 rad:
// (sin, -cos) of each angle times the range, the same every step.
struct Ray {
  double dx, dy;
};
const std::array<Ray, 10> kLidarRays = [] {
  std::array<Ray, 10> rays{};
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const double angle = 1.5 * static_cast<double>(i) / 10.0;
    rays[i] = {std::sin(angle) * kLidarRange, -std::cos(angle) * kLidarRange};
  }
  return rays;
}();

// The hull touching anything ends the episode; the lower legs report ground contact.
class ContactDetector final : public b2ContactListener {
 public:
  b2Body* hull = nullptr;
  std::array<b2Body*, 2> lower_legs{};
  bool game_over = false;
  std::array<bool, 2> ground_contact{};

  void BeginContact(b2Contact* contact) override { mark(contact, true); }
  void EndContact(b2Contact* contact) override { mark(contact, false); }

 private:
  void mark(b2Contact* contact, bool begins) {
    b2Body* a = contact->GetFixtureA()->GetBody();
    b2Body* b = contact->GetFixtureB()->GetBody();
    if (begins && (a == hull || b == hull)) game_over = true;
    for (std::size_t i = 0; i < lower_legs.size(); ++i)
      if (a == lower_legs[i] || b == lower_legs[i]) ground_contact[i] = begins;
  }
};

// The nearest ground hit along a ray: the walker's own fixtures are skipped.
class LidarCallback final : public b2RayCastCallback {
 public:
  float fraction = 1.0f;
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float hit) override {
    if ((fixture->GetFilterData().categoryBits & kGroundCategory) == 0) return -1.0f;
    fraction = hit;
    return hit;
  }
};

// BipedalWalker._generate_terrain: grass whose slope wanders, and on the hardcore
// course after each stretch of grass one obstacle of a kind drawn uniformly.
// Sizes are Gymnasium's (its integers(a, b) is a + [0, b - a)); the numbers
// come from treevo::Rng, in Gymnasium's order of draws. The half-hardcore course
// draws one number more after each stretch of grass: an obstacle or more grass.
WalkerCourse lay_course(Rng& rng, WalkerTerrain terrain) {
  enum class Ground { grass, stump, stairs, pit };
  const auto below = [&rng](int n) { return static_cast<int>(rng.next() % static_cast<std::uint64_t>(n)); };
  WalkerCourse course;
  course.ground_y.reserve(kTerrainLength);
  Ground state = Ground::grass;
  double velocity = 0.0;
  double y = kTerrainHeight;
  int counter = kTerrainStartpad;
  bool oneshot = false;
  int stair_steps = 0, stair_width = 0, stair_height = 0;
  double original_y = 0.0;
  for (int i = 0; i < kTerrainLength; ++i) {
    const double x = i * kTerrainStep;
    if (state == Ground::grass && !oneshot) {
      velocity = 0.8 * velocity + 0.01 * sign(kTerrainHeight - y);
      if (i > kTerrainStartpad) velocity += rng.uniform(-1.0, 1.0) / kScale;
      y += velocity;
    } else if (state == Ground::pit && oneshot) {
      counter = 3 + below(2);  // the pit is 3-4 steps wide between two walls 4 steps deep
      for (const int wall : {0, counter})
        course.boxes.push_back({x + wall * kTerrainStep, y - 4 * kTerrainStep, x + (wall + 1) * kTerrainStep, y});
      counter += 2;
      original_y = y;
    } else if (state == Ground::pit) {
      y = original_y;
      if (counter > 1) y -= 4 * kTerrainStep;
    } else if (state == Ground::stump && oneshot) {
      counter = 1 + below(2);  // a square of 1-2 steps
      course.boxes.push_back({x, y, x + counter * kTerrainStep, y + counter * kTerrainStep});
    } else if (state == Ground::stairs && oneshot) {
      stair_height = rng.uniform01() > 0.5 ? 1 : -1;  // up or down, one step a stair
      stair_width = 4;
      stair_steps = 3 + below(2);
      original_y = y;
      for (int s = 0; s < stair_steps; ++s)
        course.boxes.push_back({x + s * stair_width * kTerrainStep, y + (s * stair_height - 1) * kTerrainStep,
                                x + (s + 1) * stair_width * kTerrainStep, y + s * stair_height * kTerrainStep});
      counter = stair_steps * stair_width;
    } else if (state == Ground::stairs) {
      const double s = stair_steps * stair_width - counter - stair_height;
      y = original_y + s / stair_width * stair_height * kTerrainStep;
    }
    oneshot = false;
    course.ground_y.push_back(y);
    if (--counter == 0) {
      // One step keeps its height, then 5-9 steps of grass or (hardcore, after grass) an obstacle.
      counter = kTerrainGrass / 2 + below(kTerrainGrass - kTerrainGrass / 2);
      const bool obstacle = state == Ground::grass && terrain != WalkerTerrain::normal &&
                            (terrain == WalkerTerrain::hardcore || rng.uniform01() < 0.5);
      state = obstacle ? static_cast<Ground>(1 + below(3)) : Ground::grass;
      oneshot = true;
    }
  }
  return course;
}

}  // namespace

struct BipedalWalker::World {
  ContactDetector contacts;  // declared first: it outlives the world that calls it
  b2World world{b2Vec2(0.0f, -10.0f)};
  b2Body* hull = nullptr;
  std::array<b2Body*, 4> legs{};  // left upper, left lower, right upper, right lower
  std::array<b2RevoluteJoint*, 4> joints{};
  double prev_shaping = 0.0;

  World() { world.SetContactListener(&contacts); }

  void build(Rng& rng, WalkerTerrain terrain) {
    build_terrain(lay_course(rng, terrain));
    build_walker(rng);
  }

  // The obstacles first, then the ground's edges: Gymnasium's order of bodies.
  void build_terrain(const WalkerCourse& course) {
    b2FixtureDef fixture;
    fixture.friction = static_cast<float>(kFriction);
    fixture.filter.categoryBits = kGroundCategory;
    for (const auto& [x0, y0, x1, y1] : course.boxes) {
      b2PolygonShape box;
      const std::array<b2Vec2, 4> corners = {vec(x0, y0), vec(x1, y0), vec(x1, y1), vec(x0, y1)};
      box.Set(corners.data(), static_cast<int>(corners.size()));
      fixture.shape = &box;
      b2BodyDef body;  // static
      world.CreateBody(&body)->CreateFixture(&fixture);
    }
    const std::vector<double>& terrain_y = course.ground_y;
    for (int i = 0; i + 1 < kTerrainLength; ++i) {
      b2EdgeShape edge;
      edge.Set(vec(i * kTerrainStep, terrain_y[i]), vec((i + 1) * kTerrainStep, terrain_y[i + 1]));
      fixture.shape = &edge;
      b2BodyDef body;  // static
      world.CreateBody(&body)->CreateFixture(&fixture);
    }
  }

  void build_walker(Rng& rng) {
    const double init_x = kTerrainStep * kTerrainStartpad / 2;
    const double init_y = kTerrainHeight + 2 * kLegH;

    b2PolygonShape hull_shape;
    const std::array<b2Vec2, 5> hull_poly = {vec(-30 / kScale, 9 / kScale), vec(6 / kScale, 9 / kScale),
                                             vec(34 / kScale, 1 / kScale), vec(34 / kScale, -8 / kScale),
                                             vec(-30 / kScale, -8 / kScale)};
    hull_shape.Set(hull_poly.data(), static_cast<int>(hull_poly.size()));
    b2FixtureDef hull_fixture;
    hull_fixture.shape = &hull_shape;
    hull_fixture.density = 5.0f;
    hull_fixture.friction = 0.1f;
    hull_fixture.restitution = 0.0f;
    hull_fixture.filter.categoryBits = kWalkerCategory;
    hull_fixture.filter.maskBits = kGroundCategory;
    hull = dynamic_body(init_x, init_y, 0.0, hull_fixture);
    hull->ApplyForceToCenter(vec(rng.uniform(-kInitialRandom, kInitialRandom), 0.0), true);

    b2PolygonShape upper_shape;
    upper_shape.SetAsBox(static_cast<float>(kLegW / 2), static_cast<float>(kLegH / 2));
    b2PolygonShape lower_shape;
    lower_shape.SetAsBox(static_cast<float>(0.8 * kLegW / 2), static_cast<float>(kLegH / 2));
    b2FixtureDef leg_fixture;
    leg_fixture.density = 1.0f;
    leg_fixture.restitution = 0.0f;
    leg_fixture.filter.categoryBits = kWalkerCategory;
    leg_fixture.filter.maskBits = kGroundCategory;

    std::size_t k = 0;
    for (const int side : {-1, +1}) {
      leg_fixture.shape = &upper_shape;
      b2Body* upper = dynamic_body(init_x, init_y - kLegH / 2 - kLegDown, side * 0.05, leg_fixture);
      joints[k] = revolute(hull, upper, vec(0, kLegDown), vec(0, kLegH / 2), side, -0.8, 1.1);
      legs[k++] = upper;
      leg_fixture.shape = &lower_shape;
      b2Body* lower = dynamic_body(init_x, init_y - kLegH * 3 / 2 - kLegDown, side * 0.05, leg_fixture);
      joints[k] = revolute(upper, lower, vec(0, -kLegH / 2), vec(0, kLegH / 2), 1, -1.6, -0.1);
      legs[k++] = lower;
    }
    contacts.hull = hull;
    contacts.lower_legs = {legs[1], legs[3]};
  }

  b2Body* dynamic_body(double x, double y, double angle, const b2FixtureDef& fixture) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position = vec(x, y);
    def.angle = static_cast<float>(angle);
    b2Body* body = world.CreateBody(&def);
    body->CreateFixture(&fixture);
    return body;
  }

  b2RevoluteJoint* revolute(b2Body* a, b2Body* b, b2Vec2 anchor_a, b2Vec2 anchor_b, double speed, double lower,
                            double upper) {
    b2RevoluteJointDef def;
    def.bodyA = a;
    def.bodyB = b;
    def.localAnchorA = anchor_a;
    def.localAnchorB = anchor_b;
    def.referenceAngle = b->GetAngle() - a->GetAngle();  // pybox2d's joint defs set it so
    def.enableMotor = true;
    def.enableLimit = true;
    def.maxMotorTorque = static_cast<float>(kMotorsTorque);
    def.motorSpeed = static_cast<float>(speed);
    def.lowerAngle = static_cast<float>(lower);
    def.upperAngle = static_cast<float>(upper);
    return static_cast<b2RevoluteJoint*>(world.CreateJoint(&def));
  }

  // BipedalWalker.step: the motors, one physics step, the lidar, the observation and the reward.
  // `first` is reset's zero-action step, whose reward Gymnasium drops.
  StepResult advance(const std::array<float, 4>& action, double* obs, bool first) {
    std::array<double, 4> share{};  // each motor's share of its torque: |a| clipped to 1
    for (std::size_t i = 0; i < 4; ++i) {
      const double speed = (i % 2 == 0) ? kSpeedHip : kSpeedKnee;
      share[i] = std::min(std::fabs(static_cast<double>(action[i])), 1.0);
      joints[i]->SetMotorSpeed(static_cast<float>(speed * sign(action[i])));
      joints[i]->SetMaxMotorTorque(static_cast<float>(kMotorsTorque * share[i]));
    }
    world.Step(static_cast<float>(1.0 / kFps), 6 * 30, 2 * 30);

    const b2Vec2 pos = hull->GetPosition();
    const b2Vec2 vel = hull->GetLinearVelocity();
    obs[0] = hull->GetAngle();
    obs[1] = 2.0 * hull->GetAngularVelocity() / kFps;
    obs[2] = 0.3 * vel.x * (kViewportW / kScale) / kFps;
    obs[3] = 0.3 * vel.y * (kViewportH / kScale) / kFps;
    for (std::size_t leg = 0; leg < 2; ++leg) {
      double* o = obs + 4 + 5 * leg;
      o[0] = joints[2 * leg]->GetJointAngle();
      o[1] = joints[2 * leg]->GetJointSpeed() / kSpeedHip;
      o[2] = joints[2 * leg + 1]->GetJointAngle() + 1.0;
      o[3] = joints[2 * leg + 1]->GetJointSpeed() / kSpeedKnee;
      o[4] = contacts.ground_contact[leg] ? 1.0 : 0.0;
    }
    for (std::size_t i = 0; i < kLidarRays.size(); ++i) {
      LidarCallback lidar;
      world.RayCast(&lidar, pos, vec(pos.x + kLidarRays[i].dx, pos.y + kLidarRays[i].dy));
      obs[14 + i] = lidar.fraction;
    }

    const double shaping = 130 * pos.x / kScale - 5.0 * std::fabs(obs[0]);
    double reward = first ? 0.0 : shaping - prev_shaping;
    prev_shaping = shaping;
    for (const double used : share) reward -= 0.00035 * kMotorsTorque * used;
    bool terminated = false;
    if (contacts.game_over || pos.x < 0) {
      reward = -100;
      terminated = true;
    }
    if (pos.x > (kTerrainLength - kTerrainGrass) * kTerrainStep) terminated = true;
    // Gymnasium hands out the observation as float32.
    for (int i = 0; i < 24; ++i) obs[i] = static_cast<float>(obs[i]);
    return {reward, terminated};
  }
};

WalkerCourse bipedal_walker_course(std::uint64_t seed, WalkerTerrain terrain) {
  Rng rng(seed);
  return lay_course(rng, terrain);
}

namespace {
// Each course's Gymnasium id: the one map between the ids and the terrains (id(), the course by id).
constexpr std::array<std::pair<std::string_view, WalkerTerrain>, 3> kCourseIds = {{
    {BipedalWalker::kId, WalkerTerrain::normal},
    {BipedalWalker::kHardcoreId, WalkerTerrain::hardcore},
    {BipedalWalker::kHalfHardcoreId, WalkerTerrain::half_hardcore},
}};
}  // namespace

WalkerCourse bipedal_walker_course(std::uint64_t seed, std::string_view env_id) {
  const std::string_view name = without_namespace(env_id);
  std::string known;
  for (const auto& [id, terrain] : kCourseIds) {
    if (id == name) return bipedal_walker_course(seed, terrain);
    known += (known.empty() ? "" : ", ") + std::string(id);
  }
  throw std::invalid_argument("no walker course for \"" + std::string(env_id) + "\": expected one of " + known +
                              " (optionally prefixed by \"treevo/\")");
}

BipedalWalker::BipedalWalker(WalkerTerrain terrain) : terrain_(terrain) {}

std::string_view BipedalWalker::id() const {
  for (const auto& [id, terrain] : kCourseIds)
    if (terrain == terrain_) return id;
  return kId;  // unreachable: every terrain has its id
}
BipedalWalker::~BipedalWalker() = default;

ActionSpace BipedalWalker::action_space() const { return ActionSpace::box({-1, -1, -1, -1}, {1, 1, 1, 1}); }

void BipedalWalker::reset(std::uint64_t seed, double* obs) {
  // A fresh world per episode, so an episode depends on its seed alone
  // (as envs.reset_episode does for Gymnasium's walker).
  world_ = std::make_unique<World>();
  Rng rng(seed);
  world_->build(rng, terrain_);
  world_->advance({0, 0, 0, 0}, obs, true);
}

StepResult BipedalWalker::step(const double* action, double* obs) {
  if (!world_) throw std::logic_error(std::string(id()) + ": step before reset");
  std::array<float, 4> a{};
  for (std::size_t i = 0; i < 4; ++i) a[i] = static_cast<float>(action[i]);  // Gymnasium's float32 action
  return world_->advance(a, obs, false);
}

std::vector<double> BipedalWalker::get_state() const {
  throw std::invalid_argument(std::string(id()) + ": a Box2D world has no state vector to get");
}

void BipedalWalker::set_state(std::span<const double>, double*) {
  throw std::invalid_argument(std::string(id()) + ": a Box2D world has no state vector to set");
}

std::unique_ptr<Env> BipedalWalker::clone() const { return std::make_unique<BipedalWalker>(terrain_); }

}  // namespace treevo
