#include "firmware_if/bus_budget.hpp"

#include <algorithm>
#include <cstdio>

namespace pronk::can {

int worstCaseFrameBits(int data_bytes, bool extended) {
  const int g = extended ? 54 : 34;
  const int n = std::clamp(data_bytes, 0, 8);
  return g + 8 * n + 13 + (g + 8 * n - 1) / 4;
}

BudgetResult checkBudget(const std::vector<BusTraffic>& traffic, double rate_hz, double bitrate, double limit) {
  BudgetResult r;
  for (const BusTraffic& t : traffic) {
    BusLoad load;
    load.bus = t.bus;
    for (int n = 0; n <= 8; ++n) load.bits_per_second += t.frames_per_period[n] * worstCaseFrameBits(n) * rate_hz;
    load.utilization = load.bits_per_second / bitrate;
    if (load.utilization > limit) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "%sbus %d: %.0f kbit/s at %.0f Hz = %.1f %% of %.0f kbit/s (limit %.0f %%)",
                    r.ok ? "" : "; ", t.bus, load.bits_per_second / 1e3, rate_hz, 100.0 * load.utilization,
                    bitrate / 1e3, 100.0 * limit);
      r.message += buf;
      r.ok = false;
    }
    r.loads.push_back(load);
  }
  return r;
}

std::vector<BusTraffic> motorTraffic(const std::vector<int>& motor_buses, int reply_bytes) {
  std::vector<BusTraffic> out;
  for (int bus : motor_buses) {
    auto it = std::find_if(out.begin(), out.end(), [&](const BusTraffic& t) { return t.bus == bus; });
    if (it == out.end()) {
      out.push_back(BusTraffic{bus, {}});
      it = out.end() - 1;
    }
    it->frames_per_period[8] += 1;
    it->frames_per_period[std::clamp(reply_bytes, 0, 8)] += 1;
  }
  std::sort(out.begin(), out.end(), [](const BusTraffic& a, const BusTraffic& b) { return a.bus < b.bus; });
  return out;
}

}  // namespace pronk::can
