#include "interpose/client/database_registry.h"

#include <boost/asio/post.hpp>

namespace interpose::client {

DatabaseRegistry::Ticket::Ticket(Ticket&& other) noexcept
    : registry_(std::move(other.registry_)), id_(std::move(other.id_)), token_(other.token_), claim_(other.claim_) {
  other.registry_.reset();
}

DatabaseRegistry::Ticket& DatabaseRegistry::Ticket::operator=(Ticket&& other) noexcept {
  if (this != &other) {
    reset();
    registry_ = std::move(other.registry_);
    other.registry_.reset();
    id_ = std::move(other.id_);
    token_ = other.token_;
    claim_ = other.claim_;
  }
  return *this;
}

void DatabaseRegistry::Ticket::reset() {
  if (!registry_) return;
  registry_->release(id_, token_, claim_);
  registry_.reset();
}

const std::shared_ptr<DatabaseRegistry>& DatabaseRegistry::process() {
  // Never destroyed: Clients in static storage may outlive any destruction order.
  static const auto* registry = new std::shared_ptr<DatabaseRegistry>(std::make_shared<DatabaseRegistry>());
  return *registry;
}

DatabaseRegistry::DatabasePtr DatabaseRegistry::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  return it == entries_.end() ? nullptr : it->second.database.lock();
}

DatabaseRegistry::DatabasePtr DatabaseRegistry::publish(const std::string& id, DatabasePtr database) {
  const std::lock_guard lock(mutex_);
  prune_locked();
  Entry& entry = entries_[id];
  if (DatabasePtr existing = entry.database.lock()) database = std::move(existing);
  else entry.database = database;
  wake_locked(entry);
  return database;
}

std::vector<std::pair<std::string, DatabaseRegistry::DatabasePtr>> DatabaseRegistry::live() const {
  std::vector<std::pair<std::string, DatabasePtr>> out;
  const std::lock_guard lock(mutex_);
  for (const auto& [id, entry] : entries_)
    if (DatabasePtr database = entry.database.lock()) out.emplace_back(id, std::move(database));
  return out;
}

DatabaseRegistry::Ticket DatabaseRegistry::claim(const std::string& id) {
  const std::lock_guard lock(mutex_);
  prune_locked();
  Entry& entry = entries_[id];
  if (entry.claim != 0 || !entry.database.expired()) return {};
  entry.claim = next_token_++;
  return ticket(id, entry.claim, true);
}

DatabaseRegistry::Ticket DatabaseRegistry::wait(const std::string& id, boost::asio::any_io_executor executor,
                                                std::function<void()> wake) {
  const std::lock_guard lock(mutex_);
  const std::uint64_t token = next_token_++;
  const auto it = entries_.find(id);
  if (it == entries_.end() || it->second.claim == 0) {
    boost::asio::post(executor, std::move(wake));
    return ticket(id, token, false);  // releasing it finds no waiter: a no-op
  }
  it->second.waiters.push_back({token, std::move(executor), std::move(wake)});
  return ticket(id, token, false);
}

std::size_t DatabaseRegistry::live_count() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, entry] : entries_) n += entry.database.expired() ? 0 : 1;
  return n;
}

std::size_t DatabaseRegistry::waiting_count() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, entry] : entries_) n += entry.waiters.size();
  return n;
}

void DatabaseRegistry::release(const std::string& id, std::uint64_t token, bool claim) {
  const std::lock_guard lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return;
  Entry& entry = it->second;
  if (claim) {
    if (entry.claim != token) return;
    entry.claim = 0;
    wake_locked(entry);  // published or not: the waiters look again
  } else {
    std::erase_if(entry.waiters, [&](const Waiter& w) { return w.token == token; });
  }
}

// Under the lock, so that a released wait is never woken after release()
// returns: posting is all a wake-up does here.
void DatabaseRegistry::wake_locked(Entry& entry) {
  for (Waiter& w : entry.waiters) boost::asio::post(w.executor, std::move(w.wake));
  entry.waiters.clear();
}

void DatabaseRegistry::prune_locked() {
  std::erase_if(entries_, [](const auto& kv) {
    const Entry& e = kv.second;
    return e.database.expired() && e.claim == 0 && e.waiters.empty();
  });
}

DatabaseRegistry::Ticket DatabaseRegistry::ticket(const std::string& id, std::uint64_t token, bool claim) {
  Ticket t;
  t.registry_ = shared_from_this();
  t.id_ = id;
  t.token_ = token;
  t.claim_ = claim;
  return t;
}

}  // namespace interpose::client
