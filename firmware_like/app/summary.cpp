#include "firmware_like/app/summary.hpp"

#include <iomanip>
#include <ostream>
#include <string>

namespace taskrec::app {

void summary(std::ostream& s, const AppOptions& o, const std::string& source, const loop::Runtime& rt,
             const score::LoopScoring& scoring, std::int64_t period_us, double wall_s) {
  s << "taskrec: " << o.hal << " " << source << "\n";
  s << "  frames " << rt.frames() << " of " << rt.cycles() << " cycles, " << rt.faults_total() << " faults";
  bool first = true;
  for (std::size_t k = 0; k < static_cast<std::size_t>(loop::Fault::kCount); ++k) {
    const auto n = rt.fault_count(static_cast<loop::Fault>(k));
    if (!n) continue;
    s << (first ? " (" : ", ") << loop::kFaultNames[k] << " " << n;
    first = false;
  }
  s << (first ? "" : ")") << ", " << rt.overruns_total() << " overruns, " << rt.events_written() << " events";
  if (rt.events_dropped() > 0) s << " (" << rt.events_dropped() << " dropped: the receiver could not take them)";
  s << "\n";
  const auto& c = rt.cycle_timing();
  s << "  cycle p50 " << c.percentile(0.5) << " us, p99 " << c.percentile(0.99) << " us, max " << std::fixed
    << std::setprecision(0) << c.max_us() << " us of a " << period_us << " us period; allocations after start: ";
  if (rt.allocations_after_start() >= 0) s << rt.allocations_after_start() << "\n";
  else s << "not counted\n";
  s.unsetf(std::ios::fixed);
  const auto& d = rt.dbn();
  if (d.active && rt.model()) {
    const auto& tasks = rt.model()->task_names;
    if (std::string(rt.perception()) == "real") s << "  task (recognised gestures and objects): ";
    else s << "  task (ORACLE perception: the simulator's true action and object, not recognised ones): ";
    if (d.first_recognized >= 0) {
      s << tasks[static_cast<std::size_t>(d.first_recognized)] << " recognised at slice " << d.first_slice;
    } else {
      s << "none recognised";
    }
    if (d.top >= 0) s << "; at the end " << tasks[static_cast<std::size_t>(d.top)] << " p=" << std::setprecision(3)
                      << d.p_top;
    s << " after " << d.slices << " slices\n";
  }
  const auto& ob = rt.observations();
  if (std::string(rt.perception()) == "real") {
    s << "  observations: " << ob.observations << " from " << ob.gestures << " spotted gestures, "
      << ob.segmentations << " segmentations, " << ob.corrections << " observed objects corrected by the DBN";
    if (scoring.active()) score::write_summary(s, scoring.scores());
    s << "\n";
  }
  if (o.budget_report) {
    // Each stage's p99 and the cycle's, as shares of the period: how much headroom a slower computer has.
    const double period = static_cast<double>(period_us);
    const auto share = [&](std::int64_t us) { return 100.0 * static_cast<double>(us) / period; };
    s << std::fixed << std::setprecision(1) << "  budget (p99, share of the " << period_us << " us period):";
    const char* separator = " ";
    std::uint64_t overruns_without_grab = 0;  // the stages' overruns, the camera rows (grab, grab_person) apart
    for (std::size_t k = 0; k < rt.stage_count(); ++k) {
      const loop::StageReport& r = rt.stage(k);
      if (!r.enabled || r.timing.count() == 0) continue;
      const std::int64_t p99 = r.timing.percentile(0.99);
      s << separator << r.name << " " << p99 << " us " << share(p99) << " %";
      if (r.timing.overruns() > 0) s << " (" << r.timing.overruns() << " over budget)";
      if (std::string(r.name).rfind("grab", 0) != 0) overruns_without_grab += r.timing.overruns();
      separator = ", ";
    }
    const auto& w = rt.cycle_without_camera_timing();
    const std::int64_t w99 = w.percentile(0.99);
    s << "\n  cycle without the camera's grab" << (o.hal == "sim" ? " (the simulator's rendering)" : "") << ": p50 "
      << w.percentile(0.5) << " us, p99 " << w99 << " us (" << share(w99) << " %), max " << std::setprecision(0)
      << w.max_us() << " us, " << w.overruns() << " over the period; stage overruns without the grab "
      << overruns_without_grab << "\n";
    s.unsetf(std::ios::fixed);
  }
  s << "  wall " << std::setprecision(3) << wall_s << " s";
  if (wall_s > 0) s << " (" << std::setprecision(4) << static_cast<double>(rt.cycles()) / wall_s << " cycles/s)";
  s << "\n";
}

}  // namespace taskrec::app
