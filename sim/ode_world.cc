#include "sim/ode_world.h"

#include <mutex>
#include <stdexcept>

namespace arl {

void ensureOde() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local const bool allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  if (!allocated) throw std::runtime_error("ODE: could not allocate per-thread data");
}

OdeWorld::OdeWorld()
    : threading_(dThreadingAllocateSelfThreadedImplementation()),
      world_(dWorldCreate()),
      joints_(dJointGroupCreate(0)) {
  if (!threading_ || !world_ || !joints_) throw std::runtime_error("ODE: allocation failed");
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                       threading_);
}

OdeWorld::~OdeWorld() {
  dJointGroupDestroy(joints_);
  dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
  dWorldDestroy(world_);
  dThreadingFreeImplementation(threading_);
}

}  // namespace arl
