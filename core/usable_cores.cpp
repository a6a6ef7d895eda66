#include "core/usable_cores.h"

#ifdef __linux__
#include <sched.h>
#endif

#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <limits>
#include <thread>

namespace rheo {
namespace {

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

// A whole number at the front of text (after blanks), and the rest; false if there is none.
bool leadingNumber(std::string_view& text, long long& value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end == text.data()) return false;
  text.remove_prefix(static_cast<size_t>(end - text.data()));
  return true;
}

// A quota of -1 (v1) or below means none; so does a period that is not positive.
double ratio(long long quota, long long period) {
  return quota > 0 && period > 0 ? static_cast<double>(quota) / static_cast<double>(period) : kNoLimit;
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  return in ? std::string(std::istreambuf_iterator<char>(in), {}) : std::string();
}

// The smallest limit of the cgroup at root + path and of each cgroup above it, up to root.
template <class Limit>
double smallestLimitUpwards(const std::string& root, std::string path, Limit limitAt) {
  double limit = kNoLimit;
  for (;;) {
    limit = std::min(limit, limitAt(root + path));
    if (path.empty() || path == "/") return limit;
    path.erase(path.find_last_of('/'));
  }
}

}  // namespace

double cpuLimitFromCpuMax(std::string_view cpuMax) {
  long long quota = 0, period = 0;
  if (!leadingNumber(cpuMax, quota) || !leadingNumber(cpuMax, period)) return kNoLimit;  // "max ..." too
  return ratio(quota, period);
}

double cpuLimitFromQuota(std::string_view quota, std::string_view period) {
  long long q = 0, p = 0;
  if (!leadingNumber(quota, q) || !leadingNumber(period, p)) return kNoLimit;
  return ratio(q, p);
}

std::string cgroupPath(std::string_view procSelfCgroup, std::string_view controller) {
  while (!procSelfCgroup.empty()) {
    const size_t lineEnd = std::min(procSelfCgroup.find('\n'), procSelfCgroup.size());
    const std::string_view line = procSelfCgroup.substr(0, lineEnd);
    procSelfCgroup.remove_prefix(std::min(lineEnd + 1, procSelfCgroup.size()));
    // hierarchy-ID:controller-list:path
    const size_t first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string_view::npos || second == std::string_view::npos) continue;
    const std::string_view controllers = line.substr(first + 1, second - first - 1);
    const std::string_view path = line.substr(second + 1);
    if (controller.empty()) {
      if (line.substr(0, first) == "0" && controllers.empty()) return std::string(path);
      continue;
    }
    for (std::string_view rest = controllers; !rest.empty();) {
      const size_t comma = std::min(rest.find(','), rest.size());
      if (rest.substr(0, comma) == controller) return std::string(path);
      rest.remove_prefix(std::min(comma + 1, rest.size()));
    }
  }
  return {};
}

int usableCores() {
  int cores = static_cast<int>(std::thread::hardware_concurrency());
#ifdef __linux__
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) cores = CPU_COUNT(&set);
  // The cgroup file system's usual mounts; inside a container with its own cgroup namespace the paths are
  // "/" and its limits those of the root here.
  const std::string cgroups = fileText("/proc/self/cgroup");
  const double v2 = smallestLimitUpwards(
      "/sys/fs/cgroup", cgroupPath(cgroups, ""),
      [](const std::string& dir) { return cpuLimitFromCpuMax(fileText(dir + "/cpu.max")); });
  const double v1 =
      smallestLimitUpwards("/sys/fs/cgroup/cpu", cgroupPath(cgroups, "cpu"), [](const std::string& dir) {
        return cpuLimitFromQuota(fileText(dir + "/cpu.cfs_quota_us"), fileText(dir + "/cpu.cfs_period_us"));
      });
  const double limit = std::min(v2, v1);
  if (limit < static_cast<double>(cores)) cores = static_cast<int>(limit);  // floor; a double compare first
#endif
  return std::max(cores, 1);
}

}  // namespace rheo
