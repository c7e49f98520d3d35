// The MuJoCo envs without libmujoco (its episodes are tested against
// Gymnasium's in tests/python/test_mujoco_envs.py): left out of the ids, and
// every way of not having the library says what to do.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "treevo/env.hpp"
#include "treevo/envs/mujoco.hpp"

namespace treevo {
namespace {

std::string load_failure(const std::string& path) {
  try {
    load_mujoco(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Mujoco, WithoutTheLibraryTheEnvsAreNotListedAndMakeEnvSaysHowToGetThem) {
  if (mujoco_loaded()) GTEST_SKIP() << "libmujoco is loaded ($TREEVO_MUJOCO_LIB)";
  const std::vector<std::string> ids = native_env_ids();
  EXPECT_EQ(std::find(ids.begin(), ids.end(), "Hopper-v5"), ids.end());
  EXPECT_EQ(mujoco_env_ids().size(), 5u);
  for (const std::string id : {"Hopper-v5", "treevo/Ant-v5"}) {
    try {
      make_env(id);
      ADD_FAILURE() << id << " was made";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("needs libmujoco " + mujoco_required_version()), std::string::npos) << message;
      EXPECT_NE(message.find("pip install 'treevo[mujoco]'"), std::string::npos) << message;
    }
  }
}

TEST(Mujoco, AFileThatIsNotLibmujocoIsRefusedByName) {
  if (mujoco_loaded()) GTEST_SKIP() << "libmujoco is loaded ($TREEVO_MUJOCO_LIB)";
  const std::string missing = load_failure("/nonexistent/libmujoco.so.4.2.0");
  EXPECT_NE(missing.find("cannot open libmujoco at /nonexistent/libmujoco.so.4.2.0"), std::string::npos) << missing;
#ifdef __linux__
  const std::string other = load_failure("libm.so.6");  // a library, but not MuJoCo
  EXPECT_NE(other.find("libm.so.6 has no function mj_version"), std::string::npos) << other;
#endif
  EXPECT_FALSE(mujoco_loaded());
}

TEST(Mujoco, TheRequiredVersionIsTheVendoredHeaders) { EXPECT_EQ(mujoco_required_version(), "4.2.0"); }

}  // namespace
}  // namespace treevo
