#include "bolter/services/change_book.hpp"

#include <fmt/format.h>

namespace bolter::services {

bool ChangeBook::judge(std::uint64_t id) {
  if (id != 0 && id == last_judged_) return false;
  last_judged_ = id;
  return true;
}

std::uint64_t ChangeBook::stage(std::uint64_t id, bool replaced) {
  const auto superseded = replaced ? pending_ : 0;
  pending_ = id;
  return superseded;
}

std::uint64_t ChangeBook::adopted(std::uint64_t applied_id) {
  if (applied_id == 0 || applied_id == last_adopted_) return 0;
  last_adopted_ = applied_id;
  if (pending_ == applied_id) pending_ = 0;
  return applied_id;
}

std::string ChangeBook::superseded_reason(std::uint64_t by) {
  return fmt::format("superseded by change {} before it took effect", by);
}

}  // namespace bolter::services
