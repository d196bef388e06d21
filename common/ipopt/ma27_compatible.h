// Our sparse LDL^T (common/linsolve) behind the calling convention of HSL MA27, which Ipopt can
// take from function pointers (HSLLoader's LSL_setMA27) instead of a licensed library. Ipopt's
// own MA27 interface then drives it: it asks for the inertia, perturbs the KKT matrix when the
// factor reports zero pivots, and refines the solutions. Everything lives in the arrays Ipopt
// owns (IKEEP, IW, A), as with MA27, so any number of Ipopt applications may use it at once.
#pragma once

#include <functional>

#include "common/linsolve/sparse_ldlt.h"

namespace dnmpc {

// Installs the functions once per process; afterwards Ipopt's `linear_solver ma27` uses them.
void installMa27CompatibleLdlt();

// The elimination order of every later analysis in this process (MA27's interface has no slot
// for it; the order cache keeps the orders of both kinds apart). Default: kMinimumDegree. Set it
// while no solve runs: a factorisation that re-orders reads it again.
void setMa27CompatibleOrdering(linsolve::Ordering ordering);
linsolve::Ordering ma27CompatibleOrdering();

// One factorisation as Ipopt handed it over (1-based triplets of one triangle, Ipopt's arrays,
// valid only during the call) and the inertia our LDL^T found.
struct KktFactorisation {
  int n = 0;
  int nz = 0;
  const int* irn = nullptr;
  const int* icn = nullptr;
  const double* values = nullptr;
  int negative = 0;
  int zero = 0;
};
// Called after every numeric factorisation, one with zero pivots too (KktFactorisation::zero;
// Ipopt then sees a singular factor) (process-wide, for tools: dnmpc-bench kkt-capture); set it
// while no solve runs, an empty function removes it. It is called on the solving thread without a
// lock: with solves on several threads at once the observer must synchronise itself, and
// factorisations can only be matched to one solve's iterations (IpoptSettings::on_iteration) when
// one solve runs at a time, as in the in-process loop.

// Restores the default order and removes the observer when it goes out of scope, so that a
// test or tool that returns early (an exception, a failed assertion) leaves neither behind.
class Ma27CompatibleHooksReset {
 public:
  Ma27CompatibleHooksReset() = default;
  Ma27CompatibleHooksReset(const Ma27CompatibleHooksReset&) = delete;
  Ma27CompatibleHooksReset& operator=(const Ma27CompatibleHooksReset&) = delete;
  ~Ma27CompatibleHooksReset();
};
void setKktObserver(std::function<void(const KktFactorisation&)> observer);

// The four entry points, with MA27's Fortran argument lists (exposed for the tests).
namespace ma27 {
void initialise(int* icntl, double* cntl);
void analyse(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep,
             int* iw1, int* nsteps, int* iflag, int* icntl, double* cntl, int* info, double* ops);
void factorize(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw,
               int* liw, int* ikeep, int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl,
               int* info);
void solve(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs,
           int* iw1, int* nsteps, int* icntl, double* cntl);
}  // namespace ma27

}  // namespace dnmpc
