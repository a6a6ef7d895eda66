#include "core/stiff_integrator.h"

#include "core/reduced_newton_solver.h"
#include "core/vector_kernels.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace rheo {

struct StiffIntegrator::Impl {
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector absTol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  Rhs rhs;
  Jacobian jacobian;
  Sparse J;
  std::string lastMessage;
  std::string linearSystemError;  // why linearSystem() failed fatally (CVODE's own message follows it)
  std::unique_ptr<ReducedNewtonSolver> reduced;  // when the system has the mechanical structure
  double gamma = 0.0;                            // of the Newton matrix I - gamma J, for `reduced`
  Vector derivativeScratch;  // localPolynomial(): one derivative of the whole state at a time

  // A direct linear solver for CVODE that factors the reduced system (core/reduced_newton_solver.h)
  // of the Newton matrix I - gamma J, formed from our Jacobian in linearSystem().
  static SUNLinearSolver_Type reducedType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID reducedId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int reducedSetup(SUNLinearSolver S, SUNMatrix) {
    auto* self = static_cast<Impl*>(S->content);
    return self->reduced->factor(self->gamma) ? 0 : 1;  // not factorable: CVODE retries with a smaller step
  }
  // CVODE's linear-system hook: J is evaluated only when CVODE says the old one will not do (jok false).
  static int linearSystem(realtype t, N_Vector y, N_Vector, SUNMatrix, booleantype jok, booleantype* jcur,
                          realtype gamma, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    self->gamma = gamma;
    *jcur = SUNFALSE;
    if (jok) return 0;
    if (const int flag = self->jacobian(t, N_VGetArrayPointer(y), self->J); flag != 0) return flag;
    *jcur = SUNTRUE;  // counted as a Jacobian evaluation only once it succeeded
    self->J.makeCompressed();
    const Eigen::Map<const Sparse> map(self->J.rows(), self->J.cols(), self->J.nonZeros(),
                                       self->J.outerIndexPtr(), self->J.innerIndexPtr(), self->J.valuePtr());
    if (self->reduced->setJacobian(map)) return 0;
    self->linearSystemError = "the Jacobian lost the mechanical structure the reduced Newton solve needs";
    return -1;
  }
  static int reducedSolve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto* self = static_cast<Impl*>(S->content);
    N_VScale(1.0, b, x);
    // cvLsSolve takes only SUNDIALS' own recoverable codes as a failure (any other value as success);
    // with this one CVODE retries with a new setup or a smaller step.
    return self->reduced->solve(N_VGetArrayPointer(x)) ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_REC;
  }
  static int reducedFree(SUNLinearSolver S) {
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return 0;
  }

  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    return self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }

  static int jac(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix Jac, void* user, N_Vector, N_Vector,
                 N_Vector) {
    auto* self = static_cast<Impl*>(user);
    const int flag = self->jacobian(t, N_VGetArrayPointer(y), self->J);
    if (flag != 0) return flag;
    return self->copyInto(Jac);
  }

  int copyInto(SUNMatrix Jac) {
    J.makeCompressed();
    const auto nnz = static_cast<sunindextype>(J.nonZeros());
    if (SUNSparseMatrix_NNZ(Jac) < nnz && SUNSparseMatrix_Reallocate(Jac, nnz) != 0) return -1;
    static_assert(sizeof(sunindextype) == sizeof(Sparse::StorageIndex), "index types must agree");
    std::memcpy(SUNSparseMatrix_IndexPointers(Jac), J.outerIndexPtr(), sizeof(sunindextype) * (J.cols() + 1));
    std::memcpy(SUNSparseMatrix_IndexValues(Jac), J.innerIndexPtr(), sizeof(sunindextype) * nnz);
    std::memcpy(SUNSparseMatrix_Data(Jac), J.valuePtr(), sizeof(double) * nnz);
    return 0;
  }

  static void onError(int /*code*/, const char* module, const char* function, char* message, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->lastMessage = std::string(module) + "/" + function + ": " + message;
  }

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (absTol) N_VDestroy(absTol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

StiffIntegrator::StiffIntegrator(const Vector& y0, double t0, Rhs rhs, Jacobian jacobian,
                                 const Options& options)
    : impl_(std::make_unique<Impl>()), y_(y0), t_(t0) {
  Impl& im = *impl_;
  im.rhs = std::move(rhs);
  im.jacobian = std::move(jacobian);
  const auto n = static_cast<sunindextype>(y0.size());
  if (options.absTol.size() != y0.size())
    throw std::invalid_argument("absolute tolerance: one per component needed");
  if (SUNContext_Create(nullptr, &im.ctx) != 0) throw std::runtime_error("CVODE: cannot create a context");
  im.y = N_VNew_Serial(n, im.ctx);
  im.absTol = N_VNew_Serial(n, im.ctx);
  // Fused vector kernels (one pass for a linear combination instead of one per term): CVODE clones
  // its work vectors from y, so enabling them here covers the whole integrator.
  N_VEnableFusedOps_Serial(im.y, SUNTRUE);
  useFastVectorKernels(im.y);
  std::copy(y0.data(), y0.data() + n, N_VGetArrayPointer(im.y));
  std::copy(options.absTol.data(), options.absTol.data() + n, N_VGetArrayPointer(im.absTol));

  // The Jacobian's pattern is fixed: evaluate it once to size the sparse matrix.
  if (im.jacobian(t0, y0.data(), im.J) != 0) throw std::runtime_error("the initial state is not admissible");
  im.J.makeCompressed();
  im.A = SUNSparseMatrix(n, n, std::max<sunindextype>(1, im.J.nonZeros()), CSC_MAT, im.ctx);
  if (options.secondOrderSize > 0) {
    // The positions' initial values are the rest points of the multigrid's rigid motions.
    std::vector<double> points;
    if (options.multigridFromUnknowns > 0) points.assign(y0.data(), y0.data() + options.secondOrderSize);
    im.reduced = std::make_unique<ReducedNewtonSolver>(options.secondOrderSize, options.splitLargeK,
                                                       std::move(points), options.multigridFromUnknowns);
    im.LS = SUNLinSolNewEmpty(im.ctx);
    im.LS->content = &im;
    im.LS->ops->gettype = &Impl::reducedType;
    im.LS->ops->getid = &Impl::reducedId;
    im.LS->ops->setup = &Impl::reducedSetup;
    im.LS->ops->solve = &Impl::reducedSolve;
    im.LS->ops->free = &Impl::reducedFree;
  } else {
    im.LS = SUNLinSol_KLU(im.y, im.A, im.ctx);
  }
  im.mem = CVodeCreate(CV_BDF, im.ctx);
  if (!im.y || !im.absTol || !im.A || !im.LS || !im.mem) throw std::runtime_error("CVODE: out of memory");
  CVodeSetErrHandlerFn(im.mem, &Impl::onError, &im);
  if (CVodeInit(im.mem, &Impl::f, t0, im.y) != CV_SUCCESS ||
      CVodeSVtolerances(im.mem, options.relTol, im.absTol) != CV_SUCCESS ||
      CVodeSetUserData(im.mem, &im) != CV_SUCCESS ||
      CVodeSetLinearSolver(im.mem, im.LS, im.A) != CV_SUCCESS ||
      // The reduced solver forms its own system from J and gamma (no A = I - gamma J over the whole
      // state, which CVODE would copy and scale at every setup); KLU on the whole system takes A.
      (im.reduced ? CVodeSetLinSysFn(im.mem, &Impl::linearSystem) : CVodeSetJacFn(im.mem, &Impl::jac)) !=
          CV_SUCCESS ||
      CVodeSetMaxStep(im.mem, options.maxStep) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(im.mem, options.maxSteps) != CV_SUCCESS ||
      CVodeSetMaxOrd(im.mem, options.maxOrder) != CV_SUCCESS ||
      // BDF of order 3 to 5 is unstable for modes near the imaginary axis. The robust loop's boundary
      // layer (eq. 33, gain rho^2 / lambda) makes such modes in its reaching phase: without the
      // detection CVODE stays at high order and shrinks the step to ~1e-7 s instead (Task 2 square,
      // robust: 773 000 steps for the first 0.05 s, 3 500 with it; session 6). Set 1 took 368 steps without,
      // 369 with.
      CVodeSetStabLimDet(im.mem, SUNTRUE) != CV_SUCCESS ||
      // A step of seconds that fails its error test in the robust loop's stiff final approach must come
      // down to the boundary layer's scale. CVODE cuts it by the error estimate (to at most 0.2x from the
      // second failure), and from the fourth failure 10x each time with the order lowered towards 1:
      // 7 failures (its default) stopped Task 2's robust runs at max_step 2 s as diverged (tst_robustness).
      CVodeSetMaxErrTestFails(im.mem, 20) != CV_SUCCESS ||
      // Newton iterations stop when their estimated error is below this fraction of the error test's
      // tolerance (CVODE's default is 0.1). At 0.1 the iteration error left in the robust loop's high-gain
      // boundary layer fed the local error estimate: the step stalled at a constant h with the estimate
      // near 0.3 (Task 2 square robust at rel_tol 1.5e-5 with the reduced solve's row-by-row sums, now
      // shipped: 564 000 steps for the first second), and Task 2's step counts jumped with the tolerance
      // (2 970 - 36 854 over rel_tol 1e-6 - 3e-5). At 0.01 they run 1 495 - 2 439. The extra iterations
      // per step are paid back by fewer steps: Set 1 ellipse 369 -> 307 at 0.5 s steps (docs/performance.md).
      CVodeSetNonlinConvCoef(im.mem, 0.01) != CV_SUCCESS)
    throw std::runtime_error("CVODE setup failed: " + im.lastMessage);
}

StiffIntegrator::~StiffIntegrator() = default;

bool StiffIntegrator::accept(int cvodeFlag, double tReached) {
  const double* y = N_VGetArrayPointer(impl_->y);
  std::copy(y, y + y_.size(), y_.data());
  t_ = tReached;
  if (cvodeFlag >= 0) return true;
  if (impl_->lastMessage.empty()) {
    char* name = CVodeGetReturnFlagName(cvodeFlag);  // malloc'ed by CVODE
    error_ = name ? name : "CVODE failed";
    std::free(name);
  } else {
    error_ = impl_->lastMessage;
  }
  if (!impl_->linearSystemError.empty()) error_ = impl_->linearSystemError + " (" + error_ + ")";
  return false;
}

bool StiffIntegrator::advanceTo(double tout) {
  if (tout <= t_) return true;
  realtype tret = t_;
  const int flag = CVode(impl_->mem, tout, impl_->y, &tret, CV_NORMAL);
  return accept(flag, tret);
}

bool StiffIntegrator::step(double stopTime) {
  if (t_ >= stopTime) return true;
  // ONE_STEP mode with a stop time: the step lands exactly on stopTime rather than past it.
  CVodeSetStopTime(impl_->mem, stopTime);
  realtype tret = t_;
  const int flag = CVode(impl_->mem, stopTime, impl_->y, &tret, CV_ONE_STEP);
  return accept(flag, tret);
}

bool StiffIntegrator::interpolate(double t, Vector& y) const {
  if (steps() == 0) return false;
  y.resize(y_.size());
  N_Vector out = N_VMake_Serial(static_cast<sunindextype>(y_.size()), y.data(), impl_->ctx);
  useFastVectorKernels(out);  // CVodeGetDky's linear combination runs on the output vector's table
  const int flag = CVodeGetDky(impl_->mem, t, 0, out);
  N_VDestroy(out);
  return flag == CV_SUCCESS;
}

bool StiffIntegrator::localPolynomial(LocalPolynomial& p) const {
  if (steps() == 0) return false;
  realtype tn = 0.0;
  int order = 0;
  realtype h = 0.0;
  CVodeGetCurrentTime(impl_->mem, &tn);
  CVodeGetLastStep(impl_->mem, &h);
  CVodeGetLastOrder(impl_->mem, &order);
  // At t = t_n, CVodeGetDky(k) is the k-th derivative of CVODE's interpolating polynomial, which has
  // degree `order`; its Taylor coefficients are those derivatives over k!.
  p.tn = tn;
  p.h = h;
  p.c.resize(static_cast<Eigen::Index>(p.components.size()), order + 1);
  Vector& dky = impl_->derivativeScratch;
  dky.resize(y_.size());
  N_Vector out = N_VMake_Serial(static_cast<sunindextype>(y_.size()), dky.data(), impl_->ctx);
  useFastVectorKernels(out);
  double factorial = 1.0;
  bool ok = true;
  const size_t rows = p.components.size();
  for (int k = 0; k <= order && ok; ++k) {
    if (k > 0) factorial *= k;
    ok = CVodeGetDky(impl_->mem, tn, k, out) == CV_SUCCESS;
    double* column = p.c.data() + static_cast<Eigen::Index>(rows) * k;
    // Dividing by 1! or 2! is multiplying by 1 or 0.5, exactly, and a division per value was most of
    // this copy's time; 3! and above are divided, so that every coefficient is the correctly rounded
    // quotient.
    if (k <= 2) {
      const double inverse = k == 2 ? 0.5 : 1.0;
      for (size_t j = 0; j < rows; ++j) column[j] = dky[p.components[j]] * inverse;
    } else {
      for (size_t j = 0; j < rows; ++j) column[j] = dky[p.components[j]] / factorial;
    }
  }
  N_VDestroy(out);
  return ok;
}

// Horner, eight rows at a time through all powers (c is column-major: a column is contiguous), so that
// the partial sums stay in (vector) registers.
void evaluateTaylor(const Eigen::MatrixXd& coefficients, int rows, double dt, double* out) {
  using Pair = Eigen::Array2d;
  using PairMap = Eigen::Map<const Pair>;
  const Eigen::Index n = coefficients.rows();
  const Eigen::Index order = coefficients.cols() - 1;
  const double* c = coefficients.data();
  double* v = out;
  int r = 0;
  for (; r + 7 < rows; r += 8) {
    const double* top = c + order * n + r;
    Pair v0 = PairMap(top), v1 = PairMap(top + 2), v2 = PairMap(top + 4), v3 = PairMap(top + 6);
    for (Eigen::Index k = order - 1; k >= 0; --k) {
      const double* ck = c + k * n + r;
      v0 = v0 * dt + PairMap(ck);
      v1 = v1 * dt + PairMap(ck + 2);
      v2 = v2 * dt + PairMap(ck + 4);
      v3 = v3 * dt + PairMap(ck + 6);
    }
    Eigen::Map<Pair>(v + r) = v0;
    Eigen::Map<Pair>(v + r + 2) = v1;
    Eigen::Map<Pair>(v + r + 4) = v2;
    Eigen::Map<Pair>(v + r + 6) = v3;
  }
  for (; r < rows; ++r) {
    double v0 = c[order * n + r];
    for (Eigen::Index k = order - 1; k >= 0; --k) v0 = v0 * dt + c[k * n + r];
    v[r] = v0;
  }
}

void StiffIntegrator::LocalPolynomial::values(double t, int rows, double* out) const {
  evaluateTaylor(c, rows, t - tn, out);
}

double StiffIntegrator::LocalPolynomial::value(int j, double t) const {
  const double dt = t - tn;
  double v = 0.0;
  for (Eigen::Index k = c.cols() - 1; k >= 0; --k) v = v * dt + c(j, k);
  return v;
}

double StiffIntegrator::LocalPolynomial::rate(int j, double t) const {
  const double dt = t - tn;
  double v = 0.0;
  for (Eigen::Index k = c.cols() - 1; k >= 1; --k) v = v * dt + static_cast<double>(k) * c(j, k);
  return v;
}

long StiffIntegrator::steps() const {
  long n = 0;
  CVodeGetNumSteps(impl_->mem, &n);
  return n;
}

long StiffIntegrator::rhsEvaluations() const {
  long n = 0;
  CVodeGetNumRhsEvals(impl_->mem, &n);
  return n;
}

std::string StiffIntegrator::statistics() const {
  long steps = 0, errFails = 0, convFails = 0, newton = 0, setups = 0;
  int order = 0;
  realtype h = 0.0;
  CVodeGetNumSteps(impl_->mem, &steps);
  CVodeGetNumErrTestFails(impl_->mem, &errFails);
  CVodeGetNumNonlinSolvConvFails(impl_->mem, &convFails);
  CVodeGetNumNonlinSolvIters(impl_->mem, &newton);
  CVodeGetNumLinSolvSetups(impl_->mem, &setups);
  CVodeGetLastOrder(impl_->mem, &order);
  CVodeGetLastStep(impl_->mem, &h);
  std::string line = "steps " + std::to_string(steps) + ", error-test failures " + std::to_string(errFails) +
                     ", convergence failures " + std::to_string(convFails) + ", Newton iterations " +
                     std::to_string(newton) + ", setups " + std::to_string(setups) + ", last order " +
                     std::to_string(order) + ", last step " + std::to_string(h) + " s";
  if (impl_->reduced && impl_->reduced->multigridCounts().solves > 0) {
    const ReducedNewtonSolver::MultigridCounts& c = impl_->reduced->multigridCounts();
    line += ", multigrid solves " + std::to_string(c.solves) + " (" + std::to_string(c.iterations) +
            " GMRES iterations, " + std::to_string(c.fallbacks) + " by LU after all)";
  }
  return line;
}

long StiffIntegrator::jacobianEvaluations() const {
  long n = 0;
  CVodeGetNumJacEvals(impl_->mem, &n);
  return n;
}

}  // namespace rheo
