#include "core/planning/gait.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/config_reader.hpp"
#include "core/common/error.hpp"

namespace pronk::planning {
namespace {

double wrap(double phase) {
  return phase - std::floor(phase);
}

}  // namespace

bool Gait::inStance(int leg, double phase) const {
  if (!swings[leg]) return true;
  const double p = wrap(phase), l = lift_off[leg], d = touch_down[leg];
  const bool swing = l < d ? (p >= l && p < d) : (p >= l || p < d);
  return !swing;
}

ContactState Gait::contacts(double phase) const {
  ContactState c{};
  for (int leg = 0; leg < kLegs; ++leg) c[leg] = inStance(leg, phase);
  return c;
}

double Gait::fullStance() const {
  // Event phases of one cycle; the all-down runs between them, joined across the wrap.
  std::vector<double> ev{0.0, 1.0};
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!swings[leg]) continue;
    ev.push_back(lift_off[leg]);
    ev.push_back(touch_down[leg]);
  }
  std::sort(ev.begin(), ev.end());
  auto all_down = [&](double p) {
    const ContactState c = contacts(p);
    return std::all_of(c.begin(), c.end(), [](bool s) { return s; });
  };
  double best = 0.0, run = 0.0, first_run = -1.0;
  for (std::size_t i = 0; i + 1 < ev.size(); ++i) {
    const double a = ev[i], b = ev[i + 1];
    if (b - a < 1e-12) continue;
    if (all_down(0.5 * (a + b))) {
      run += b - a;
    } else {
      if (first_run < 0) first_run = run;
      best = std::max(best, run);
      run = 0.0;
    }
  }
  if (first_run < 0) return cycle;         // never a swing: all down the whole cycle
  best = std::max(best, run + first_run);  // the run at the end continues at the start
  return best * cycle;
}

