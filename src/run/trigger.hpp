#pragma once
// When an observer acts: every step, every n steps, or each time the
// simulated time t = s dt crosses a multiple of an interval. A trigger is a
// pure function of the step count, so a resumed run acts on exactly the
// steps an uninterrupted one does (HOOMD-blue's Periodic trigger, with
// simulated time as the period's unit where a case gives seconds).
#include <cmath>
#include <cstdint>

namespace ms::run {

class Trigger {
  public:
    static Trigger every_step() { return Trigger(Kind::EveryStep, 0, 1); }
    static Trigger never() { return Trigger(Kind::Never, 0, 1); }
    static Trigger every_n_steps(std::uint64_t n) {
        return n > 0 ? Trigger(Kind::Steps, static_cast<double>(n), 1) : never();
    }
    /// interval_s <= 0: never.
    static Trigger sim_time(double interval_s, double dt_s) {
        return interval_s > 0 ? Trigger(Kind::SimTime, interval_s, dt_s) : never();
    }

    bool on() const { return kind_ != Kind::Never; }
    /// Due after step s (s >= 1: the steps taken so far).
    bool due(std::uint64_t s) const {
        switch (kind_) {
        case Kind::EveryStep:
            return true;
        case Kind::Never:
            return false;
        case Kind::Steps:
            return s % static_cast<std::uint64_t>(period_) == 0;
        case Kind::SimTime:
            return s > 0 && index(s) > index(s - 1);
        }
        return false;
    }
    /// How many times the trigger has fired up to step s: the number of a
    /// frame written at s (a SimTime trigger's k-th crossing is frame k).
    std::uint64_t index(std::uint64_t s) const {
        switch (kind_) {
        case Kind::EveryStep:
            return s;
        case Kind::Never:
            return 0;
        case Kind::Steps:
            return s / static_cast<std::uint64_t>(period_);
        case Kind::SimTime:
            // the 1e-9 keeps t = k * interval on the k-th crossing despite rounding
            return static_cast<std::uint64_t>(std::floor(static_cast<double>(s) * dt_ / period_ + 1e-9));
        }
        return 0;
    }

  private:
    enum class Kind { Never, EveryStep, Steps, SimTime };
    Trigger(Kind k, double period, double dt) : kind_(k), period_(period), dt_(dt) {}
    Kind kind_;
    double period_, dt_;
};

} // namespace ms::run
