#pragma once
// The track of Gymnasium's two mountain-car envs (mountain_car.py and
// continuous_mountain_car.py give it the same constants), shared by
// MountainCar-v0 and MountainCarContinuous-v0. Private to cpp/src/envs.
namespace treevo::envs_detail::mountain_car {

inline constexpr double min_position = -1.2;  // a wall: the car stops there
inline constexpr double max_position = 0.6;
inline constexpr double max_speed = 0.07;
inline constexpr double goal_velocity = 0.0;

}  // namespace treevo::envs_detail::mountain_car
