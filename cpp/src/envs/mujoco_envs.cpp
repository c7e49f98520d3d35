// Gymnasium's MuJoCo v5 locomotion envs on libmujoco (treevo/envs/mujoco.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mujoco_library.hpp"
#include "treevo/envs/mujoco.hpp"
#include "treevo/rng.hpp"

namespace treevo {

namespace {

using mujoco_detail::Api;

// Gymnasium's model files, byte for byte: {"hopper.xml", "<mujoco ..."}, ...
// (generated from cpp/src/envs/mujoco/*.xml by cpp/CMakeLists.txt).
constexpr std::pair<std::string_view, std::string_view> kModelFiles[] = {
#include "mujoco_models.inc"
};

constexpr double kInf = std::numeric_limits<double>::infinity();

// is_healthy of each v5 env with its default ranges, on the state after a step.
bool hopper_healthy(const mjData& d, int nq, int nv) {
  const double z = d.qpos[1], angle = d.qpos[2];
  for (int i = 2; i < nq + nv; ++i) {  // state_vector()[2:] within (-100, 100)
    const double s = i < nq ? d.qpos[i] : d.qvel[i - nq];
    if (!(-100.0 < s && s < 100.0)) return false;
  }
  return 0.7 < z && z < kInf && -0.2 < angle && angle < 0.2;
}

bool walker_healthy(const mjData& d, int, int) {
  const double z = d.qpos[1], angle = d.qpos[2];
  return 0.8 < z && z < 2.0 && -1.0 < angle && angle < 1.0;
}

bool ant_healthy(const mjData& d, int nq, int nv) {
  for (int i = 0; i < nq; ++i)
    if (!std::isfinite(d.qpos[i])) return false;
  for (int i = 0; i < nv; ++i)
    if (!std::isfinite(d.qvel[i])) return false;
  return 0.2 <= d.qpos[2] && d.qpos[2] <= 1.0;  // inclusive, unlike the others
}

// One env's constants: the defaults of its Gymnasium v5 class and registration.
struct Task {
  std::string_view id;
  std::string_view model_file;
  int frame_skip;
  int skipped_qpos;  // exclude_current_positions_from_observation: x (and y) left out
  double velocity_clip;  // qvel is clipped into [-clip, clip] in the observation
  double forward_reward_weight;
  double ctrl_cost_weight;
  double healthy_reward;  // per step while healthy
  bool (*healthy)(const mjData&, int nq, int nv);  // null: never terminates
  double reset_noise_scale;
  bool normal_velocity_noise;  // qvel noise scale * N(0, 1), else U(-scale, scale)
  int main_body;  // -1: x is qpos[0]; otherwise the x of this body's frame
  double contact_cost_weight;  // > 0: cfrc_ext, clipped to [-1, 1], in the observation and the cost
  std::optional<double> reward_threshold;
};

constexpr std::array kTasks = {
    Task{.id = "Swimmer-v5", .model_file = "swimmer.xml", .frame_skip = 4, .skipped_qpos = 2,
         .velocity_clip = kInf, .forward_reward_weight = 1.0, .ctrl_cost_weight = 1e-4, .healthy_reward = 0.0,
         .healthy = nullptr, .reset_noise_scale = 0.1, .normal_velocity_noise = false, .main_body = -1,
         .contact_cost_weight = 0.0, .reward_threshold = 360.0},
    Task{.id = "Hopper-v5", .model_file = "hopper.xml", .frame_skip = 4, .skipped_qpos = 1,
         .velocity_clip = 10.0, .forward_reward_weight = 1.0, .ctrl_cost_weight = 1e-3, .healthy_reward = 1.0,
         .healthy = &hopper_healthy, .reset_noise_scale = 5e-3, .normal_velocity_noise = false, .main_body = -1,
         .contact_cost_weight = 0.0, .reward_threshold = 3800.0},
    Task{.id = "HalfCheetah-v5", .model_file = "half_cheetah.xml", .frame_skip = 5, .skipped_qpos = 1,
         .velocity_clip = kInf, .forward_reward_weight = 1.0, .ctrl_cost_weight = 0.1, .healthy_reward = 0.0,
         .healthy = nullptr, .reset_noise_scale = 0.1, .normal_velocity_noise = true, .main_body = -1,
         .contact_cost_weight = 0.0, .reward_threshold = 4800.0},
    Task{.id = "Walker2d-v5", .model_file = "walker2d_v5.xml", .frame_skip = 4, .skipped_qpos = 1,
         .velocity_clip = 10.0, .forward_reward_weight = 1.0, .ctrl_cost_weight = 1e-3, .healthy_reward = 1.0,
         .healthy = &walker_healthy, .reset_noise_scale = 5e-3, .normal_velocity_noise = false, .main_body = -1,
         .contact_cost_weight = 0.0, .reward_threshold = std::nullopt},
    Task{.id = "Ant-v5", .model_file = "ant.xml", .frame_skip = 5, .skipped_qpos = 2,
         .velocity_clip = kInf, .forward_reward_weight = 1.0, .ctrl_cost_weight = 0.5, .healthy_reward = 1.0,
         .healthy = &ant_healthy, .reset_noise_scale = 0.1, .normal_velocity_noise = true, .main_body = 1,
         .contact_cost_weight = 5e-4, .reward_threshold = 6000.0},
};

constexpr int kMaxEpisodeSteps = 1000;  // every v5 locomotion env's registered time limit

// NumPy's np.sum of a contiguous float64 array (pairwise_sum, onto the
// identity 0.0), so that the costs are Gymnasium's to the last bit.
double numpy_sum(const double* a, int n) {
  if (n < 8) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += a[i];
    return sum;
  }
  if (n <= 128) {
    std::array<double, 8> r{};
    std::copy_n(a, 8, r.begin());
    int i = 8;
    for (; i < n - n % 8; i += 8)
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    double sum = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) sum += a[i];
    return sum;
  }
  const int half = n / 2 - (n / 2) % 8;
  return numpy_sum(a, half) + numpy_sum(a + half, n - half);
}

