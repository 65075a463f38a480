// With every lifter recorded, the sheets of all lifters are the whole ring:
// their summed signals must equal the ring totals, and both must equal an
// independent sum over the particles' wall contacts (issue 3 "Tests").
#include <cmath>

#include <gtest/gtest.h>

#include "io/case_spec.hpp"
#include "run/mill_job.hpp"
#include "sensors/virtual_sensors.hpp"

using namespace ms;

TEST(E2E, AllLiftersSheetForcesSumToTheRing) {
    const std::string src = MILLSENSE_SOURCE_DIR;
    const io::CaseSpec spec = io::load_case(src + "/cases/quick.toml", {{"sensors.all_lifters", "true"},
                                                                        {"operating.mass_scale", "0.25"},
                                                                        {"schedule.settle_s", "0.05"},
                                                                        {"schedule.ramp_s", "0.05"},
                                                                        {"sensors.sample_rate_hz", "1000"}});
    dem::World w;
    const mill::MillScene sc = run::build_mill_world(spec, w);
    w.setup(run::mill_settings(spec));
    const sensors::SensorLayout layout =
        sensors::make_layout(sc.mesh, spec.mill->geometry, spec.mill->sensors);
    ASSERT_EQ(layout.sensors.size(), 30u);
    sensors::SignalRecorder rec(layout, 1e-3, sc.motion);
    const std::uint16_t ring_wall = 0;
    double fx_slots = 0, fy_slots = 0, t_acc = 0;
    int samples = 0;
    double worst_f = 0, worst_t = 0;
    while (w.time() < 0.6) {
        w.step();
        // independent: every wall contact of every particle on the ring
        for (std::size_t i = 0; i < w.particles.size(); ++i) {
            const dem::WallSlot* s = w.wall_slots(i);
            for (int q = 0; q < dem::kWallSlots; ++q)
                if (s[q].active && s[q].wall == ring_wall) {
                    fx_slots -= s[q].force.x * w.dt();
                    fy_slots -= s[q].force.y * w.dt();
                }
        }
        t_acc += w.dt();
        if (!rec.accumulate(w)) continue;
        const sensors::SensorSample smp = rec.take();
        double fx = 0, fy = 0, tz = 0;
        for (std::size_t k = 0; k < smp.sheet.size(); k += sensors::kPerSheet) {
            fx += smp.sheet[k];
            fy += smp.sheet[k + 1];
            tz += smp.sheet[k + 3];
        }
        const double scale = std::max(1.0, std::hypot(fx, fy));
        worst_f = std::max(
            {worst_f, std::abs(fx - fx_slots / t_acc) / scale, std::abs(fy - fy_slots / t_acc) / scale});
        worst_t = std::max(worst_t, std::abs(tz - smp.ring_tz_nm) / std::max(1.0, std::abs(smp.ring_tz_nm)));
        fx_slots = fy_slots = t_acc = 0;
        ++samples;
    }
    EXPECT_GT(samples, 500);
    // the same contact forces summed in another order: round-off only
    EXPECT_LT(worst_f, 1e-9);
    EXPECT_LT(worst_t, 1e-9);
}
