// core/usable_cores.h: a container's or a systemd scope's CPU limit caps the cores SplitLu counts on.
#include "core/usable_cores.h"

#include <QtTest>
#include <limits>

class TestUsableCores : public QObject {
  Q_OBJECT

private slots:
  void cgroupV2CpuMax() {
    const double none = std::numeric_limits<double>::infinity();
    QCOMPARE(rheo::cpuLimitFromCpuMax("max 100000\n"), none);
    QCOMPARE(rheo::cpuLimitFromCpuMax("max"), none);
    QCOMPARE(rheo::cpuLimitFromCpuMax("200000 100000\n"), 2.0);
    QCOMPARE(rheo::cpuLimitFromCpuMax("  150000 100000"), 1.5);
    QCOMPARE(rheo::cpuLimitFromCpuMax(""), none);  // no such file
    QCOMPARE(rheo::cpuLimitFromCpuMax("50000"), none);
    QCOMPARE(rheo::cpuLimitFromCpuMax("50000 -100000"), none);
    QCOMPARE(rheo::cpuLimitFromCpuMax("99999999999999999999 100000"), none);  // not a long long
  }
  void cgroupV1Quota() {
    const double none = std::numeric_limits<double>::infinity();
    QCOMPARE(rheo::cpuLimitFromQuota("-1\n", "100000\n"), none);
    QCOMPARE(rheo::cpuLimitFromQuota(" -1", "100000"), none);
    QCOMPARE(rheo::cpuLimitFromQuota("50000\n", "100000\n"), 0.5);
    QCOMPARE(rheo::cpuLimitFromQuota("400000", "100000"), 4.0);
    QCOMPARE(rheo::cpuLimitFromQuota("17592186044416", "1000"), 17592186044.416);  // v1's largest quota
    QCOMPARE(rheo::cpuLimitFromQuota("", ""), none);
    QCOMPARE(rheo::cpuLimitFromQuota("100000", "0"), none);
  }
  void processCgroupPath() {
    const char* hybrid =
        "9:name=systemd:/user.slice\n4:cpu,cpuacct:/docker/abc\n3:cpuset:/\n0::/user.slice/run.scope\n";
    QCOMPARE(rheo::cgroupPath(hybrid, ""), std::string("/user.slice/run.scope"));
    QCOMPARE(rheo::cgroupPath(hybrid, "cpu"), std::string("/docker/abc"));
    QCOMPARE(rheo::cgroupPath(hybrid, "cpuacct"), std::string("/docker/abc"));
    QCOMPARE(rheo::cgroupPath(hybrid, "memory"), std::string());
    QCOMPARE(rheo::cgroupPath("0::/\n", ""), std::string("/"));
    QCOMPARE(rheo::cgroupPath("1:cpuset:/x", "cpu"), std::string());  // cpuset is not cpu
    QCOMPARE(rheo::cgroupPath("", ""), std::string());
  }
};

QTEST_APPLESS_MAIN(TestUsableCores)
#include "tst_usable_cores.moc"
