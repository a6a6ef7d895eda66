#include "core/usable_cores.h"

#ifdef __linux__
#include <sched.h>
#endif

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <thread>

namespace rheo {
namespace {

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// A whole non-negative number at the front of text (after blanks), and the rest; false if there is none.
bool leadingNumber(std::string_view& text, long long& value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end == text.data()) return false;
  text.remove_prefix(static_cast<size_t>(end - text.data()));
  return true;
}

double ratio(long long quota, long long period) {
  return quota > 0 && period > 0 ? static_cast<double>(quota) / static_cast<double>(period) : kNoLimit;
}

std::string fileText(const char* path) {
  std::ifstream in(path);
  return in ? std::string(std::istreambuf_iterator<char>(in), {}) : std::string();
}

}  // namespace

double cpuLimitFromCpuMax(std::string_view cpuMax) {
  long long quota = 0, period = 0;
  if (!leadingNumber(cpuMax, quota) || !leadingNumber(cpuMax, period)) return kNoLimit;  // "max ..." too
  return ratio(quota, period);
}

double cpuLimitFromQuota(std::string_view quota, std::string_view period) {
  long long q = 0, p = 0;
  if (quota.starts_with('-') || !leadingNumber(quota, q) || !leadingNumber(period, p)) return kNoLimit;
  return ratio(q, p);
}

int usableCores() {
  int cores = static_cast<int>(std::thread::hardware_concurrency());
#ifdef __linux__
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) cores = CPU_COUNT(&set);
  // Inside a container its own cgroup is the root of /sys/fs/cgroup.
  const double limit = std::min(cpuLimitFromCpuMax(fileText("/sys/fs/cgroup/cpu.max")),
                                cpuLimitFromQuota(fileText("/sys/fs/cgroup/cpu/cpu.cfs_quota_us"),
                                                  fileText("/sys/fs/cgroup/cpu/cpu.cfs_period_us")));
  if (std::isfinite(limit)) cores = std::min(cores, static_cast<int>(std::floor(limit)));
#endif
  return std::max(cores, 1);
}

}  // namespace rheo
