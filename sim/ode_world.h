// ODE set-up shared by the tasks simulated in ODE (five-link arm, grasping): the process-wide
// initialisation and per-thread data, and one world with its own joint group and its own
// self-threaded stepping implementation (ODE's default one is process-global, so worlds stepped
// on two threads would share it). Internal to sim/: it exposes ODE's types.
#pragma once

#include <ode/ode.h>

namespace arl {

// Initialises ODE once per process and allocates this thread's ODE data; throws if it cannot.
void ensureOde();

class OdeWorld {
 public:
  OdeWorld();
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  dWorldID world() const { return world_; }
  dJointGroupID joints() const { return joints_; }

 private:
  dThreadingImplementationID threading_;
  dWorldID world_;
  dJointGroupID joints_;
};

}  // namespace arl
