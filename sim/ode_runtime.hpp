#pragma once
/// Process- and thread-level ODE set-up, done exactly as the ODE 0.16 manual requires:
/// `dInitODE2` once per process (it is not thread-safe, so it runs under std::call_once) and
/// `dAllocateODEDataForThread` once in every thread that calls ODE (a thread_local flag).
/// Every sim entry point that touches ODE calls `ensure_ode_ready()` first, so users never have to.
namespace capstep::sim {

/// Initialises ODE for the process (first call only) and allocates ODE's per-thread data for the
/// calling thread (first call in each thread). Throws std::runtime_error if ODE refuses.
/// Cheap after the first call in a thread (one thread_local load); not called in the step loop.
void ensure_ode_ready();

/// The same for use inside step functions: never throws; returns false if ODE refused (the
/// caller then skips the step). After the first call in a thread it is one thread_local load,
/// so a world built in one thread can be stepped safely in another (e.g. the loop thread).
bool ensure_ode_ready_noexcept() noexcept;

/// The ODE configuration string (`dGetConfiguration`), e.g. for a tool's --version output.
const char* ode_configuration() noexcept;

}  // namespace capstep::sim