const Api& library() {
  const Api* a = mujoco_detail::api();
  if (a == nullptr) throw std::logic_error("libmujoco is not loaded");  // make_mujoco_env checked
  return *a;
}

// Each task's model, compiled once per process and shared by its envs (and
// their threads: mj_step reads the model only).
std::shared_ptr<const mjModel> compiled_model(const Task& task) {
  static std::mutex mutex;
  static std::array<std::shared_ptr<const mjModel>, kTasks.size()> models;
  const std::size_t index = static_cast<std::size_t>(&task - kTasks.data());
  const std::lock_guard lock(mutex);
  if (models[index]) return models[index];
  const Api& mj = library();
  const auto file = std::find_if(std::begin(kModelFiles), std::end(kModelFiles),
                                 [&](const auto& f) { return f.first == task.model_file; });
  if (file == std::end(kModelFiles)) throw std::logic_error(std::string(task.model_file) + " is not embedded");
  mjVFS vfs;
  mj.mj_defaultVFS(&vfs);
  const std::string name(task.model_file);
  mj.mj_addBufferVFS(&vfs, name.c_str(), file->second.data(), static_cast<int>(file->second.size()));
  std::array<char, 1000> error{};
  mjModel* model = mj.mj_loadXML(name.c_str(), &vfs, error.data(), static_cast<int>(error.size()));
  mj.mj_deleteVFS(&vfs);
  if (model == nullptr) throw std::runtime_error(std::string(task.id) + ": MuJoCo cannot load " + name + ": " + error.data());
  models[index] = std::shared_ptr<const mjModel>(model, [deleter = mj.mj_deleteModel](const mjModel* m) {
    deleter(const_cast<mjModel*>(m));
  });
  return models[index];
}

class MujocoEnv final : public Env {
 public:
  explicit MujocoEnv(const Task& task)
      : task_(task),
        mj_(library()),
        model_(compiled_model(task)),
        data_(mj_.mj_makeData(model_.get()), mj_.mj_deleteData),
        dt_(model_->opt.timestep * task.frame_skip),
        squares_(static_cast<std::size_t>(std::max(nu(), 6 * static_cast<int>(model_->nbody)))) {
    if (!data_) throw std::runtime_error(std::string(task.id) + ": MuJoCo cannot allocate its data");
  }

  MujocoEnv(const MujocoEnv& other)
      : task_(other.task_),
        mj_(other.mj_),
        model_(other.model_),
        data_(mj_.mj_makeData(model_.get()), mj_.mj_deleteData),
        dt_(other.dt_),
        squares_(other.squares_.size()) {
    if (!data_) throw std::runtime_error(std::string(task_.id) + ": MuJoCo cannot allocate its data");
    mj_.mj_copyData(data_.get(), model_.get(), other.data_.get());
  }

  std::string_view id() const override { return task_.id; }
  int observation_dim() const override {
    const int contact = task_.contact_cost_weight > 0.0 ? 6 * static_cast<int>(model_->nbody - 1) : 0;
    return nq() - task_.skipped_qpos + nv() + contact;
  }
  // Gymnasium's Box(actuator_ctrlrange as float32).
  ActionSpace action_space() const override {
    std::vector<double> low, high;
    for (int i = 0; i < nu(); ++i) {
      low.push_back(static_cast<float>(model_->actuator_ctrlrange[2 * i]));
      high.push_back(static_cast<float>(model_->actuator_ctrlrange[2 * i + 1]));
    }
    return ActionSpace::box(std::move(low), std::move(high));
  }
  int max_episode_steps() const override { return kMaxEpisodeSteps; }
  std::optional<double> reward_threshold() const override { return task_.reward_threshold; }

  // MujocoEnv.reset: mj_resetData, then reset_model's noisy qpos and qvel.
  void reset(std::uint64_t seed, double* obs) override {
    Rng rng(seed);
    mjData& d = *data_;
    mj_.mj_resetData(model_.get(), &d);
    const double s = task_.reset_noise_scale;
    for (int i = 0; i < nq(); ++i) d.qpos[i] = model_->qpos0[i] + rng.uniform(-s, s);
    for (int i = 0; i < nv(); ++i) d.qvel[i] = task_.normal_velocity_noise ? s * rng.normal() : rng.uniform(-s, s);
    mj_.mj_forward(model_.get(), &d);
    observe(obs);
  }

