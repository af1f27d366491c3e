#include "budgets/frame_pool.hpp"

#include "budgets/byte_size.hpp"
#include "engine/util/error.hpp"

#include <utility>

namespace wt {

AccountedBytes::AccountedBytes(MemoryAccount* account, std::int64_t bytes,
                               const char* what)
    : account_(account), bytes_(bytes) {
  if (account_ && !account_->reserve(bytes_))
    throw Error(std::string("memory budget: ") + what + " (" + format_bytes(bytes_) +
                ") would exceed the budget (" + format_bytes(account_->cap()) +
                " accounted, " + format_bytes(account_->current()) + " in use)");
}

AccountedBytes& AccountedBytes::operator=(AccountedBytes&& o) noexcept {
  if (this != &o) {
    if (account_) account_->release(bytes_);
    account_ = std::exchange(o.account_, nullptr);
    bytes_ = o.bytes_;
  }
  return *this;
}

AccountedBytes::~AccountedBytes() {
  if (account_) account_->release(bytes_);
}

}  // namespace wt
