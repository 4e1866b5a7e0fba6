#include "percept/runtime/sync_policy.hpp"

#include <stdexcept>

namespace percept {

namespace {

class ExactSync final : public SyncPolicy {
 public:
  std::optional<InputSet> next(std::vector<InputQueue>& inputs) override {
    Timestamp t = kTimestampMax;
    for (const auto& in : inputs)
      if (!in.queue.empty()) t = std::min(t, in.queue.front().timestamp());
    if (t == kTimestampMax) return std::nullopt;
    for (const auto& in : inputs)
      if (in.complete_before <= t) return std::nullopt;  // a packet at t may still come
    InputSet set{t, std::vector<Packet>(inputs.size())};
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      auto& q = inputs[i].queue;
      if (!q.empty() && q.front().timestamp() == t) {
        set.packets[i] = std::move(q.front());
        q.pop_front();
      }
    }
    return set;
  }
  bool exhausted(const std::vector<InputQueue>& inputs) const override {
    for (const auto& in : inputs)
      if (!in.queue.empty() || in.complete_before != kTimestampMax) return false;
    return true;
  }
  std::string describe() const override { return "exact"; }
};

// Shared by the primary-driven policies: waits until every other input is complete past `horizon`.
class PrimaryDrivenSync : public SyncPolicy {
 public:
  explicit PrimaryDrivenSync(int primary) : primary_(static_cast<std::size_t>(primary)) {}

  std::optional<InputSet> next(std::vector<InputQueue>& inputs) override {
    if (primary_ >= inputs.size()) throw std::logic_error("sync primary out of range");
    auto& driver = inputs[primary_].queue;
    if (driver.empty()) return std::nullopt;
    const Timestamp t = driver.front().timestamp();
    for (std::size_t i = 0; i < inputs.size(); ++i)
      if (i != primary_ && inputs[i].complete_before <= horizon(t)) return std::nullopt;
    InputSet set{t, std::vector<Packet>(inputs.size())};
    set.packets[primary_] = std::move(driver.front());
    driver.pop_front();
    for (std::size_t i = 0; i < inputs.size(); ++i)
      if (i != primary_) set.packets[i] = pick(inputs[i], t);
    return set;
  }
  bool exhausted(const std::vector<InputQueue>& inputs) const override {
    const auto& driver = inputs[primary_];
    return driver.queue.empty() && driver.complete_before == kTimestampMax;
  }

 protected:
  virtual Timestamp horizon(Timestamp t) const = 0;
  virtual Packet pick(InputQueue& in, Timestamp t) const = 0;

 private:
  std::size_t primary_;
};

class LatestSync final : public PrimaryDrivenSync {
 public:
  using PrimaryDrivenSync::PrimaryDrivenSync;
  std::string describe() const override { return "latest"; }

 protected:
  Timestamp horizon(Timestamp t) const override { return t; }
  Packet pick(InputQueue& in, Timestamp t) const override {
    while (!in.queue.empty() && in.queue.front().timestamp() <= t) {
      in.held = std::move(in.queue.front());
      in.queue.pop_front();
    }
    return in.held;
  }
};

class NearestSync final : public PrimaryDrivenSync {
 public:
  NearestSync(int primary, Timestamp tolerance) : PrimaryDrivenSync(primary), tolerance_(tolerance) {}
  std::string describe() const override { return "nearest"; }

 protected:
  Timestamp horizon(Timestamp t) const override { return saturating_add(t, tolerance_); }
  Packet pick(InputQueue& in, Timestamp t) const override {
    // Packets older than t - tolerance can serve no later primary either.
    while (!in.queue.empty() && in.queue.front().timestamp() < saturating_sub(t, tolerance_)) in.queue.pop_front();
    Packet best;
    Timestamp best_distance = kTimestampMax;
    for (const auto& p : in.queue) {
      if (p.timestamp() > saturating_add(t, tolerance_)) break;
      Timestamp d = p.timestamp() > t ? p.timestamp() - t : t - p.timestamp();
      if (d < best_distance) {  // strict: ties keep the earlier packet
        best = p;
        best_distance = d;
      }
    }
    return best;
  }

 private:
  Timestamp tolerance_;
};

}  // namespace

std::unique_ptr<SyncPolicy> make_sync_policy(const SyncSpec& spec) {
  if (spec.policy == "exact") return std::make_unique<ExactSync>();
  if (spec.policy == "latest") return std::make_unique<LatestSync>(spec.primary);
  if (spec.policy == "nearest") return std::make_unique<NearestSync>(spec.primary, spec.tolerance);
  throw std::invalid_argument("unknown sync policy '" + spec.policy + "'");
}

}  // namespace percept
