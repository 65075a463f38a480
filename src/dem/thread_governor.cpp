#include "dem/thread_governor.hpp"

#include <algorithm>

namespace ms::dem {

void ThreadGovernor::reset(int max_threads, bool adaptive) {
    *this = ThreadGovernor{};
    adaptive_ = adaptive;
    const int m = std::max(max_threads, 1);
    // the sizes tried: the whole team, halves of it, one thread
    n_cand_ = 0;
    for (int t = m; n_cand_ < kMaxCandidates; t /= 2) {
        team_[static_cast<std::size_t>(n_cand_++)] = std::max(t, 1);
        if (t <= 1) break;
    }
    if (!adaptive) n_cand_ = 1;
}

std::uint64_t ThreadGovernor::steps_at(int team) const {
    return team >= 1 && team < static_cast<int>(steps_at_.size()) ? steps_at_[static_cast<std::size_t>(team)]
                                                                  : 0;
}

void ThreadGovernor::record_step(double wall_s) {
    ++steps_at_[static_cast<std::size_t>(std::min<int>(team(), static_cast<int>(steps_at_.size()) - 1))];
    if (n_cand_ == 1) return;
    ++epoch_steps_;
    epoch_s_ += wall_s;
    if (epoch_steps_ < (probing_ ? kProbeMinSteps : kEpochMinSteps) ||
        epoch_s_ < (probing_ ? kProbeMinSeconds : kEpochMinSeconds))
        return;
    end_epoch(epoch_s_ / static_cast<double>(epoch_steps_));
    epoch_steps_ = 0;
    epoch_s_ = 0;
}

void ThreadGovernor::end_epoch(double t) {
    if (probing_) {
        probing_ = false;
        epochs_since_probe_ = 0;
        if (t < kSwitchMargin * home_time_) { // the probed size is faster: it becomes home
            home_ = cur_;
            home_time_ = home_best_ = t;
            interval_ = kFirstInterval;
            ++switches_;
        } else { // back home, probe less often; the slower home becomes the new baseline
            cur_ = home_;
            interval_ = std::min(kIntervalGrowth * interval_, kMaxInterval);
            home_best_ = home_time_;
        }
        return;
    }
    home_time_ = t;
    if (home_best_ == 0 || t < home_best_) home_best_ = t;
    ++epochs_since_probe_;
    slow_epochs_ = t > kTriggerRatio * home_best_ ? slow_epochs_ + 1 : 0;
    const bool slowed = slow_epochs_ >= kTriggerEpochs;
    if (slowed) interval_ = kFirstInterval;
    if (!slowed && epochs_since_probe_ < interval_) return;
    int p = next_probe_ % n_cand_;
    if (p == home_) p = (p + 1) % n_cand_;
    next_probe_ = (p + 1) % n_cand_;
    cur_ = p;
    probing_ = true;
    slow_epochs_ = 0;
}

} // namespace ms::dem
