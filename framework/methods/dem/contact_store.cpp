#include "methods/dem/contact_store.hpp"

#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace cf::dem_method {

void ContactTable::layout(const std::vector<StateField>& fields) {
  comps_.clear();
  for (const auto& f : fields) comps_.push_back(f.comps);
  state.assign(fields.size(), {});
}

void ContactTable::reset(std::size_t entries) {
  flags.assign(entries, 0);
  for (std::size_t f = 0; f < state.size(); ++f) state[f].resize(entries * comps_[f]);
}

std::size_t ContactTable::count(std::uint8_t bits) const {
  std::size_t c = 0;
  for (std::uint8_t f : flags) c += (f & bits) == bits;
  return c;
}

std::size_t ContactTable::bytes() const {
  std::size_t b = flags.capacity();
  for (const auto& s : state) b += 8 * s.capacity();
  return b;
}

ContactRecords::ContactRecords(const std::vector<StateField>& fields) : fields_(&fields), state_(fields.size()) {}

void ContactRecords::add(std::int64_t owner, std::int64_t partner, const ContactTable& t, std::size_t e) {
  owner_.push_back(owner), partner_.push_back(partner), flags_.push_back(t.flags[e]);
  for (std::size_t f = 0; f < state_.size(); ++f) {
    const int c = (*fields_)[f].comps;
    state_[f].insert(state_[f].end(), t.state[f].begin() + e * c, t.state[f].begin() + (e + 1) * c);
  }
}

void ContactRecords::append(const ContactRecords& more) {
  owner_.insert(owner_.end(), more.owner_.begin(), more.owner_.end());
  partner_.insert(partner_.end(), more.partner_.begin(), more.partner_.end());
  flags_.insert(flags_.end(), more.flags_.begin(), more.flags_.end());
  for (std::size_t f = 0; f < state_.size(); ++f) state_[f].insert(state_[f].end(), more.state_[f].begin(), more.state_[f].end());
}

void ContactRecords::index(std::size_t ids) {
  start_.assign(ids + 1, 0);
  for (std::int64_t o : owner_) ++start_[o + 1];
  for (std::size_t k = 0; k < ids; ++k) start_[k + 1] += start_[k];
  order_.resize(owner_.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < owner_.size(); ++k) order_[fill[owner_[k]]++] = static_cast<std::uint32_t>(k);
  used_.assign(owner_.size(), 0);
}

std::ptrdiff_t ContactRecords::find(std::int64_t owner, std::int64_t partner) const {
  if (owner < 0 || static_cast<std::size_t>(owner) + 1 >= start_.size()) return -1;
  for (std::uint32_t s = start_[owner]; s < start_[owner + 1]; ++s)
    if (partner_[order_[s]] == partner) return order_[s];
  return -1;
}

void ContactRecords::put(std::size_t k, ContactTable& t, std::size_t e, bool swap) const {
  t.flags[e] = flags_[k];
  for (std::size_t f = 0; f < state_.size(); ++f) {
    const int c = (*fields_)[f].comps;
    const double sign = swap && (*fields_)[f].odd ? -1.0 : 1.0;
    for (int a = 0; a < c; ++a) t.state[f][e * c + a] = sign * state_[f][k * c + a];
  }
}

bool ContactRecords::take(std::int64_t owner, std::int64_t partner, bool both_ways, ContactTable& t, std::size_t e) {
  bool swap = false;
  std::ptrdiff_t k = find(owner, partner);
  if (k < 0 && both_ways) k = find(partner, owner), swap = true;
  if (k < 0) return false;
  put(static_cast<std::size_t>(k), t, e, swap);
  used_[k] = 1;
  return true;
}

namespace {

template <class T>
std::string pack(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

template <class T>
std::vector<T> unpack(const std::map<std::string, std::string>& arrays, const std::string& name, std::size_t count) {
  const auto it = arrays.find(name);
  if (it == arrays.end()) throw std::runtime_error(fmt::format("the checkpoint has no contact array '{}'", name));
  if (it->second.size() != count * sizeof(T))
    throw std::runtime_error(fmt::format("the checkpoint's contact array '{}' has {} bytes, not the {} its contact count needs",
                                         name, it->second.size(), count * sizeof(T)));
  std::vector<T> v(count);
  std::memcpy(v.data(), it->second.data(), it->second.size());
  return v;
}

}  // namespace

std::map<std::string, std::string> ContactRecords::arrays() const {
  std::map<std::string, std::string> a = {
      {"contacts.owner", pack(owner_)}, {"contacts.partner", pack(partner_)}, {"contacts.flags", pack(flags_)}};
  for (std::size_t f = 0; f < state_.size(); ++f) a["contacts." + (*fields_)[f].name] = pack(state_[f]);
  return a;
}

ContactRecords ContactRecords::from_arrays(const std::vector<StateField>& fields, const std::map<std::string, std::string>& arrays) {
  ContactRecords r(fields);
  const auto it = arrays.find("contacts.owner");
  const std::size_t n = it == arrays.end() ? 0 : it->second.size() / sizeof(std::int64_t);
  r.owner_ = unpack<std::int64_t>(arrays, "contacts.owner", n);
  r.partner_ = unpack<std::int64_t>(arrays, "contacts.partner", n);
  r.flags_ = unpack<std::uint8_t>(arrays, "contacts.flags", n);
  for (std::size_t f = 0; f < fields.size(); ++f)
    r.state_[f] = unpack<double>(arrays, "contacts." + fields[f].name, n * fields[f].comps);
  return r;
}

}  // namespace cf::dem_method
