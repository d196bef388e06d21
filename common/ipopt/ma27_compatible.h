// Our sparse LDL^T (common/linsolve) behind the calling convention of HSL MA27, which Ipopt can
// take from function pointers (HSLLoader's LSL_setMA27) instead of a licensed library. Ipopt's
// own MA27 interface then drives it: it asks for the inertia, perturbs the KKT matrix when the
// factor reports zero pivots, and refines the solutions. Everything lives in the arrays Ipopt
// owns (IKEEP, IW, A), as with MA27, so any number of Ipopt applications may use it at once.
#pragma once

namespace dnmpc {

// Installs the functions once per process; afterwards Ipopt's `linear_solver ma27` uses them.
void installMa27CompatibleLdlt();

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
