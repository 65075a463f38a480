#include "sensors/mill_loop.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace ms::sensors {

MillLoop::MillLoop(const MillScene& scene, const io::MillCaseSpec& mill, dem::World& world)
    : sc(scene), m(mill), w(world), rec(scene.layout, 1.0 / mill.sensors.sample_rate_hz, scene.motion),
      front(0.5 * mill.geometry.diameter_m, 2 * scene.op.ball_radius_m, mill.geometry.length_m),
      revs(std::max(mill.schedule.revolutions, 1)) {
    st.next_boundary_s = sc.ramp_end_s + sc.revolution_s;
}
void MillLoop::restore(MillLoopState s) {
    st = std::move(s);
    rec.set_state(st.recorder);
    detector.set_state(st.detector);
    win.set_state(st.window);
    front.set_state(st.front);
}
MillLoopState MillLoop::snapshot(std::uint64_t signal_rows) const {
    MillLoopState s = st;
    s.signal_rows = signal_rows;
    s.recorder = rec.state();
    s.detector = detector.state();
    s.window = win.state();
    s.front = front.state();
    return s;
}
std::string MillLoop::after_step() {
    const double t = w.time(), dt = w.dt();
    if (t > sc.ramp_end_s) {
        st.rev_torque_nms += ring_torque_nm(sc.layout, w.group_loads()) * dt;
        st.rev_time_s += dt;
    }
    if (st.in_window) {
        win.add_step(w, sc.layout, dt);
        if (w.step_count() % 20 == 0) front.add(w.particles);
    }
    if (t < st.next_boundary_s) return {};
    const double mean = st.rev_time_s > 0 ? st.rev_torque_nms / st.rev_time_s : 0;
    st.rev_torque_nms = st.rev_time_s = 0;
    st.next_boundary_s += sc.revolution_s;
    if (st.in_window) {
        if (t >= st.window_end_s - 0.5 * dt) st.window_end_s = t, done = true;
        return {};
    }
    const bool start = m.schedule.steady_start_s > 0 ? t >= sc.ramp_end_s + m.schedule.steady_start_s
                                                     : detector.add_revolution(mean);
    if (!start) return {};
    st.in_window = true;
    st.window_start_s = t;
    st.window_end_s = t + revs * sc.revolution_s;
    win.begin(w);
    w.reset_triangle_force_sums();
    return fmt::format("steady state at t = {:.3f} s{}: window of {} revolutions to {:.3f} s", t,
                       detector.forced() ? " (not detected: started after the transient limit)" : "", revs,
                       st.window_end_s);
}
double MillLoop::end_estimate_s() const {
    return st.in_window
               ? st.window_end_s
               : sc.ramp_end_s + (static_cast<double>(detector.means().size()) + 2 + revs) * sc.revolution_s;
}

} // namespace ms::sensors
