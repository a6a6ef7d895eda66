// core/vector_kernels replaces operations of SUNDIALS' serial N_Vector inside CVODE: each must give
// what the serial original gives, also when CVODE passes the output as one of the inputs.
#include "core/vector_kernels.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <QtTest>
#include <cmath>
#include <random>
#include <vector>

using namespace rheo;

namespace {

constexpr sunindextype kLength = 941;  // the paper's state size plus one: not a multiple of any block

class Vectors {
public:
  explicit Vectors(int count) {
    SUNContext_Create(nullptr, &ctx_);
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    for (int k = 0; k < count; ++k) {
      fast_.push_back(N_VNew_Serial(kLength, ctx_));
      plain_.push_back(N_VNew_Serial(kLength, ctx_));
      N_VEnableFusedOps_Serial(plain_.back(), SUNTRUE);
      useFastVectorKernels(fast_.back());
      for (sunindextype i = 0; i < kLength; ++i) NV_Ith_S(fast_[k], i) = NV_Ith_S(plain_[k], i) = g(rng);
    }
  }
  ~Vectors() {
    for (N_Vector v : fast_) N_VDestroy(v);
    for (N_Vector v : plain_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }
  N_Vector fast(int k) const { return fast_[k]; }
  N_Vector plain(int k) const { return plain_[k]; }
  // Largest difference between the fast and the plain copy of vector k.
  double difference(int k) const {
    double worst = 0.0;
    for (sunindextype i = 0; i < kLength; ++i)
      worst = std::max(worst, std::abs(NV_Ith_S(fast_[k], i) - NV_Ith_S(plain_[k], i)));
    return worst;
  }

private:
  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> fast_, plain_;
};

}  // namespace

class TestVectorKernels : public QObject {
  Q_OBJECT
private slots:
  void linearSumScaleAndConstant() {
    Vectors v(3);
    N_VLinearSum(0.3, v.fast(0), -1.7, v.fast(1), v.fast(2));
    N_VLinearSum(0.3, v.plain(0), -1.7, v.plain(1), v.plain(2));
    QCOMPARE(v.difference(2), 0.0);
    N_VLinearSum(2.0, v.fast(0), 0.5, v.fast(1), v.fast(0));  // z = x
    N_VLinearSum(2.0, v.plain(0), 0.5, v.plain(1), v.plain(0));
    QCOMPARE(v.difference(0), 0.0);
    N_VScale(-3.0, v.fast(1), v.fast(1));
    N_VScale(-3.0, v.plain(1), v.plain(1));
    QCOMPARE(v.difference(1), 0.0);
    N_VConst(0.25, v.fast(2));
    N_VConst(0.25, v.plain(2));
    QCOMPARE(v.difference(2), 0.0);
  }

  void weightedRmsNorm() {
    Vectors v(2);
    const double fast = N_VWrmsNorm(v.fast(0), v.fast(1)), plain = N_VWrmsNorm(v.plain(0), v.plain(1));
    QVERIFY(plain > 0.0);
    QVERIFY2(std::abs(fast - plain) <= 1e-14 * plain, qPrintable(QString("%1 vs %2").arg(fast).arg(plain)));
  }

  void linearCombinationWithTheOutputAmongTheInputs() {
    Vectors v(6);
    realtype c[] = {0.5, -2.0, 1.25, 3.0, -0.75};
    N_Vector fastX[] = {v.fast(0), v.fast(1), v.fast(2), v.fast(3), v.fast(4)};
    N_Vector plainX[] = {v.plain(0), v.plain(1), v.plain(2), v.plain(3), v.plain(4)};
    QCOMPARE(N_VLinearCombination(5, c, fastX, v.fast(5)), 0);
    QCOMPARE(N_VLinearCombination(5, c, plainX, v.plain(5)), 0);
    QVERIFY(v.difference(5) <= 1e-14);
    QCOMPARE(N_VLinearCombination(3, c, fastX, v.fast(0)), 0);  // z = X[0], as CVODE passes it
    QCOMPARE(N_VLinearCombination(3, c, plainX, v.plain(0)), 0);
    QVERIFY(v.difference(0) <= 1e-14);
  }

  void scaleAddMultiInPlace() {
    Vectors v(4);
    realtype a[] = {2.0, -0.5};
    N_Vector fastY[] = {v.fast(1), v.fast(2)}, plainY[] = {v.plain(1), v.plain(2)};
    N_Vector fastZ[] = {v.fast(1), v.fast(3)}, plainZ[] = {v.plain(1), v.plain(3)};  // Z_0 = Y_0
    QCOMPARE(N_VScaleAddMulti(2, a, v.fast(0), fastY, fastZ), 0);
    QCOMPARE(N_VScaleAddMulti(2, a, v.plain(0), plainY, plainZ), 0);
    QCOMPARE(v.difference(1), 0.0);
    QCOMPARE(v.difference(3), 0.0);
  }

  // A clone (CVODE makes its work vectors so) keeps the fast table.
  void clonesKeepTheKernels() {
    Vectors v(1);
    N_Vector clone = N_VClone(v.fast(0));
    QCOMPARE(reinterpret_cast<void*>(clone->ops->nvlinearsum),
             reinterpret_cast<void*>(v.fast(0)->ops->nvlinearsum));
    QVERIFY(reinterpret_cast<void*>(clone->ops->nvlinearsum) !=
            reinterpret_cast<void*>(v.plain(0)->ops->nvlinearsum));
    N_VDestroy(clone);
  }
};

QTEST_APPLESS_MAIN(TestVectorKernels)
#include "tst_vector_kernels.moc"