  StepResult step(const double* action, double* obs) override {
    mjData& d = *data_;
    const double x_before = x_position();
    std::copy_n(action, nu(), d.ctrl);
    for (int i = 0; i < task_.frame_skip; ++i) mj_.mj_step(model_.get(), &d);
    // Only cfrc_ext needs it (Gymnasium calls it after every step; it changes no state).
    if (task_.contact_cost_weight > 0.0) mj_.mj_rnePostConstraint(model_.get(), &d);
    const double x_velocity = (x_position() - x_before) / dt_;
    const bool healthy = task_.healthy == nullptr || task_.healthy(d, nq(), nv());

    // _get_rew: (forward + healthy) - (ctrl cost + contact cost), in Gymnasium's order.
    double* squares = squares_.data();
    for (int i = 0; i < nu(); ++i) squares[i] = action[i] * action[i];
    const double ctrl_cost = task_.ctrl_cost_weight * numpy_sum(squares, nu());
    double contact_cost = 0.0;
    if (task_.contact_cost_weight > 0.0) {
      const int n = 6 * static_cast<int>(model_->nbody);
      for (int i = 0; i < n; ++i) {
        const double f = std::clamp(d.cfrc_ext[i], -1.0, 1.0);
        squares[i] = f * f;
      }
      contact_cost = task_.contact_cost_weight * numpy_sum(squares, n);
    }
    const double forward = task_.forward_reward_weight * x_velocity;
    const double reward = (forward + (healthy ? task_.healthy_reward : 0.0)) - (ctrl_cost + contact_cost);
    observe(obs);
    return {reward, task_.healthy != nullptr && !healthy};
  }

  std::vector<double> get_state() const override {
    std::vector<double> state(data_->qpos, data_->qpos + nq());
    state.insert(state.end(), data_->qvel, data_->qvel + nv());
    return state;
  }

  void set_state(std::span<const double> state, double* obs) override {
    if (state.size() != static_cast<std::size_t>(nq() + nv()))
      throw std::invalid_argument(std::string(task_.id) + ": a state has " + std::to_string(nq() + nv()) +
                                  " values (qpos, qvel), got " + std::to_string(state.size()));
    mjData& d = *data_;
    mj_.mj_resetData(model_.get(), &d);
    std::copy_n(state.begin(), nq(), d.qpos);
    std::copy_n(state.begin() + nq(), nv(), d.qvel);
    mj_.mj_forward(model_.get(), &d);
    observe(obs);
  }

  std::unique_ptr<Env> clone() const override { return std::make_unique<MujocoEnv>(*this); }

 private:
  int nq() const { return static_cast<int>(model_->nq); }
  int nv() const { return static_cast<int>(model_->nv); }
  int nu() const { return static_cast<int>(model_->nu); }

  double x_position() const {
    return task_.main_body < 0 ? data_->qpos[0] : data_->xpos[3 * task_.main_body];
  }

  // _get_obs: qpos without the skipped positions, qvel (clipped), and Ant's contact forces.
  void observe(double* obs) const {
    const mjData& d = *data_;
    obs = std::copy(d.qpos + task_.skipped_qpos, d.qpos + nq(), obs);
    for (int i = 0; i < nv(); ++i) *obs++ = std::clamp(d.qvel[i], -task_.velocity_clip, task_.velocity_clip);
    if (task_.contact_cost_weight > 0.0)
      for (int i = 6; i < 6 * static_cast<int>(model_->nbody); ++i) *obs++ = std::clamp(d.cfrc_ext[i], -1.0, 1.0);
  }

  const Task& task_;
  const Api& mj_;
  std::shared_ptr<const mjModel> model_;
  std::unique_ptr<mjData, void (*)(mjData*)> data_;
  double dt_;
  std::vector<double> squares_;  // the costs' squared terms, allocated once
};

}  // namespace

const std::vector<std::string_view>& mujoco_env_ids() {
  static const std::vector<std::string_view> ids = [] {
    std::vector<std::string_view> v;
    for (const Task& task : kTasks) v.push_back(task.id);
    return v;
  }();
  return ids;
}

std::unique_ptr<Env> make_mujoco_env(std::string_view name) {
  const auto task = std::find_if(kTasks.begin(), kTasks.end(), [&](const Task& t) { return t.id == name; });
  if (task == kTasks.end()) throw std::invalid_argument("no MuJoCo environment \"" + std::string(name) + "\"");
  if (!mujoco_loaded())
    throw std::invalid_argument("treevo/" + std::string(name) + " needs libmujoco " + mujoco_required_version() +
                                " (pip install 'treevo[mujoco]', or set TREEVO_MUJOCO_LIB to its path): " +
                                mujoco_detail::load_error());
  return std::make_unique<MujocoEnv>(*task);
}

}  // namespace treevo
