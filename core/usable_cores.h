#pragma once
// How many cores this process can keep busy at once: its affinity mask, capped by the CPU limits of its
// cgroup and the cgroups above it (v2, or v1's cpu controller). TwoThreads starts its second thread only when
// there are two: its hand-offs spin briefly, which on one core would only steal time from the other half.
#include <string>
#include <string_view>

namespace rheo {

/// The cores of the affinity mask (std::thread::hardware_concurrency's count elsewhere), at most the whole
/// CPUs the cgroups allow, at least 1.
int usableCores();

/// The CPUs a cgroup v2 `cpu.max` allows ("200000 100000": 2.0); infinity for "max" or unreadable text.
double cpuLimitFromCpuMax(std::string_view cpuMax);
/// The CPUs a cgroup v1 quota and period allow (the texts of cpu.cfs_quota_us and cpu.cfs_period_us, us);
/// infinity for a quota of -1 or unreadable text.
double cpuLimitFromQuota(std::string_view quota, std::string_view period);
/// The process's cgroup path from the text of /proc/self/cgroup: of the v2 hierarchy ("0::/a/b") for an
/// empty controller, else of the v1 hierarchy whose controllers include it ("4:cpu,cpuacct:/a"); empty
/// when there is none.
std::string cgroupPath(std::string_view procSelfCgroup, std::string_view controller);

}  // namespace rheo