const Gait* GaitLibrary::find(const std::string& name) const {
  for (const Gait& g : gaits) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

GaitLibrary loadGaits(const std::string& path) {
  const ConfigReader r(path);
  const YAML::Node root = r.load("gait file");
  r.onlyKeys(root, "", {"gaits", "full_stance_min"});
  GaitLibrary lib;
  lib.full_stance_min = r.optional(root, "full_stance_min", "", 0.15, [&](const YAML::Node& v, const std::string& w) {
    return r.inRange(v, w, 0.0, 2.0);
  });
  const YAML::Node gaits = r.require(root, "gaits", "");
  if (!gaits.IsMap() || gaits.size() == 0) r.fail("gaits", "must map gait names to their parameters");
  const Gait defaults;
  for (const auto& kv : gaits) {
    Gait g;
    g.name = kv.first.as<std::string>();
    const std::string where = "gaits." + g.name;
    r.onlyKeys(kv.second, where, {"cycle", "legs", "stance_length", "foothold_phase", "swing_height"});
    g.cycle = r.inRange(r.require(kv.second, "cycle", where), where + ".cycle", 0.1, 10.0);
    g.stance_length = r.optional(kv.second, "stance_length", where, defaults.stance_length,
                                 [&](const YAML::Node& v, const std::string& w) { return r.inRange(v, w, 0.3, 1.5); });
    g.foothold_phase = r.optional(kv.second, "foothold_phase", where, defaults.foothold_phase,
                                  [&](const YAML::Node& v, const std::string& w) { return r.inRange(v, w, 0.0, 1.0); });
    g.swing_height = r.optional(kv.second, "swing_height", where, defaults.swing_height,
                                [&](const YAML::Node& v, const std::string& w) { return r.inRange(v, w, 0.2, 2.0); });
    const YAML::Node legs = r.require(kv.second, "legs", where);
    if (!legs.IsMap()) r.fail(where + ".legs", "must map leg roles to [lift_off, touch_down]");
    for (const auto& leg : legs) {
      const std::string name = leg.first.as<std::string>();
      const auto it = std::find(model::kRoleNames.begin(), model::kRoleNames.end(), name);
      if (it == model::kRoleNames.end())
        r.fail(where + ".legs", "'" + name + "' is not a leg role (" + model::roleList() + ")");
      const int k = static_cast<int>(it - model::kRoleNames.begin());
      const std::string lw = where + ".legs." + name;
      if (!leg.second.IsSequence() || leg.second.size() != 2) r.fail(lw, "must be [lift_off, touch_down]");
      g.lift_off[k] = r.inRange(leg.second[0], lw, 0.0, 0.999999);
      g.touch_down[k] = r.inRange(leg.second[1], lw, 0.0, 0.999999);
      if (g.lift_off[k] == g.touch_down[k]) r.fail(lw, "lift-off and touch-down at the same phase");
      g.swings[k] = true;
    }
    g.full_stance_min = lib.full_stance_min;
    lib.gaits.push_back(g);
  }
  return lib;
}

GaitLibrary loadGaits(const std::string& path, const model::RobotConfig& robot) {
  GaitLibrary lib = loadGaits(path);
  for (const auto& [name, cycle] : robot.gait_cycles) {
    auto it = std::find_if(lib.gaits.begin(), lib.gaits.end(), [&](const Gait& g) { return g.name == name; });
    if (it == lib.gaits.end()) throw InputError(robot.config_path, "gait_cycles." + name + ": no such gait in " + path);
    it->cycle = cycle;
  }
  return lib;
}

double transitionPause(const Gait& from, const Gait& to) {
  return std::max({from.fullStance(), to.fullStance(), from.full_stance_min, to.full_stance_min});
}

std::vector<ContactPhase> contactSchedule(const Gait& gait, double phase, double horizon, const Gait* next,
                                          double min_duration) {
  phase = wrap(phase);
  const double t_end = next ? (1.0 - phase) * gait.cycle : horizon;  // current cycle ends
  const double pause = next ? transitionPause(gait, *next) : 0.0;
  const double t_next = t_end + pause;  // the next gait starts at its phase 0
  auto contacts_at = [&](double t) {
    if (t < t_end) return gait.contacts(phase + t / gait.cycle);
    if (t < t_next) return ContactState{true, true, true, true};
    return next->contacts((t - t_next) / next->cycle);
  };
  // Breakpoints: every lift-off and touch-down in the horizon, and the transition's edges.
  std::vector<double> t{0.0, horizon};
  auto add_events = [&](const Gait& g, double t0, double p0, double t1) {
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!g.swings[leg]) continue;
      for (double ev : {g.lift_off[leg], g.touch_down[leg]}) {
        for (double k = std::floor(p0);; k += 1.0) {
          const double te = t0 + (k + ev - p0) * g.cycle;
          if (te >= std::min(t1, horizon)) break;
          if (te > 0.0) t.push_back(te);
        }
      }
    }
  };
  add_events(gait, 0.0, phase, t_end);
  if (next) {
    for (double te : {t_end, t_next}) {
      if (te < horizon) t.push_back(te);
    }
    add_events(*next, t_next, 0.0, horizon);
  }
  std::sort(t.begin(), t.end());
  std::vector<ContactPhase> out;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (t[i + 1] - t[i] < 1e-9) continue;
    const ContactState c = contacts_at(0.5 * (t[i] + t[i + 1]));
    if (!out.empty() && out.back().stance == c) {
      out.back().end = t[i + 1];
    } else {
      out.push_back({t[i], t[i + 1], c});
    }
  }
  // Short polygons go to the longer neighbour (the first and last may be cut by the horizon).
  // A flight is no polygon and stays: its ballistic conditions hold however short it is.
  auto flight = [](const ContactPhase& p) {
    return std::none_of(p.stance.begin(), p.stance.end(), [](bool s) { return s; });
  };
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 1; i + 1 < out.size(); ++i) {
      if (out[i].end - out[i].start >= min_duration - 1e-9 || flight(out[i])) continue;
      const bool to_prev = out[i - 1].end - out[i - 1].start >= out[i + 1].end - out[i + 1].start;
      if (to_prev) {
        out[i - 1].end = out[i].end;
      } else {
        out[i + 1].start = out[i].start;
      }
      out.erase(out.begin() + static_cast<long>(i));
      // Neighbours that now touch with equal contacts become one.
      for (std::size_t j = 0; j + 1 < out.size(); ++j) {
        if (out[j].stance == out[j + 1].stance) {
          out[j].end = out[j + 1].end;
          out.erase(out.begin() + static_cast<long>(j) + 1);
        }
      }
      merged = true;
      break;
    }
  }
  return out;
}

}  // namespace pronk::planning
