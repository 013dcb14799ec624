#include "somaplan/server/request_memo.h"

#include <algorithm>

namespace somaplan::server {

RequestMemo::RequestMemo(size_t capacity, size_t max_body)
    : capacity_(std::max<size_t>(1, capacity)), max_body_(max_body) {}

std::shared_ptr<const RequestMemo::Entry> RequestMemo::find(std::string_view body) {
  if (body.size() > max_body_) return nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = slots_.find(std::string(body));
  if (it == slots_.end()) return nullptr;
  it->second.used = ++tick_;
  return it->second.entry;
}

void RequestMemo::add(std::string_view body, std::shared_ptr<const Entry> entry) {
  if (body.size() > max_body_ || !entry) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (slots_.size() >= capacity_ && !slots_.count(std::string(body))) {
    // A scan is cheap at this size and keeps the memo one map.
    auto oldest = std::min_element(slots_.begin(), slots_.end(), [](const auto& a, const auto& b) {
      return a.second.used < b.second.used;
    });
    slots_.erase(oldest);
  }
  slots_[std::string(body)] = Slot{std::move(entry), ++tick_};
}

size_t RequestMemo::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return slots_.size();
}

}  // namespace somaplan::server
