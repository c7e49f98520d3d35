#pragma once
// libmujoco's functions, resolved at run time (treevo/envs/mujoco.hpp says
// why): the few the MuJoCo envs call, with MuJoCo's own signatures.
#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>

#include <string>

namespace treevo::mujoco_detail {

struct Api {
  int (*mj_version)();
  void (*mj_defaultVFS)(mjVFS*);
  int (*mj_addBufferVFS)(mjVFS*, const char*, const void*, int);
  void (*mj_deleteVFS)(mjVFS*);
  mjModel* (*mj_loadXML)(const char*, const mjVFS*, char*, int);
  void (*mj_deleteModel)(mjModel*);
  mjData* (*mj_makeData)(const mjModel*);
  mjData* (*mj_copyData)(mjData*, const mjModel*, const mjData*);
  void (*mj_resetData)(const mjModel*, mjData*);
  void (*mj_deleteData)(mjData*);
  void (*mj_forward)(const mjModel*, mjData*);
  void (*mj_step)(const mjModel*, mjData*);
  void (*mj_rnePostConstraint)(const mjModel*, mjData*);
  void (**mju_user_warning)(const char*);
};

// The loaded library's functions, or null (why: load_error()).
const Api* api();
// Why api() is null: nothing asked for it yet, or the last load's failure.
std::string load_error();

}  // namespace treevo::mujoco_detail
